#include "progress_bar.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>

namespace hexembed::cli {

ProgressBar::ProgressBar(bool enabled) : enabled_(enabled && ::isatty(STDERR_FILENO) == 1) {}

ProgressBar::~ProgressBar() { finish(); }

ProgressFn ProgressBar::hook() {
  if (!enabled_) return {};
  return [this](std::string_view stage, double fraction) {
    update(stage, fraction);
    return true;
  };
}

void ProgressBar::update(std::string_view stage, double fraction) {
  const auto now = std::chrono::steady_clock::now();
  if (stage != stage_) {
    finish();
    stage_ = std::string(stage);
    detail_.clear();
    stage_start_ = now;
  }
  fraction_ = std::clamp(fraction, 0.0, 1.0);
  if (now - stage_start_ < std::chrono::seconds(1)) return;
  if (shown_ && now - last_draw_ < std::chrono::milliseconds(100) && fraction < 1.0) return;
  draw();
}

void ProgressBar::set_detail(std::string detail) {
  if (!enabled_) return;
  detail_ = std::move(detail);
  if (std::chrono::steady_clock::now() - stage_start_ >= std::chrono::seconds(1)) draw();
}

void ProgressBar::draw() {
  last_draw_ = std::chrono::steady_clock::now();
  constexpr int kWidth = 30;
  const int filled = static_cast<int>(fraction_ * kWidth);
  std::string bar(static_cast<std::size_t>(filled), '#');
  bar.resize(kWidth, '.');
  std::fputs(fmt::format("\r{:<18} [{}] {:3.0f}% {}\033[K", stage_, bar, 100.0 * fraction_, detail_).c_str(), stderr);
  std::fflush(stderr);
  shown_ = true;
}

void ProgressBar::finish() {
  if (shown_) {
    std::fputs("\r\033[K", stderr);
    std::fflush(stderr);
    shown_ = false;
  }
}

}  // namespace hexembed::cli
