#pragma once
// Progress of a run on stderr: a live line on a terminal, plain periodic lines otherwise (CI logs).
#include <chrono>
#include <cstddef>
#include <mutex>
#include <string>

namespace gecco::eval {

class Progress {
 public:
  /// `total` trials to run, `already_done` of them finished before (resume).
  Progress(std::size_t total, std::size_t already_done, bool interactive);
  /// Records one finished trial (thread-safe).
  void add(bool success);
  /// Prints the final line.
  void finish();
  /// The current status line (no newline): "1234/1500 trials (82.3 %), success 91.2 %, 12.3 trials/s, 21 s left".
  std::string line() const;
  static bool stderrIsTerminal();

 private:
  void maybePrint(bool force);
  std::size_t total_, done_, ran_ = 0, successes_ = 0;
  bool interactive_;
  std::chrono::steady_clock::time_point start_, last_print_;
  mutable std::mutex mutex_;
};

}  // namespace gecco::eval
