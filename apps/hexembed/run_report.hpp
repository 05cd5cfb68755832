#pragma once
/// @file run_report.hpp
/// The JSON report of a run (`--report R.json`): per-stage wall times, counts and peak memory.

#include <nlohmann/json.hpp>

#include <chrono>
#include <string>

namespace hexembed::cli {

/// Collects stage timings and figures; `write` stores it atomically.
class RunReport {
 public:
  RunReport();
  /// Starts timing `stage` (ends the previous one).
  void begin(const std::string& stage);
  /// Ends the current stage, recording its wall time and the peak memory so far.
  void end();
  /// Free-form figures: report()["counts"]["hexes"] = ...
  nlohmann::json& data() { return json_; }
  /// Ends any open stage, adds totals and writes the file (atomically). Throws IOError.
  void write(const std::string& path);

 private:
  nlohmann::json json_;
  std::string stage_;
  std::chrono::steady_clock::time_point start_, stage_start_;
};

}  // namespace hexembed::cli
