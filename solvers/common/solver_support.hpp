#pragma once
// Small helpers shared by the solver plugins. Header-only, internal to solvers/.
#include <atomic>
#include <chrono>
#include <cstdio>
#include <string>

namespace ocelot::solvers {

// Adds the wall time of its scope to an accumulator (seconds). Used to measure
// the time spent inside NLP callbacks; does not allocate.
class ScopedTimer {
 public:
  explicit ScopedTimer(double& accumulator)
      : accumulator_(accumulator), start_(std::chrono::steady_clock::now()) {}
  ~ScopedTimer() {
    accumulator_ +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  ScopedTimer(const ScopedTimer&) = delete;
  ScopedTimer& operator=(const ScopedTimer&) = delete;

 private:
  double& accumulator_;
  std::chrono::steady_clock::time_point start_;
};

// A stop request that may be raised from a signal handler or another thread:
// a lock-free atomic flag, polled by the solve loop.
class StopFlag {
 public:
  static_assert(std::atomic<bool>::is_always_lock_free, "stop flag must be signal safe");
  void request() { flag_.store(true, std::memory_order_relaxed); }
  void clear() { flag_.store(false, std::memory_order_relaxed); }
  bool requested() const { return flag_.load(std::memory_order_relaxed); }

 private:
  std::atomic<bool> flag_{false};
};

inline double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// A number in messages: 1e-06 rather than std::to_string's 0.000001.
inline std::string formatNumber(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace ocelot::solvers
