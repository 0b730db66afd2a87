#pragma once
// Where the project's shipped files are, and what binary this is.
#include <filesystem>
#include <string>
#include <vector>

namespace gecco {

/// The git revision the binary was built from (stamped into every result file).
const std::string& gitRevision();
/// The project's source directory as configured at build time; overridable with $GECCO_HOME.
std::filesystem::path projectRoot();
/// Resolves a project file: an existing path as given, else relative to projectRoot().
std::filesystem::path findProjectFile(const std::filesystem::path& p);
/// Reads a whole file; throws gecco::Error naming it when it cannot be read.
std::string readTextFile(const std::filesystem::path& p);

}  // namespace gecco
