#include "gecco/core/digest.hpp"

#include <openssl/evp.h>

#include <fstream>
#include <memory>
#include <vector>

#include "gecco/core/error.hpp"

namespace gecco {

namespace {

struct Hasher {
  std::unique_ptr<EVP_MD_CTX, decltype(&EVP_MD_CTX_free)> ctx{EVP_MD_CTX_new(), &EVP_MD_CTX_free};
  Hasher() {
    if (!ctx || EVP_DigestInit_ex(ctx.get(), EVP_sha256(), nullptr) != 1) throw Error("SHA-256: libcrypto init failed");
  }
  void add(const char* p, std::size_t n) {
    if (n > 0 && EVP_DigestUpdate(ctx.get(), p, n) != 1) throw Error("SHA-256: libcrypto update failed");
  }
  std::string hex() {
    unsigned char md[EVP_MAX_MD_SIZE];
    unsigned int len = 0;
    if (EVP_DigestFinal_ex(ctx.get(), md, &len) != 1) throw Error("SHA-256: libcrypto final failed");
    static const char* digits = "0123456789abcdef";
    std::string s;
    for (unsigned int i = 0; i < len; ++i) {
      s += digits[md[i] >> 4];
      s += digits[md[i] & 15];
    }
    return s;
  }
};

}  // namespace

std::string sha256Hex(const std::string& bytes) {
  Hasher h;
  h.add(bytes.data(), bytes.size());
  return h.hex();
}

FileDigest sha256File(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) throw Error(file.string() + ": no such file (to hash)");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw Error(file.string() + ": cannot open for reading (to hash)");
  Hasher h;
  FileDigest d;
  std::vector<char> buf(1 << 16);
  while (in) {
    in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    const auto n = static_cast<std::size_t>(in.gcount());
    h.add(buf.data(), n);
    d.bytes += n;
  }
  if (in.bad()) throw Error(file.string() + ": read failed (to hash)");
  d.sha256 = h.hex();
  return d;
}

}  // namespace gecco
