#pragma once
/// @file progress_bar.hpp
/// A progress bar on stderr for the CLI: a stage's bar appears only once the stage has run for a
/// second, and only when stderr is a terminal (logs stay clean); `--quiet` disables it.

#include "hexembed/core/progress.hpp"

#include <chrono>
#include <string>

namespace hexembed::cli {

/// Stateful progress printer; `hook()` gives the ProgressFn to pass to library stages.
class ProgressBar {
 public:
  explicit ProgressBar(bool enabled);
  ~ProgressBar();
  /// A hook that updates this bar (never cancels).
  ProgressFn hook();
  /// Clears the bar line if one is shown.
  void finish();
  /// What the current stage has reached (e.g. inverted hexes and the worst quality), shown after
  /// its bar until the stage changes.
  void set_detail(std::string detail);

 private:
  void update(std::string_view stage, double fraction);
  void draw();
  bool enabled_;
  bool shown_ = false;
  std::string stage_;
  std::string detail_;
  double fraction_ = 0.0;
  std::chrono::steady_clock::time_point stage_start_;
  std::chrono::steady_clock::time_point last_draw_;
};

}  // namespace hexembed::cli
