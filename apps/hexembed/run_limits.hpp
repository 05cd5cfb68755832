#pragma once
/// @file run_limits.hpp
/// What ends `hexembed mesh` early from outside the pipeline: SIGINT and SIGTERM (a Ctrl-C, a job
/// scheduler) and `--time-limit`. Both reach the library only through its cancel hook
/// (MeshOptions::cancel), which the pipeline asks between stages and at every progress report, so
/// the run unwinds with Cancelled at its next safe point and the library never exits the process.

#include "hexembed/core/progress.hpp"

#include <chrono>
#include <csignal>
#include <mutex>
#include <optional>
#include <string>

namespace hexembed::cli {

/// One run's limits. While the object lives, SIGINT and SIGTERM only record the signal (the
/// handler is reset after the first one, so a second Ctrl-C ends the process at once, as a user
/// who insists expects); a signal the process was started with ignored stays ignored. The
/// destructor restores the previous handlers. One object at a time.
class RunLimits {
 public:
  /// `time_limit_s` in seconds from now; 0 = none.
  explicit RunLimits(double time_limit_s);
  ~RunLimits();
  RunLimits(const RunLimits&) = delete;
  RunLimits& operator=(const RunLimits&) = delete;

  /// A signal arrived or the time limit passed (thread-safe: the pipeline's workers ask it).
  [[nodiscard]] bool stop() const;
  /// `inner` (may be empty) wrapped so that the stage it last reported is remembered for `message`.
  ProgressFn track(ProgressFn inner);
  /// The process exit code for a run ended by `stop()`: 128 + the signal (130 for SIGINT, 143 for
  /// SIGTERM), or 1 for the time limit.
  [[nodiscard]] int exit_code() const;
  /// The error line for it (without the "hexembed: error: " prefix), naming the signal or the limit
  /// and the stage reached.
  [[nodiscard]] std::string message() const;

 private:
  [[nodiscard]] std::string stage() const;
  std::optional<std::chrono::steady_clock::time_point> deadline_;
  double time_limit_s_ = 0.0;
  struct sigaction old_int_ {
  }, old_term_{};
  mutable std::mutex stage_mutex_;
  std::string stage_ = "start";
};

}  // namespace hexembed::cli
