#pragma once
// Non-throwing file-system questions for paths that come from users' files and flags. The one-
// argument std::filesystem overloads throw filesystem_error for a name the system refuses (a
// component longer than NAME_MAX, a path through a regular file), which would reach the user
// without the file or the key that named it. These answer "no" instead, so that the caller's own
// "not found" message, which names both, is the one the user sees.
#include <cstdint>
#include <filesystem>
#include <system_error>

namespace gecco {

inline bool pathExists(const std::filesystem::path& p) {
  std::error_code ec;
  return std::filesystem::exists(p, ec) && !ec;
}

inline bool isRegularFile(const std::filesystem::path& p) {
  std::error_code ec;
  return std::filesystem::is_regular_file(p, ec) && !ec;
}

inline bool isDirectory(const std::filesystem::path& p) {
  std::error_code ec;
  return std::filesystem::is_directory(p, ec) && !ec;
}

/// Bytes of the file, 0 when it cannot be asked (missing, refused): for the size limits checked
/// before a file is read, where the reader then reports a missing file itself.
inline std::uintmax_t fileSize(const std::filesystem::path& p) {
  std::error_code ec;
  const std::uintmax_t bytes = std::filesystem::file_size(p, ec);
  return ec ? 0 : bytes;
}

}  // namespace gecco
