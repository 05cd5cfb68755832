#include "run_limits.hpp"

#include <fmt/format.h>

#include <atomic>
#include <cstring>
#include <utility>

namespace hexembed::cli {

namespace {

/// The signal received (0: none). A lock-free atomic: the only thing the handler touches.
std::atomic<int> g_signal{0};
static_assert(std::atomic<int>::is_always_lock_free);

extern "C" void record_signal(int sig) { g_signal.store(sig, std::memory_order_relaxed); }

/// Records `sig` from now on, unless the process was started with it ignored (nohup, a background
/// job of a script): that choice of the caller is kept. Returns the previous action.
struct sigaction install(int sig) {
  struct sigaction sa {
  }, old{};
  sigaction(sig, nullptr, &old);
  if (old.sa_handler == SIG_IGN) return old;
  sa.sa_handler = record_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND;  // a second signal takes its default action
  sigaction(sig, &sa, nullptr);
  return old;
}

}  // namespace

RunLimits::RunLimits(double time_limit_s) : time_limit_s_(time_limit_s) {
  g_signal.store(0);
  if (time_limit_s > 0)
    deadline_ = std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                       std::chrono::duration<double>(time_limit_s));
  old_int_ = install(SIGINT);
  old_term_ = install(SIGTERM);
}

RunLimits::~RunLimits() {
  sigaction(SIGINT, &old_int_, nullptr);
  sigaction(SIGTERM, &old_term_, nullptr);
}

bool RunLimits::stop() const {
  return g_signal.load(std::memory_order_relaxed) != 0 || (deadline_ && std::chrono::steady_clock::now() >= *deadline_);
}

ProgressFn RunLimits::track(ProgressFn inner) {
  return [this, inner = std::move(inner)](std::string_view stage, double fraction) {
    {
      const std::lock_guard<std::mutex> lock(stage_mutex_);
      if (stage_ != stage) stage_.assign(stage);
    }
    return !inner || inner(stage, fraction);
  };
}

std::string RunLimits::stage() const {
  const std::lock_guard<std::mutex> lock(stage_mutex_);
  return stage_;
}

int RunLimits::exit_code() const {
  const int sig = g_signal.load();
  return sig != 0 ? 128 + sig : 1;
}

std::string RunLimits::message() const {
  const int sig = g_signal.load();
  const std::string what = sig == SIGINT    ? "interrupted (SIGINT)"
                           : sig == SIGTERM ? "terminated (SIGTERM)"
                           : sig != 0       ? fmt::format("stopped by signal {}", sig)
                                            : fmt::format("time limit of {:g} s reached", time_limit_s_);
  return fmt::format("{} in stage '{}'; no output written", what, stage());
}

}  // namespace hexembed::cli
