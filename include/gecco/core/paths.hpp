#pragma once
// Where the project's shipped files are, and what binary this is.
#include <filesystem>
#include <string>
#include <vector>

namespace gecco {

/// The git revision the binary was built from (stamped into every result file).
const std::string& gitRevision();
/// Where the shipped files (robots, policies, bench, terrains) are: $GECCO_HOME when set, else for an
/// installed binary (`cmake --install`, the .deb) its data folder <prefix>/share/gecco-bench, else the
/// source directory the binary was configured from.
std::filesystem::path projectRoot();
/// True when this binary runs from an installed prefix (a data folder with the install marker beside it).
bool isInstalledBinary();
/// The folder a run writes into when given no --out: projectRoot()/results/runs, except for an installed
/// binary without $GECCO_HOME, whose runs go to ./results/runs of the working directory.
std::filesystem::path runsRoot();
/// Resolves a project file: an existing path as given, else relative to projectRoot().
std::filesystem::path findProjectFile(const std::filesystem::path& p);
/// Reads a whole file; throws gecco::Error naming it when it cannot be read.
std::string readTextFile(const std::filesystem::path& p);

/// Records how this process was started (main's argv[0]), for selfCommand().
void setInvocation(const std::string& argv0);
/// The first word of a command that starts this binary again, as the hints and reports print it:
/// "gecco-bench" when the shell found it on PATH (argv[0] without a slash, or nothing recorded), else
/// the binary's absolute path (a bare name would fail with "command not found" after `./build/gecco-bench`).
std::string selfCommand();
/// `s` as one shell word: unchanged when it needs no quoting, else in single quotes.
std::string shellWord(const std::string& s);

}  // namespace gecco
