#pragma once
// Small helpers shared by the solver plugins. Header-only, internal to solvers/.
#include <atomic>
#include <chrono>
#include <cstdio>
#include <exception>
#include <memory>
#include <string>
#include <utility>

#include "ocelot/nlp.hpp"
#include "ocelot/plugin.hpp"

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

// Runs one NLP evaluation for a solver callback: times it, records a failure
// with the NLP's explanation, and keeps exceptions from unwinding through the
// solver library. Does not allocate unless an evaluation fails.
class GuardedEvaluation {
 public:
  void reset() {
    time_s_ = 0.0;
    failures_ = 0;
    exception_ = false;
    last_error_.clear();
    last_error_.reserve(512);
  }
  // `evaluate` returns false for NaN/Inf (then nlp.lastError() says where).
  template <class F>
  bool operator()(const SparseNlp& nlp, F&& evaluate) {
    ScopedTimer timer(time_s_);
    try {
      if (evaluate()) return true;
      last_error_ = nlp.lastError();
    } catch (const std::exception& e) {
      exception_ = true;
      last_error_ = std::string("exception: ") + e.what();
    }
    ++failures_;
    return false;
  }
  double timeSeconds() const { return time_s_; }
  int failures() const { return failures_; }
  bool threw() const { return exception_; }
  const std::string& lastError() const { return last_error_; }

 private:
  double time_s_ = 0.0;
  int failures_ = 0;
  bool exception_ = false;
  std::string last_error_;
};

// Registers solver class `S`, constructed from its validated Params.
template <class S>
void addSolverClass(PluginRegistrar& registrar, std::string name, std::string description,
                    Schema schema, std::string example_config) {
  registrar.addSolver(
      std::move(name), std::move(description), std::move(schema),
      [](const BuildContext&, const Params& params) -> std::shared_ptr<NlpSolver> {
        return std::make_shared<S>(params);
      },
      std::move(example_config));
}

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
