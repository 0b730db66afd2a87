#pragma once
// A POSIX file descriptor that closes itself: one owner, moved not copied, closed on every path
// out of a scope (the results writer has several error paths between open and close).
#include <unistd.h>

#include <utility>

namespace gecco {

class UniqueFd {
 public:
  UniqueFd() = default;
  explicit UniqueFd(int fd) : fd_(fd) {}
  ~UniqueFd() { reset(); }
  UniqueFd(UniqueFd&& o) noexcept : fd_(std::exchange(o.fd_, -1)) {}
  UniqueFd& operator=(UniqueFd&& o) noexcept {
    if (this != &o) {
      reset();
      fd_ = std::exchange(o.fd_, -1);
    }
    return *this;
  }
  UniqueFd(const UniqueFd&) = delete;
  UniqueFd& operator=(const UniqueFd&) = delete;

  int get() const { return fd_; }
  bool valid() const { return fd_ >= 0; }
  explicit operator bool() const { return valid(); }

  /// Closes now and returns close(2)'s result (0, or -1 with errno: a late write error of NFS and
  /// the like shows here), so a caller that must know can; 0 when there was nothing to close.
  int close() {
    if (fd_ < 0) return 0;
    return ::close(std::exchange(fd_, -1));
  }
  void reset() { (void)close(); }

 private:
  int fd_ = -1;
};

}  // namespace gecco
