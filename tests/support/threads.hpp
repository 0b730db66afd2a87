#pragma once
// Threads in tests: an exception escaping a std::thread's function calls std::terminate and takes
// the whole test binary (every later test) with it. ThreadGroup catches it on the worker and
// rethrows the first one on the joining thread, where gtest reports it against the test.
#include <exception>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

namespace gecco::testing {

class ThreadGroup {
 public:
  ThreadGroup() = default;
  ThreadGroup(const ThreadGroup&) = delete;
  ThreadGroup& operator=(const ThreadGroup&) = delete;
  ~ThreadGroup() {
    for (auto& t : threads_)
      if (t.joinable()) t.join();
  }

  template <typename F>
  void run(F&& f) {
    threads_.emplace_back([this, f = std::forward<F>(f)]() mutable {
      try {
        f();
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex_);
        if (!error_) error_ = std::current_exception();
      }
    });
  }

  /// Joins every thread, then rethrows the first exception any of them threw.
  void join() {
    for (auto& t : threads_) t.join();
    threads_.clear();
    if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
  }

 private:
  std::vector<std::thread> threads_;
  std::mutex mutex_;
  std::exception_ptr error_;
};

}  // namespace gecco::testing
