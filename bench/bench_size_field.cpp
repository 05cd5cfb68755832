// Benchmark: the size field (brep/size_field.hpp) of every model in ../shared/models/visible and
// ../shared/models/paper, imported as `hexembed info` and `hexembed mesh` import them (default
// options). Prints a row per model: triangles, sources, the smallest size with its kind and
// entities, the largest, the cells of a uniform grid at the smallest size over the bounding box,
// and the seconds `measure_size_field` took (against `measure_brep`, which shoots the same rays).
// Models that do not import are listed with the error. Skipped with a message when the corpus is
// absent. Usage: bench_size_field [substring of the model names to keep].
#include "hexembed/brep/measure.hpp"
#include "hexembed/brep/query.hpp"
#include "hexembed/brep/size_field.hpp"
#include "hexembed/cad/import.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace hexembed;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string entity(const EntityRef& e) {
  if (!e.valid()) return "";
  static const char* kShort[] = {"v", "c", "s", "V"};
  return fmt::format("{}{}", kShort[static_cast<int>(e.dim)], e.id);
}

std::string why(const SizeSource& s) {
  const std::string b = entity(s.feature.b);
  return fmt::format("{} {}{}", s.feature.kind, entity(s.feature.a), b.empty() ? "" : "/" + b);
}

/// The models of one corpus folder, sorted by name.
std::vector<fs::path> models(const fs::path& dir) {
  std::vector<fs::path> out;
  if (!fs::is_directory(dir)) return out;
  const std::vector<std::string> known = model_extensions();
  for (const auto& e : fs::directory_iterator(dir)) {
    std::string ext = e.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (std::find(known.begin(), known.end(), ext) != known.end()) out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  fs::path shared = HEXEMBED_SHARED_DIR;
  if (const char* env = std::getenv("HEXEMBED_SHARED_DIR")) shared = env;
  const std::string keep = argc > 1 ? argv[1] : "";
  std::vector<fs::path> files;
  for (const char* folder : {"visible", "paper"})
    for (const fs::path& p : models(shared / "models" / folder))
      if (keep.empty() || p.filename().string().find(keep) != std::string::npos) files.push_back(p);
  if (files.empty()) {
    std::printf("bench_size_field: no models under %s/models (skipped)\n", shared.c_str());
    return 0;
  }
  std::printf(
      "| model | triangles | sources | smallest | where, why | largest | uniform cells at smallest | measure_brep "
      "smallest / 2 | size field s | measure_brep s |\n");
  std::printf("|---|---:|---:|---:|---|---:|---:|---:|---:|---:|\n");
  for (const fs::path& file : files) {
    const std::string name = file.parent_path().filename().string() + "/" + file.filename().string();
    try {
      const BRep brep = import_model(file);
      const BRepQuery query(brep);
      std::size_t triangles = 0;
      for (const Surface& s : brep.surfaces) triangles += s.triangles.size();
      auto t0 = std::chrono::steady_clock::now();
      const SizeField field = measure_size_field(brep, query);
      const double t_field = seconds_since(t0);
      t0 = std::chrono::steady_clock::now();
      const BRepStats stats = measure_brep(brep, query);
      const double t_stats = seconds_since(t0);
      const SizeFieldSummary sum = summarize(field, 1);
      if (sum.sources == 0) {
        std::printf("| %s | %zu | 0 | - | - | - | - | - | %.2f | %.2f |\n", name.c_str(), triangles, t_field, t_stats);
        continue;
      }
      const SizeSource& s = sum.smallest_sources.front();
      std::printf("| %s | %zu | %zu | %.4g | (%.4g, %.4g, %.4g) %s | %.4g (%s) | %.3g | %.4g (%s) | %.2f | %.2f |\n",
                  name.c_str(), triangles, sum.sources, sum.smallest, s.feature.where.x(), s.feature.where.y(),
                  s.feature.where.z(), why(s).c_str(), sum.largest, sum.largest_source.feature.kind.c_str(),
                  sum.uniform_cells, 0.5 * stats.smallest_feature.size, stats.smallest_feature.kind.c_str(), t_field,
                  t_stats);
    } catch (const std::exception& e) {
      std::printf("| %s | import failed: %s |\n", name.c_str(), e.what());
    }
    std::fflush(stdout);
  }
  return 0;
}
