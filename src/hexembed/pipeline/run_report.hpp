#pragma once
/// @file run_report.hpp
/// The report of a meshing run (what `hexembed mesh --report R.json` writes): per-stage wall times
/// and peak memory, and the figures `mesh_model` puts in (counts, verifier findings, per-entity
/// diagnostics, quality; see report.hpp).

#include <nlohmann/json.hpp>

#include <chrono>
#include <filesystem>
#include <string>

namespace hexembed {

/// Collects stage timings and figures of one run; `write` stores it atomically. The clock starts
/// when it is made. Peak memory is the process's (getrusage), so with runs in several threads it
/// counts them all.
class RunReport {
 public:
  RunReport();
  /// Starts timing `stage` (ends the previous one).
  void begin(const std::string& stage);
  /// Ends the current stage, recording under "stages" its name, wall time (seconds) and the peak
  /// memory so far (bytes). No-op when no stage is open.
  void end();
  /// The figures: data()["counts"]["hexes"] = ...
  nlohmann::json& data() { return json_; }
  [[nodiscard]] const nlohmann::json& data() const { return json_; }
  /// Ends any open stage, adds "total_seconds" (since construction) and "peak_memory_bytes", and
  /// writes the JSON to `path` (atomically: no partial file). Throws IOError.
  void write(const std::filesystem::path& path);

 private:
  nlohmann::json json_;
  std::string stage_;
  std::chrono::steady_clock::time_point start_, stage_start_;
};

}  // namespace hexembed
