#pragma once
// Internal to the eval module: what every writer of a run folder does to its files. A run folder's
// files are the only record of hours of trials, so they are created in one way: whole files through
// a temporary one and a rename (a full disk never leaves half a file), appends by whole writes, and
// one writer at a time (run.lock).
#include <filesystem>
#include <string>

#include "gecco/core/unique_fd.hpp"

namespace gecco::eval {

/// Creates `dir` when needed and proves it writable, or throws gecco::Error naming it.
void prepareRunDirectory(const std::filesystem::path& dir);

/// Takes `dir`/run.lock (flock) for as long as the returned handle lives, or throws naming the pid
/// of the run that holds it.
UniqueFd lockRunDirectory(const std::filesystem::path& dir);

/// write(2) until all of `data` is written (retrying short writes and EINTR); throws naming `file`.
void writeAll(int fd, const std::string& data, const std::filesystem::path& file);

/// Replaces `file` by `data` atomically: a temporary file beside it, written, synced and renamed
/// over it. On failure nothing is left but the old file; the error names `file` and, when given,
/// what it is for (`purpose`, e.g. "the run's suite and overrides, for --resume").
void writeFileAtomically(const std::filesystem::path& file, const std::string& data, const std::string& purpose = "");

}  // namespace gecco::eval
