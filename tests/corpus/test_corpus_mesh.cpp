// Corpus tier: the triangle meshes of ../shared/models/visible through import_model (skipped when the
// folder is absent). Prints a table of the B-Rep counts; checks topology computed here from the
// imported triangles (Euler characteristic, shells) against what the models are known to be.
#include "hexembed/brep/finalize.hpp"
#include "hexembed/cad/import.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <map>
#include <numeric>
#include <set>

namespace hexembed {
namespace {

struct Topology {
  Index points = 0, edges = 0, triangles = 0, shells = 0;
  [[nodiscard]] Index euler() const { return points - edges + triangles; }
};

/// Euler characteristic and connected shells of the union of all surfaces, from the triangles alone.
Topology topology(const BRep& b) {
  Topology t;
  std::set<std::pair<Index, Index>> edges;
  std::vector<Index> parent(b.points.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](Index x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  std::set<Index> used;
  for (const Surface& s : b.surfaces)
    for (const Triangle& tr : s.triangles) {
      ++t.triangles;
      for (int k = 0; k < 3; ++k) {
        used.insert(tr[k]);
        edges.insert(std::minmax(tr[k], tr[(k + 1) % 3]));
        parent[find(tr[k])] = find(tr[(k + 1) % 3]);
      }
    }
  t.points = static_cast<Index>(used.size());
  t.edges = static_cast<Index>(edges.size());
  std::set<Index> roots;
  for (const Index p : used) roots.insert(find(p));
  t.shells = static_cast<Index>(roots.size());
  return t;
}

TEST(CorpusMesh, VisibleTriangleMeshesImport) {
  const std::vector<std::string> models = {"c3d_fandisk.obj", "cino_3holes.obj", "cino_cube_minus_sphere.obj",
                                           "netgen_hinge.stl", "occt_sh1.stl"};
  int found = 0;
  std::printf("%-28s %8s %9s %5s %5s %5s %4s %6s %6s %8s\n", "model", "points", "triangles", "V", "C", "S", "Vol",
              "shells", "euler", "seconds");
  for (const std::string& name : models) {
    const auto path = test::shared_model("visible/" + name);
    if (path.empty()) {
      std::printf("%-28s (absent)\n", name.c_str());
      continue;
    }
    ++found;
    const auto t0 = std::chrono::steady_clock::now();
    BRep b;
    ASSERT_NO_THROW(b = import_model(path)) << name;
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const Topology topo = topology(b);
    std::printf("%-28s %8zu %9d %5d %5d %5d %4d %6d %6d %8.3f\n", name.c_str(), b.points.size(), topo.triangles,
                b.num_vertices(), b.num_curves(), b.num_surfaces(), b.num_volumes(), topo.shells, topo.euler(), secs);
    for (const std::string& w : b.info.warnings) std::printf("    warning: %s\n", w.c_str());
    EXPECT_GT(b.num_surfaces(), 0) << name;
    EXPECT_GE(b.num_volumes(), 1) << name;
    for (VolumeId v = 0; v < b.num_volumes(); ++v) EXPECT_GT(enclosed_volume(b, v), 0.0) << name;
    EXPECT_EQ(topo.euler() % 2, 0) << name << ": closed orientable shells have an even Euler characteristic";
    if (name == "cino_3holes.obj") {
      EXPECT_EQ(b.num_volumes(), 1);
      EXPECT_EQ(topo.shells, 1);
      EXPECT_EQ(topo.euler(), -4);  // genus 3: 2 - 2 g
    }
    if (name == "cino_cube_minus_sphere.obj") {
      // One volume. The file is a cube with a spherical notch cut out of one corner (one shell of
      // genus 0), not a cube with a spherical cavity, which would make two shells of Euler
      // characteristic 2 each.
      EXPECT_EQ(b.num_volumes(), 1);
      EXPECT_EQ(topo.shells, 1);
      EXPECT_EQ(topo.euler(), 2);
    }
    // The others, as counted apart from hexembed (meshio + scipy on the files, exact duplicate points
    // merged): one shell each, Euler characteristic 2 (fandisk), -8 (hinge, genus 5), -2 (sh1, genus 2).
    const std::map<std::string, Index> euler = {{"c3d_fandisk.obj", 2}, {"netgen_hinge.stl", -8}, {"occt_sh1.stl", -2}};
    if (const auto it = euler.find(name); it != euler.end()) {
      EXPECT_EQ(b.num_volumes(), 1) << name;
      EXPECT_EQ(topo.shells, 1) << name;
      EXPECT_EQ(topo.euler(), it->second) << name;
      EXPECT_GT(b.num_curves(), 0) << name;  // each has sharp features
    }
  }
  if (found == 0) GTEST_SKIP() << "../shared/models/visible is absent";
}

}  // namespace
}  // namespace hexembed
