#pragma once
// SHA-256 digests of files and byte strings, as lowercase hex (64 characters): what a result records
// so that a reader can tell which checkpoint and policy file produced it (`sha256sum` prints the same).
// Computed with OpenSSL's libcrypto (EVP interface), the one SHA-256 the project links.
#include <cstdint>
#include <filesystem>
#include <string>

namespace gecco {

std::string sha256Hex(const std::string& bytes);

struct FileDigest {
  std::uintmax_t bytes = 0;  ///< file size
  std::string sha256;        ///< lowercase hex
};
/// Reads `file` in chunks. Throws gecco::Error naming the file when it is missing or unreadable.
FileDigest sha256File(const std::filesystem::path& file);

}  // namespace gecco
