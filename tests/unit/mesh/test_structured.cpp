// Tests of mesh/structured.cpp: structured_box_mesh has box_brep's topology (same numbering), every
// owned node lies on its B-Rep entity, quads face outward, hexes are positive, lines run from each
// curve's start vertex to its end vertex.

#include "hexembed/mesh/structured.hpp"

#include "hexembed/brep/primitives.hpp"
#include "hexembed/brep/query.hpp"
#include "hexembed/core/errors.hpp"
#include "hexembed/mesh/from_embedding.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <vector>

namespace hexembed {
namespace {

const Vec3 kLo(-0.5, 1.0, 2.0), kHi(1.5, 1.75, 4.0);

/// The mesh topology `t` equals `want` (topology_of of the B-Rep the generator mirrors).
void expect_same_topology(const MeshTopology& t, const MeshTopology& want) {
  EXPECT_EQ(t.num_vertices, want.num_vertices);
  EXPECT_EQ(t.curve_vertices, want.curve_vertices);
  EXPECT_EQ(t.surface_curves, want.surface_curves);
  EXPECT_EQ(t.volume_surfaces, want.volume_surfaces);
  EXPECT_EQ(t.surface_volumes, want.surface_volumes);
  ASSERT_EQ(t.vertex_points.size(), want.vertex_points.size());
  for (std::size_t v = 0; v < want.vertex_points.size(); ++v) EXPECT_EQ(t.vertex_points[v], want.vertex_points[v]);
  EXPECT_EQ(t.volume_names, want.volume_names);
}

TEST(StructuredBox, TopologyIsBoxBReps) {
  const HexMesh m = structured_box_mesh(kLo, kHi, {3, 2, 4});
  EXPECT_NO_THROW(validate_arrays(m));
  expect_same_topology(m.topology, topology_of(box_brep(kLo, kHi, 1)));
  EXPECT_EQ(m.num_hexes(), 3 * 2 * 4);
  EXPECT_EQ(m.num_nodes(), 4 * 3 * 5);
  EXPECT_EQ(m.quads.size(), 2u * (2 * 4 + 3 * 4 + 3 * 2));
  EXPECT_EQ(m.lines.size(), 4u * (3 + 2 + 4));
}

TEST(StructuredBox, OwnedNodesLieOnTheirBRepEntity) {
  const HexMesh m = structured_box_mesh(kLo, kHi, {3, 2, 4});
  const BRep b = box_brep(kLo, kHi, 1);
  const BRepQuery q(b);
  for (Index n = 0; n < m.num_nodes(); ++n) {
    const EntityRef o = m.node_owner[n];
    const Vec3& p = m.nodes[n];
    switch (o.dim) {
      case Dim::Vertex: EXPECT_EQ(p, b.vertex_point(o.id)) << n; EXPECT_EQ(m.vertex_node[o.id], n); break;
      case Dim::Curve: EXPECT_LT(q.closest_on_curve(o.id, p).distance, 1e-12) << n; break;
      case Dim::Surface: EXPECT_LT(q.closest_on_surface(o.id, p).distance, 1e-12) << n; break;
      case Dim::Volume: EXPECT_EQ(q.locate(p), 0) << n; break;
      case Dim::None: ADD_FAILURE() << "node " << n << " has no owner";
    }
  }
}

TEST(StructuredBox, OrientationAndOrder) {
  const HexMesh m = structured_box_mesh(kLo, kHi, {2, 3, 2});
  const BRep b = box_brep(kLo, kHi, 1);
  const BRepQuery q(b);
  for (const auto& h : m.hexes) {
    const Vec3 a = m.nodes[h[1]] - m.nodes[h[0]], c = m.nodes[h[3]] - m.nodes[h[0]], d = m.nodes[h[4]] - m.nodes[h[0]];
    EXPECT_GT(a.dot(c.cross(d)), 0);
  }
  // Quad normals point out of the volume, as the B-Rep surface's normal does.
  for (std::size_t i = 0; i < m.quads.size(); ++i) {
    const auto& f = m.quads[i];
    const Vec3 n = (m.nodes[f[1]] - m.nodes[f[0]]).cross(m.nodes[f[3]] - m.nodes[f[0]]);
    const Vec3 centre = 0.25 * (m.nodes[f[0]] + m.nodes[f[1]] + m.nodes[f[2]] + m.nodes[f[3]]);
    EXPECT_GT(n.dot(q.closest_on_surface(m.quad_surface[i], centre).normal), 0) << "quad " << i;
  }
  // Each curve's lines form a chain from its start vertex's node to its end vertex's node.
  for (Index c = 0; c < 12; ++c) {
    std::vector<std::array<Index, 2>> chain;
    for (std::size_t i = 0; i < m.lines.size(); ++i)
      if (m.line_curve[i] == c) chain.push_back(m.lines[i]);
    ASSERT_FALSE(chain.empty());
    EXPECT_EQ(chain.front()[0], m.vertex_node[m.topology.curve_vertices[c][0]]) << c;
    EXPECT_EQ(chain.back()[1], m.vertex_node[m.topology.curve_vertices[c][1]]) << c;
    for (std::size_t i = 1; i < chain.size(); ++i) EXPECT_EQ(chain[i][0], chain[i - 1][1]) << c;
  }
}

/// Lattices: two boxes sharing a face, eight cubes meeting at a vertex, a box with a cavity.
struct LatticeCase {
  const char* name;
  std::array<std::vector<double>, 3> planes;
  std::vector<Index> labels;
};
std::vector<LatticeCase> lattices() {
  return {{"two_boxes", {{{0, 1, 2}, {0, 1}, {0, 1}}}, {0, 1}},
          {"eight_cubes", {{{0, 1, 2}, {0, 1, 2}, {0, 1, 2}}}, {0, 1, 2, 3, 4, 5, 6, 7}},
          {"cavity", {{{0, 1, 2, 3}, {0, 1, 2, 3}, {0, 1, 2, 3}}}, [] {
             std::vector<Index> l(27, 0);
             l[13] = kNone;
             return l;
           }()}};
}

TEST(StructuredLattice, TopologyIsLatticeBReps) {
  for (const auto& c : lattices()) {
    SCOPED_TRACE(c.name);
    const HexMesh m = structured_lattice_mesh(c.planes, c.labels, {2, 3, 2});
    EXPECT_NO_THROW(validate_arrays(m));
    const BRep b = lattice_brep(c.planes, c.labels, 1);
    expect_same_topology(m.topology, topology_of(b));
    // Owned nodes on their entity; quads facing out of their surface's inner volume.
    const BRepQuery q(b);
    for (Index n = 0; n < m.num_nodes(); ++n) {
      const EntityRef o = m.node_owner[n];
      const Vec3& p = m.nodes[n];
      if (o.dim == Dim::Vertex) EXPECT_EQ(p, b.vertex_point(o.id));
      if (o.dim == Dim::Curve) EXPECT_LT(q.closest_on_curve(o.id, p).distance, 1e-12);
      if (o.dim == Dim::Surface) EXPECT_LT(q.closest_on_surface(o.id, p).distance, 1e-12);
      if (o.dim == Dim::Volume) EXPECT_EQ(q.locate(p), o.id);
    }
    for (std::size_t i = 0; i < m.quads.size(); ++i) {
      const auto& f = m.quads[i];
      const Vec3 nrm = (m.nodes[f[1]] - m.nodes[f[0]]).cross(m.nodes[f[3]] - m.nodes[f[0]]);
      const Vec3 centre = 0.25 * (m.nodes[f[0]] + m.nodes[f[1]] + m.nodes[f[2]] + m.nodes[f[3]]);
      EXPECT_GT(nrm.dot(q.closest_on_surface(m.quad_surface[i], centre).normal), 0) << "quad " << i;
    }
  }
}

TEST(StructuredLattice, CavityNodesAreNotCreated) {
  const auto c = lattices()[2];
  const HexMesh m = structured_lattice_mesh(c.planes, c.labels, {1, 1, 1});
  EXPECT_EQ(m.num_nodes(), 4 * 4 * 4);  // the empty centre cell has no interior nodes at n = 1
  EXPECT_EQ(m.num_hexes(), 26);
  const HexMesh m2 = structured_lattice_mesh(c.planes, c.labels, {2, 2, 2});
  EXPECT_EQ(m2.num_nodes(), 7 * 7 * 7 - 1);  // the centre cell's one interior node is unused
  EXPECT_THROW(structured_lattice_mesh(c.planes, std::vector<Index>(27, kNone), {1, 1, 1}), InvalidInput);
  EXPECT_THROW(structured_lattice_mesh(c.planes, std::vector<Index>(26, 0), {1, 1, 1}), InvalidInput);
  EXPECT_THROW(structured_lattice_mesh(c.planes, std::vector<Index>(27, 1), {1, 1, 1}), InvalidInput);
}

TEST(StructuredBox, BadInputsAreRefused) {
  EXPECT_THROW(structured_box_mesh(kLo, kHi, {0, 1, 1}), InvalidInput);
  EXPECT_THROW(structured_box_mesh(kHi, kLo, {1, 1, 1}), InvalidInput);
  EXPECT_THROW(structured_box_mesh(kLo, Vec3(1.5, 1.0, 4.0), {1, 1, 1}), InvalidInput);
}

}  // namespace
}  // namespace hexembed
