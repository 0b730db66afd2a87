#include "gecco/eval/progress.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>

namespace gecco::eval {
namespace {
std::string formatDuration(double s) {
  if (s < 0 || s != s) return "?";
  if (s < 120) return fmt::format("{:.0f} s", s);
  if (s < 7200) return fmt::format("{:.0f} min {:02.0f} s", std::floor(s / 60), std::fmod(s, 60));
  return fmt::format("{:.0f} h {:02.0f} min", std::floor(s / 3600), std::fmod(s / 60, 60));
}
}  // namespace

Progress::Progress(std::size_t total, std::size_t already_done, bool interactive)
    : total_(total), done_(already_done), interactive_(interactive),
      start_(std::chrono::steady_clock::now()), last_print_(start_) {}

bool Progress::stderrIsTerminal() { return isatty(fileno(stderr)) != 0; }

void Progress::add(bool success) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++done_;
  ++ran_;
  if (success) ++successes_;
  maybePrint(false);
}

std::string Progress::line() const {
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = elapsed > 0 ? static_cast<double>(ran_) / elapsed : 0.0;
  const double left = rate > 0 ? static_cast<double>(total_ - done_) / rate : -1.0;
  return fmt::format("{}/{} trials ({:.1f} %), success {:.1f} %, {:.1f} trials/s, {} left", done_, total_,
                     total_ ? 100.0 * static_cast<double>(done_) / static_cast<double>(total_) : 100.0,
                     ran_ ? 100.0 * static_cast<double>(successes_) / static_cast<double>(ran_) : 0.0, rate,
                     formatDuration(left));
}

void Progress::maybePrint(bool force) {
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_print_).count();
  // A terminal gets a live line a few times a second; a log gets a line every 15 s.
  if (!force && since < (interactive_ ? 0.25 : 15.0)) return;
  last_print_ = now;
  if (interactive_) {
    std::fprintf(stderr, "\r\033[K%s", line().c_str());
  } else {
    std::fprintf(stderr, "%s\n", line().c_str());
  }
  std::fflush(stderr);
}

void Progress::finish() {
  std::lock_guard<std::mutex> lock(mutex_);
  maybePrint(true);
  if (interactive_) std::fprintf(stderr, "\n");
}

}  // namespace gecco::eval
