// Tests of mesh/hex_mesh.cpp (validate_arrays): a small consistent mesh passes, and each kind of
// inconsistency is refused with std::logic_error.

#include "hexembed/mesh/hex_mesh.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <functional>
#include <stdexcept>

namespace hexembed {
namespace {

/// One unit cube hex in one volume, its bottom face a quad of surface 0, its first bottom edge a
/// line of curve 0, node 0 the only vertex.
HexMesh unit_cube() {
  HexMesh m;
  for (int k = 0; k < 2; ++k) {
    m.nodes.emplace_back(0, 0, k);
    m.nodes.emplace_back(1, 0, k);
    m.nodes.emplace_back(1, 1, k);
    m.nodes.emplace_back(0, 1, k);
  }
  m.node_owner.assign(8, {Dim::Volume, 0});
  m.node_owner[0] = {Dim::Vertex, 0};
  m.node_owner[1] = {Dim::Curve, 0};
  m.node_owner[2] = m.node_owner[3] = {Dim::Surface, 0};
  m.hexes.push_back({0, 1, 2, 3, 4, 5, 6, 7});
  m.hex_volume.push_back(0);
  m.quads.push_back({0, 3, 2, 1});
  m.quad_surface.push_back(0);
  m.lines.push_back({0, 1});
  m.line_curve.push_back(0);
  m.vertex_node = {0};
  MeshTopology& t = m.topology;
  t.num_vertices = 1;
  t.curve_vertices = {{0}};
  t.surface_curves = {{0}};
  t.volume_surfaces = {{0}};
  t.surface_volumes = {{0, kNone}};
  t.vertex_points = {Vec3::Zero()};
  t.vertex_names = {""};
  t.curve_names = {""};
  t.surface_names = {"bottom"};
  t.volume_names = {"cube"};
  return m;
}

TEST(ValidateArrays, ConsistentMeshPasses) {
  EXPECT_NO_THROW(validate_arrays(unit_cube()));
  EXPECT_NO_THROW(validate_arrays(HexMesh{}));
  HexMesh no_names = unit_cube();
  no_names.topology.vertex_names.clear();
  no_names.topology.volume_names.clear();
  no_names.vertex_node.clear();  // allowed: no vertex information
  EXPECT_NO_THROW(validate_arrays(no_names));
}

TEST(ValidateArrays, HexFaceTableIsOutward) {
  // The kHexFaces table on a unit cube: each face's normal points away from the centre.
  const HexMesh m = unit_cube();
  const Vec3 centre(0.5, 0.5, 0.5);
  for (const auto& f : kHexFaces) {
    const Vec3 n = (m.nodes[f[2]] - m.nodes[f[0]]).cross(m.nodes[f[3]] - m.nodes[f[1]]);
    Vec3 c = Vec3::Zero();
    for (int i : f) c += m.nodes[i] / 4.0;
    EXPECT_GT(n.dot(c - centre), 0);
  }
  // kHexEdges: 12 distinct unit-length edges.
  for (const auto& e : kHexEdges) EXPECT_DOUBLE_EQ((m.nodes[e[1]] - m.nodes[e[0]]).norm(), 1.0);
}

using Mutation = std::function<void(HexMesh&)>;

class ValidateArraysRefuses : public ::testing::TestWithParam<std::pair<const char*, Mutation>> {};

TEST_P(ValidateArraysRefuses, Inconsistency) {
  HexMesh m = unit_cube();
  GetParam().second(m);
  EXPECT_THROW(validate_arrays(m), std::logic_error) << GetParam().first;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, ValidateArraysRefuses,
    ::testing::Values(
        std::pair<const char*, Mutation>{"owner count", [](HexMesh& m) { m.node_owner.pop_back(); }},
        std::pair<const char*, Mutation>{"unowned node", [](HexMesh& m) { m.node_owner[5] = {}; }},
        std::pair<const char*, Mutation>{"node owner id", [](HexMesh& m) { m.node_owner[5] = {Dim::Volume, 1}; }},
        std::pair<const char*, Mutation>{"node owner vertex", [](HexMesh& m) { m.node_owner[5] = {Dim::Vertex, 3}; }},
        std::pair<const char*, Mutation>{"nan", [](HexMesh& m) { m.nodes[2][1] = std::nan(""); }},
        std::pair<const char*, Mutation>{"hex node", [](HexMesh& m) { m.hexes[0][3] = 8; }},
        std::pair<const char*, Mutation>{"negative hex node", [](HexMesh& m) { m.hexes[0][3] = -1; }},
        std::pair<const char*, Mutation>{"hex volume count", [](HexMesh& m) { m.hex_volume.push_back(0); }},
        std::pair<const char*, Mutation>{"hex volume id", [](HexMesh& m) { m.hex_volume[0] = 1; }},
        std::pair<const char*, Mutation>{"quad node", [](HexMesh& m) { m.quads[0][0] = 99; }},
        std::pair<const char*, Mutation>{"quad surface", [](HexMesh& m) { m.quad_surface[0] = kNone; }},
        std::pair<const char*, Mutation>{"quad count", [](HexMesh& m) { m.quad_surface.clear(); }},
        std::pair<const char*, Mutation>{"line node", [](HexMesh& m) { m.lines[0][1] = 8; }},
        std::pair<const char*, Mutation>{"line curve", [](HexMesh& m) { m.line_curve[0] = 1; }},
        std::pair<const char*, Mutation>{"vertex node", [](HexMesh& m) { m.vertex_node[0] = 8; }},
        std::pair<const char*, Mutation>{"vertex node count", [](HexMesh& m) { m.vertex_node.push_back(0); }},
        std::pair<const char*, Mutation>{"curve vertex", [](HexMesh& m) { m.topology.curve_vertices[0] = {1}; }},
        std::pair<const char*, Mutation>{"surface curve", [](HexMesh& m) { m.topology.surface_curves[0] = {2}; }},
        std::pair<const char*, Mutation>{"volume surface", [](HexMesh& m) { m.topology.volume_surfaces[0] = {1}; }},
        std::pair<const char*, Mutation>{"surface volume", [](HexMesh& m) { m.topology.surface_volumes[0] = {1, kNone}; }},
        std::pair<const char*, Mutation>{"surface volume count", [](HexMesh& m) { m.topology.surface_volumes.clear(); }},
        std::pair<const char*, Mutation>{"vertex points", [](HexMesh& m) { m.topology.vertex_points.push_back(Vec3::Zero()); }},
        std::pair<const char*, Mutation>{"names", [](HexMesh& m) { m.topology.surface_names.push_back("x"); }}));

}  // namespace
}  // namespace hexembed
