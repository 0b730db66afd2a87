#include "run_folder.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "gecco/core/error.hpp"
#include "gecco/eval/results_file.hpp"

namespace fs = std::filesystem;

namespace gecco::eval {

void prepareRunDirectory(const fs::path& dir) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw Error("output folder '" + dir.string() + "' is not a folder (a file of that name exists)");
  fs::create_directories(dir, ec);
  if (ec) throw Error("cannot create output folder '" + dir.string() + "': " + ec.message());
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    throw Error("output folder '" + dir.string() + "' is not writable: " + std::strerror(errno));
}

// A second writer of the same folder (another `run`, a `--resume` while the first still runs) is
// refused instead of interleaving lines. The kernel drops the lock when the process dies, however
// it dies, so a kill never leaves a stale lock behind (the file stays; its content is only the
// holder's pid).
UniqueFd lockRunDirectory(const fs::path& dir) {
  const fs::path lock = dir / kLockFileName;
  UniqueFd fd(::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644));
  if (!fd) throw Error("cannot create the run lock '" + lock.string() + "': " + std::strerror(errno));
  if (::flock(fd.get(), LOCK_EX | LOCK_NB) != 0) {
    if (errno != EWOULDBLOCK) throw Error("cannot lock '" + lock.string() + "': " + std::strerror(errno));
    char buf[32] = {};
    const ssize_t n = ::pread(fd.get(), buf, sizeof buf - 1, 0);
    std::string holder = n > 0 ? std::string(buf, std::size_t(n)) : std::string();
    while (!holder.empty() && (holder.back() == '\n' || holder.back() == ' ')) holder.pop_back();
    throw Error("'" + dir.string() + "' is in use by another gecco-bench run" +
                (holder.empty() ? std::string() : " (pid " + holder + ")") + ", which holds " + lock.string() +
                "; wait for it to end, or choose another output folder");
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd.get(), 0) == 0) (void)!::pwrite(fd.get(), pid.data(), pid.size(), 0);
  return fd;
}

void writeAll(int fd, const std::string& data, const fs::path& file) {
  const char* p = data.data();
  std::size_t left = data.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw Error(file.string() + ": write failed: " + std::strerror(errno));
    }
    p += n;
    left -= std::size_t(n);
  }
}

void writeFileAtomically(const fs::path& file, const std::string& data, const std::string& purpose) {
  const std::string why = purpose.empty() ? std::string() : " (" + purpose + ")";
  const fs::path tmp = file.string() + ".tmp";
  UniqueFd fd(::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644));
  if (!fd) throw Error("cannot write '" + tmp.string() + "'" + why + ": " + std::strerror(errno));
  try {
    writeAll(fd.get(), data, tmp);
    if (::fsync(fd.get()) != 0) throw Error(tmp.string() + ": fsync failed: " + std::strerror(errno));
    if (fd.close() != 0) throw Error(tmp.string() + ": close failed: " + std::strerror(errno));
  } catch (const Error& e) {
    fd.reset();
    ::unlink(tmp.c_str());
    throw Error("cannot write '" + file.string() + "'" + why + ": " + e.what());
  }
  std::error_code ec;
  fs::rename(tmp, file, ec);
  if (ec) {
    ::unlink(tmp.c_str());
    throw Error("cannot replace '" + file.string() + "'" + why + ": " + ec.message());
  }
}

}  // namespace gecco::eval
