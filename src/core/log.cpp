#include "gecco/core/log.hpp"

#include <atomic>
#include <cstdio>
#include <mutex>

namespace gecco::log {
namespace {
std::atomic<Level> g_level{Level::Info};
std::mutex g_mutex;
}  // namespace

void setLevel(Level l) { g_level = l; }
Level level() { return g_level; }

void write(Level l, const std::string& message) {
  if (l < g_level) return;
  static const char* names[] = {"debug", "info", "warning", "error", ""};
  std::lock_guard<std::mutex> lock(g_mutex);
  std::fprintf(stderr, "[%s] %s\n", names[static_cast<int>(l)], message.c_str());
}

}  // namespace gecco::log
