// Tests of complete/pillow.cpp: the sheets keep the mesh valid (verifier), give every sheet hex one
// boundary face, leave ownership of the boundary unchanged and remove quads folding on a curve.
#include "hexembed/complete/pillow.hpp"

#include "hexembed/mesh/structured.hpp"
#include "hexembed/verify/verify.hpp"
#include "support_complete.hpp"

#include <gtest/gtest.h>

#include <map>
#include <set>

namespace hexembed {
namespace {

/// A quad's nodes sorted: the same key for a quad and the hex face it lies on.
std::array<Index, 4> sorted(std::array<Index, 4> k) {
  std::sort(k.begin(), k.end());
  return k;
}

/// Face f (a row of kHexFaces) of hex h, sorted.
template <class Face>
std::array<Index, 4> sorted_face(const std::array<Index, 8>& h, const Face& f) {
  return sorted({h[static_cast<std::size_t>(f[0])], h[static_cast<std::size_t>(f[1])],
                 h[static_cast<std::size_t>(f[2])], h[static_cast<std::size_t>(f[3])]});
}

/// Per hex, how many of its faces are quads of the mesh.
std::vector<int> boundary_faces_per_hex(const HexMesh& m) {
  std::set<std::array<Index, 4>> quads;
  for (const auto& q : m.quads) quads.insert(sorted(q));
  std::vector<int> out;
  for (const auto& h : m.hexes) {
    int n = 0;
    for (const auto& f : kHexFaces) n += quads.count(sorted_face(h, f)) ? 1 : 0;
    out.push_back(n);
  }
  return out;
}

TEST(PillowSurfaces, BoxGetsOneLayerWithOneBoundaryFaceEach) {
  HexMesh m = structured_box_mesh(Vec3(0, 0, 0), Vec3(3, 3, 3), {3, 3, 3});
  const auto quads = m.quads;
  const auto owners = m.node_owner;
  const PillowReport r = pillow_surfaces(m);
  EXPECT_EQ(r.new_hexes, 54);  // one per boundary quad
  EXPECT_EQ(r.new_nodes, 56);  // 64 nodes, 8 inside
  EXPECT_EQ(m.num_hexes(), 27 + 54);
  const auto faces = boundary_faces_per_hex(m);
  for (Index h = 0; h < m.num_hexes(); ++h) EXPECT_EQ(faces[static_cast<std::size_t>(h)], h < 27 ? 0 : 1) << h;
  EXPECT_EQ(m.quads, quads);  // the boundary keeps its nodes and ownership
  for (std::size_t n = 0; n < owners.size(); ++n) EXPECT_EQ(m.node_owner[n], owners[n]);
  const VerifyReport v = verify_mesh(m);
  EXPECT_TRUE(v.ok()) << v.failures[0];
}

TEST(PillowSurfaces, InterfaceGetsASheetOnEachSide) {
  HexMesh m = structured_lattice_mesh({std::vector<double>{0, 1, 2}, {0, 1}, {0, 1}}, {0, 1}, {2, 2, 2});
  const Index before = m.num_hexes();
  const PillowReport r = pillow_surfaces(m);
  // Each volume: its 5 outer surfaces and the interface, 4 quads each.
  EXPECT_EQ(r.new_hexes, 2 * 6 * 4);
  EXPECT_EQ(m.num_hexes(), before + 48);
  const VerifyReport v = verify_mesh(m);
  EXPECT_TRUE(v.ok()) << v.failures[0];
}

TEST(PillowCurves, NoQuadFoldsAfterwardsAndTheMeshStaysValid) {
  const BRep b = generate_model("pyramid4");
  HexMesh m = test::base_mesh(b, 20);
  Index folding = 0;
  for (Index q = 0; q < static_cast<Index>(m.quads.size()); ++q) folding += quad_folds_on_curve(m, q) ? 1 : 0;
  ASSERT_GT(folding, 0) << "the pyramid's diagonal curves should fold quads of the base mesh";
  const VerifyReport before = verify_mesh(m);
  pillow_surfaces(m);
  Index surfaces = 0;
  const PillowReport r = pillow_curves(m, {}, &surfaces);
  EXPECT_EQ(surfaces, 5);  // every face of the pyramid has a diagonal curve
  EXPECT_GT(r.new_hexes, 0);
  for (Index q = 0; q < static_cast<Index>(m.quads.size()); ++q) EXPECT_FALSE(quad_folds_on_curve(m, q)) << q;
  const VerifyReport after = verify_mesh(m);
  ASSERT_TRUE(after.ok()) << after.failures[0];
  EXPECT_EQ(after.surface_euler, before.surface_euler);  // each surface keeps its patch topology
  // A convex corner gets fewer than two hexes per surface at its vertex node (the corner quads stay
  // out of the layers; without that each of the 3 surfaces' rings would put 2 hexes there).
  for (Index v = 0; v < b.num_vertices(); ++v) {
    const Index n = m.vertex_node[static_cast<std::size_t>(v)];
    const auto k = std::count_if(m.hexes.begin(), m.hexes.end(),
                                 [&](const auto& h) { return std::find(h.begin(), h.end(), n) != h.end(); });
    if (v != 4) EXPECT_LT(k, 6) << "base corner vertex " << v;  // the apex (valence 4) aside
  }
}

TEST(PillowCurves, BoxHasNothingToDo) {
  HexMesh m = structured_box_mesh(Vec3(0, 0, 0), Vec3(2, 2, 2), {2, 2, 2});
  pillow_surfaces(m);
  const Index hexes = m.num_hexes();
  Index surfaces = -1;
  pillow_curves(m, {}, &surfaces);
  EXPECT_EQ(surfaces, 0);
  EXPECT_EQ(m.num_hexes(), hexes);
}

TEST(PillowCurves, InterfacesGetATwoSidedSheet) {
  // Two unit cubes side by side, 2x2x2 hexes each. The interface x = 1 has four rim curves; giving
  // two of them one curve id makes the interface's corner quad fold on that curve, the case where a
  // curve sheet used to move the interface quads onto one side's copies and tear them from the
  // other side's hexes.
  HexMesh m = structured_lattice_mesh({std::vector<double>{0, 1, 2}, {0, 1}, {0, 1}}, {0, 1}, {2, 2, 2});
  Index iface = kNone;
  for (Index s = 0; s < m.topology.num_surfaces(); ++s)
    if (m.topology.surface_volumes[static_cast<std::size_t>(s)][1] != kNone) iface = s;
  ASSERT_NE(iface, kNone);
  // A copy: `m` is replaced below, and its tables with it.
  const std::vector<Index> rim = m.topology.surface_curves[static_cast<std::size_t>(iface)];
  ASSERT_GE(rim.size(), 2u);
  // Merge two rim curves that meet at a corner of the interface (the first pair that folds a quad).
  auto folding_quads = [&](const HexMesh& mm) {
    Index n = 0;
    for (Index q = 0; q < static_cast<Index>(mm.quads.size()); ++q)
      if (mm.quad_surface[static_cast<std::size_t>(q)] == iface) n += quad_folds_on_curve(mm, q) ? 1 : 0;
    return n;
  };
  bool merged = false;
  for (std::size_t i = 0; i < rim.size() && !merged; ++i)
    for (std::size_t j = i + 1; j < rim.size() && !merged; ++j) {
      HexMesh t = m;
      for (std::size_t l = 0; l < t.lines.size(); ++l)
        if (t.line_curve[l] == rim[j]) t.line_curve[l] = rim[i];
      if (folding_quads(t) > 0) m = std::move(t), merged = true;
    }
  ASSERT_TRUE(merged) << "two rim curves merged should fold a corner quad of the interface";
  pillow_surfaces(m);
  // The merged curves break the B-Rep tables on purpose (curve j keeps its id but loses its lines):
  // the sheet must add no finding of its own.
  const VerifyReport before = verify_mesh(m);
  Index surfaces = 0;
  const PillowReport r = pillow_curves(m, {}, &surfaces);
  // The interface gets a two-sided sheet: its fold is gone and the mesh is still valid.
  EXPECT_EQ(surfaces, 1);
  EXPECT_GT(r.new_hexes, 0);
  EXPECT_EQ(folding_quads(m), 0);
  const VerifyReport after = verify_mesh(m);
  EXPECT_EQ(after.failures, before.failures);
  EXPECT_EQ(after.surface_euler, before.surface_euler);
  // The sheet's hexes on each side belong to that side's volume: both volumes gain hexes.
  std::map<Index, Index> per_volume;
  for (Index v : m.hex_volume) ++per_volume[v];
  EXPECT_EQ(per_volume.size(), 2u);
  EXPECT_EQ(per_volume[0], per_volume[1]);  // the model is symmetric about the interface
  // Every interface quad is still a face of two hexes (one per side), every other quad of one.
  std::map<std::array<Index, 4>, int> uses;
  for (const auto& h : m.hexes)
    for (const auto& f : kHexFaces) ++uses[sorted_face(h, f)];
  for (std::size_t q = 0; q < m.quads.size(); ++q) {
    const int want = m.quad_surface[q] == iface ? 2 : 1;
    EXPECT_EQ(uses[sorted(m.quads[q])], want) << "quad " << q << " of surface " << m.quad_surface[q];
  }
}

}  // namespace
}  // namespace hexembed
