#include "hexembed/pipeline/run_report.hpp"

#include "hexembed/core/atomic_file.hpp"
#include "hexembed/core/memory.hpp"

namespace hexembed {

RunReport::RunReport() : start_(std::chrono::steady_clock::now()) { json_["stages"] = nlohmann::json::array(); }

void RunReport::begin(const std::string& stage) {
  end();
  stage_ = stage;
  stage_start_ = std::chrono::steady_clock::now();
}

void RunReport::end() {
  if (stage_.empty()) return;
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - stage_start_).count();
  json_["stages"].push_back({{"name", stage_}, {"seconds", s}, {"peak_memory_bytes", peak_memory_bytes()}});
  stage_.clear();
}

void RunReport::write(const std::filesystem::path& path) {
  end();
  json_["total_seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  json_["peak_memory_bytes"] = peak_memory_bytes();
  AtomicFile f(path);
  f.stream() << json_.dump(2) << '\n';
  f.commit();
}

}  // namespace hexembed
