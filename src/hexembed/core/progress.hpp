#pragma once
/// @file progress.hpp
/// Progress and cancellation hook passed to every long-running stage (in the spirit of OpenVDB's
/// interrupter): stages call it with their name and a fraction in [0, 1]; when it returns false the
/// stage throws `Cancelled` at the next safe point.

#include <functional>
#include <string_view>

namespace hexembed {

/// Called as `progress(stage, fraction)`; return false to cancel. An empty function never cancels.
using ProgressFn = std::function<bool(std::string_view stage, double fraction)>;

/// Report progress; throws `Cancelled` if the hook returns false. No-op for an empty hook.
void report_progress(const ProgressFn& progress, std::string_view stage, double fraction);

/// A stage's options with `fallback` as its hook unless it has one of its own (for pipelines that
/// pass one hook to the stages they run). `Options` has a `progress` member of type ProgressFn.
template <class Options>
Options with_progress(Options options, const ProgressFn& fallback) {
  if (!options.progress) options.progress = fallback;
  return options;
}

}  // namespace hexembed
