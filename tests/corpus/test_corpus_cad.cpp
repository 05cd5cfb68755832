// Corpus tier of the CAD import: every CAD file in ../shared/models/paper and the single-solid CAD
// files in ../shared/models/visible (from SOURCES.tsv; HEXEMBED_CORPUS_CAD_ALL=1 adds the assemblies)
// are imported and their B-Rep entity counts compared with an independent oracle, cad_counts.py,
// which opens the file with gmsh's OpenCASCADE kernel, fragments multiple volumes and counts as
// ../shared/tools/hexcheck.py's check_cad does. Skips when ../shared or python3-gmsh is absent.
#include "hexembed/brep/finalize.hpp"
#include "hexembed/cad/import.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace hexembed {
namespace {

namespace fs = std::filesystem;

bool is_cad(const fs::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e == ".step" || e == ".stp" || e == ".igs" || e == ".iges" || e == ".brep" || e == ".brp";
}

std::vector<std::string> split_tabs(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string f;
  while (std::getline(ss, f, '\t')) out.push_back(f);
  return out;
}

/// Visible files that hold one solid (or a surface set that closes one), from SOURCES.tsv's
/// single_or_assembly column; every visible CAD file when `all` (or without SOURCES.tsv).
std::vector<fs::path> visible_files(const fs::path& models, bool all) {
  std::vector<fs::path> out;
  std::map<std::string, std::string> kind;
  std::ifstream tsv(models / "SOURCES.tsv");
  std::string line;
  std::vector<std::string> header;
  if (std::getline(tsv, line)) header = split_tabs(line);
  const auto col = std::find(header.begin(), header.end(), "single_or_assembly");
  const std::size_t kind_col = static_cast<std::size_t>(col - header.begin());
  while (std::getline(tsv, line)) {
    const auto f = split_tabs(line);
    if (f.size() > kind_col && col != header.end()) kind[f[0]] = f[kind_col];
  }
  for (const auto& e : fs::directory_iterator(models / "visible")) {
    if (!e.is_regular_file() || !is_cad(e.path())) continue;
    const auto it = kind.find(e.path().filename().string());
    const bool single = it == kind.end() || it->second == "single solid" || it->second.rfind("surfaces only", 0) == 0;
    if (all || kind.empty() || single) out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

struct Oracle {
  bool ok = false;
  std::string error;
  long points = 0, curves = 0, surfaces = 0, volumes = 0, flagged = 0;
};

/// Runs cad_counts.py once over all files; lines without a known file prefix (OpenCASCADE chatter) are skipped.
std::map<std::string, Oracle> run_oracle(const std::vector<fs::path>& files) {
  std::string cmd = "/usr/bin/python3 '" + (fs::path(HEXEMBED_SOURCE_DIR) / "tests/corpus/cad_counts.py").string() + "'";
  for (const fs::path& f : files) cmd += " '" + f.string() + "'";
  std::string out;
  test::run_command(cmd, &out);
  std::map<std::string, Oracle> result;
  std::stringstream ss(out);
  std::string line;
  while (std::getline(ss, line)) {
    const auto f = split_tabs(line);
    if (f.size() < 3) continue;
    Oracle o;
    if (f[1] == "ERROR") {
      o.error = f[2];
    } else if (f.size() >= 6) {
      o.ok = true;
      o.points = std::stol(f[1]);
      o.curves = std::stol(f[2]);
      o.surfaces = std::stol(f[3]);
      o.volumes = std::stol(f[4]);
      o.flagged = std::stol(f[5]);
    }
    result[f[0]] = o;
  }
  return result;
}

TEST(CorpusCad, CountsMatchTheGmshOracle) {
  const fs::path shared = test::shared_dir();
  if (shared.empty()) GTEST_SKIP() << "../shared is absent: corpus tier skipped";
  if (!test::have_python_oracles()) GTEST_SKIP() << "/usr/bin/python3 with gmsh, numpy, scipy is absent";
  const fs::path models = shared / "models";
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(models / "paper"))
    if (e.is_regular_file() && is_cad(e.path())) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  const char* all = std::getenv("HEXEMBED_CORPUS_CAD_ALL");
  for (const fs::path& p : visible_files(models, all != nullptr && std::string(all) == "1")) files.push_back(p);
  ASSERT_FALSE(files.empty());

  const auto oracle = run_oracle(files);
  std::printf("\n%-40s %-18s %-18s %8s  %s\n", "model", "ours V/C/S/B", "gmsh V/C/S/B", "ms", "note");
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.string());
    const std::string name = file.parent_path().filename().string() + "/" + file.filename().string();
    const auto it = oracle.find(file.string());
    ASSERT_NE(it, oracle.end()) << "the oracle printed nothing for " << file;
    const Oracle& o = it->second;
    ASSERT_TRUE(o.ok) << "the oracle failed: " << o.error;
    const auto t0 = std::chrono::steady_clock::now();
    BRep b;
    try {
      b = import_cad(file);
    } catch (const std::exception& e) {
      ADD_FAILURE() << "import failed: " << e.what();
      std::printf("%-40s %-18s %ld/%ld/%ld/%ld  import failed\n", name.c_str(), "-", o.points, o.curves, o.surfaces,
                  o.volumes);
      continue;
    }
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    const std::string ours = std::to_string(b.num_vertices()) + "/" + std::to_string(b.num_curves()) + "/" +
                             std::to_string(b.num_surfaces()) + "/" + std::to_string(b.num_volumes());
    const std::string theirs = std::to_string(o.points) + "/" + std::to_string(o.curves) + "/" +
                               std::to_string(o.surfaces) + "/" + std::to_string(o.volumes);
    std::string note;
    if (o.flagged > 0)
      note = std::to_string(o.flagged) + " kernel-degenerate edge(s) longer than hexcheck's 1e-9*diag (not curves here)";
    std::printf("%-40s %-18s %-18s %8.0f  %s\n", name.c_str(), ours.c_str(), theirs.c_str(), ms, note.c_str());
    EXPECT_EQ(b.num_vertices(), o.points);
    EXPECT_EQ(b.num_curves(), o.curves - o.flagged);
    EXPECT_EQ(b.num_surfaces(), o.surfaces);
    EXPECT_EQ(b.num_volumes(), o.volumes);
    for (VolumeId v = 0; v < b.num_volumes(); ++v) EXPECT_GT(enclosed_volume(b, v), 0.0);
  }
  std::fflush(stdout);
}

}  // namespace
}  // namespace hexembed
