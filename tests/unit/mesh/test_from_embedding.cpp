// Tests of mesh/from_embedding.cpp: a hand-made embedding of lattice-aligned B-Reps (ownership found
// geometrically, independently of the code under test) turned into a mesh, checked for element
// orientation, boundary quads, node classification and determinism.

#include "hexembed/brep/primitives.hpp"
#include "hexembed/brep/query.hpp"
#include "hexembed/cad/generate.hpp"
#include "hexembed/embed/inout.hpp"
#include "hexembed/core/errors.hpp"
#include "hexembed/mesh/from_embedding.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <map>
#include <set>

namespace hexembed {
namespace {

constexpr double kEps = 1e-9;

// --- geometric oracles (brute force over the B-Rep) ----------------------------------------------

bool on_triangle(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& p) {
  const Vec3 n = (b - a).cross(c - a);
  const double area2 = n.norm();
  if (std::abs(n.normalized().dot(p - a)) > kEps) return false;
  // Barycentric signs.
  const double u = (b - a).cross(p - a).dot(n) / (area2 * area2);
  const double v = (c - b).cross(p - b).dot(n) / (area2 * area2);
  const double w = (a - c).cross(p - c).dot(n) / (area2 * area2);
  return u >= -kEps && v >= -kEps && w >= -kEps;
}

bool on_segment(const Vec3& a, const Vec3& b, const Vec3& p) {
  const Vec3 d = b - a;
  const double t = d.dot(p - a) / d.squaredNorm();
  return t >= -kEps && t <= 1 + kEps && (a + t * d - p).norm() < kEps;
}

SurfaceId surface_at(const BRep& b, const Vec3& p) {
  for (SurfaceId s = 0; s < b.num_surfaces(); ++s)
    for (const Triangle& t : b.surfaces[s].triangles)
      if (on_triangle(b.points[t[0]], b.points[t[1]], b.points[t[2]], p)) return s;
  return kNone;
}

CurveId curve_at(const BRep& b, const Vec3& p) {
  for (CurveId c = 0; c < b.num_curves(); ++c) {
    const auto& pts = b.curves[c].points;
    for (std::size_t i = 0; i + 1 < pts.size(); ++i)
      if (on_segment(b.points[pts[i]], b.points[pts[i + 1]], p)) return c;
  }
  return kNone;
}

VertexId vertex_at(const BRep& b, const Vec3& p) {
  for (VertexId v = 0; v < b.num_vertices(); ++v)
    if ((b.vertex_point(v) - p).norm() < kEps) return v;
  return kNone;
}

/// Owns the cells whose centres are inside a volume (found by `label(centre)`), the faces between
/// different labels by the surface through their centre, the edges of those faces on a curve, and
/// the nodes at vertices: the exact embedding of a B-Rep whose geometry lies on grid planes.
template <class Label>
Embedding perfect_embedding(const BRep& b, const Grid& g, const Label& label) {
  Embedding e(g);
  for (GridIndex c = 0; c < g.num_cells(); ++c) e.set_cell_owner(c, label(g.transform().to_model(g.cell_center(c))));
  for (GridIndex c = 0; c < g.num_cells(); ++c) {
    if (e.cell_owner(c) == kNone) continue;
    for (GridIndex f : g.cell_faces(c)) {
      const auto fc = g.face_cells(f);
      const VolumeId a = fc[0] == kNoGrid ? kNone : e.cell_owner(fc[0]);
      const VolumeId d = fc[1] == kNoGrid ? kNone : e.cell_owner(fc[1]);
      if (a == d) continue;
      const SurfaceId s = surface_at(b, g.transform().to_model(g.face_center(f)));
      EXPECT_NE(s, kNone);
      if (s != kNone) e.claim_face(f, s);
      // The face's edges and nodes.
      const auto fn = g.face_nodes(f);
      for (int i = 0; i < 4; ++i) {
        const GridIndex m0 = fn[i], m1 = fn[(i + 1) % 4];
        const Int3 x0 = g.node_coord(m0), x1 = g.node_coord(m1);
        int axis = 0;
        for (int k = 0; k < 3; ++k)
          if (x0[k] != x1[k]) axis = k;
        const GridIndex edge = Grid::edge_id(x0[axis] < x1[axis] ? m0 : m1, axis);
        const CurveId cu = curve_at(b, g.transform().to_model(g.edge_midpoint(edge)));
        if (cu != kNone) e.claim_edge(edge, cu);
        const VertexId v = vertex_at(b, g.transform().to_model(g.node_position(m0)));
        if (v != kNone) e.claim_node(m0, v);
      }
    }
  }
  return e;
}

std::array<double, 8> corner_jacobians(const HexMesh& m, Index h) {
  static constexpr int nb[8][3] = {{1, 3, 4}, {2, 0, 5}, {3, 1, 6}, {0, 2, 7},
                                   {7, 5, 0}, {4, 6, 1}, {5, 7, 2}, {6, 4, 3}};
  std::array<double, 8> out{};
  const auto& hex = m.hexes[h];
  for (int c = 0; c < 8; ++c) {
    Eigen::Matrix3d j;
    for (int k = 0; k < 3; ++k) j.col(k) = m.nodes[hex[nb[c][k]]] - m.nodes[hex[c]];
    out[c] = j.determinant();
  }
  return out;
}

std::array<Index, 4> sorted4(std::array<Index, 4> q) {
  std::sort(q.begin(), q.end());
  return q;
}

Vec3 quad_normal(const HexMesh& m, const std::array<Index, 4>& q) {
  return (m.nodes[q[2]] - m.nodes[q[0]]).cross(m.nodes[q[3]] - m.nodes[q[1]]);
}

/// The structural checks every mesh of an embedding whose boundary faces are all owned passes.
void check_structure(const Embedding& e, const HexMesh& m) {
  ASSERT_NO_THROW(validate_arrays(m));
  const double h = e.grid().uniform().spacing();
  // Hexes: one per owned cell, positive Jacobian h^3 at every corner.
  ASSERT_EQ(m.num_hexes(), e.count_owned_cells());
  for (Index i = 0; i < m.num_hexes(); ++i)
    for (double j : corner_jacobians(m, i)) EXPECT_NEAR(j, h * h * h, 1e-9);
  // Nodes are numbered in order of first use by the hexes.
  Index next = 0;
  for (const auto& hex : m.hexes)
    for (Index n : hex) {
      EXPECT_LE(n, next);
      if (n == next) ++next;
    }
  // Every hex face on the boundary of its volume's hex set appears exactly once as a quad.
  std::map<std::array<Index, 4>, std::vector<std::pair<Index, int>>> faces;  // sorted nodes -> (hex, side)
  for (Index i = 0; i < m.num_hexes(); ++i)
    for (int s = 0; s < 6; ++s) {
      std::array<Index, 4> q{};
      for (int k = 0; k < 4; ++k) q[k] = m.hexes[i][kHexFaces[s][k]];
      faces[sorted4(q)].push_back({i, s});
    }
  std::set<std::array<Index, 4>> boundary;
  for (const auto& [key, uses] : faces)
    if (uses.size() == 1 || m.hex_volume[uses[0].first] != m.hex_volume[uses[1].first]) boundary.insert(key);
  std::set<std::array<Index, 4>> quads;
  for (std::size_t i = 0; i < m.quads.size(); ++i) EXPECT_TRUE(quads.insert(sorted4(m.quads[i])).second) << "quad " << i;
  EXPECT_EQ(quads, boundary);
  // Quads point out of their surface's inner volume: same orientation as that hex's outward face.
  for (std::size_t i = 0; i < m.quads.size(); ++i) {
    const SurfaceId s = m.quad_surface[i];
    const VolumeId inner = m.topology.surface_volumes[s][0];
    const auto it = faces.find(sorted4(m.quads[i]));
    ASSERT_NE(it, faces.end());
    bool found = false;
    for (const auto& [hex, side] : it->second) {
      if (m.hex_volume[hex] != inner) continue;
      found = true;
      std::array<Index, 4> hf{};
      for (int k = 0; k < 4; ++k) hf[k] = m.hexes[hex][kHexFaces[side][k]];
      EXPECT_GT(quad_normal(m, m.quads[i]).dot(quad_normal(m, hf)), 0) << "quad " << i;
      Vec3 qc = Vec3::Zero(), hc = Vec3::Zero();
      for (Index n : m.quads[i]) qc += m.nodes[n] / 4.0;
      for (Index n : m.hexes[hex]) hc += m.nodes[n] / 8.0;
      EXPECT_GT(quad_normal(m, m.quads[i]).dot(qc - hc), 0);
    }
    EXPECT_TRUE(found) << "quad " << i << " has no hex of its inner volume";
  }
  // Node owners are never of a higher dimension than the entities of the elements at them.
  for (std::size_t i = 0; i < m.quads.size(); ++i)
    for (Index n : m.quads[i]) EXPECT_LE(static_cast<int>(m.node_owner[n].dim), static_cast<int>(Dim::Surface));
  for (std::size_t i = 0; i < m.lines.size(); ++i)
    for (Index n : m.lines[i]) EXPECT_LE(static_cast<int>(m.node_owner[n].dim), static_cast<int>(Dim::Curve));
  for (std::size_t v = 0; v < m.vertex_node.size(); ++v)
    if (m.vertex_node[v] != kNone) EXPECT_EQ(m.node_owner[m.vertex_node[v]], (EntityRef{Dim::Vertex, Index(v)}));
}

/// The checks every mesh of a perfect embedding passes.
void check_mesh(const BRep& b, const Embedding& e, const HexMesh& m) {
  check_structure(e, m);
  // Quads lie on their surfaces.
  for (std::size_t i = 0; i < m.quads.size(); ++i) {
    Vec3 qc = Vec3::Zero();
    for (Index n : m.quads[i]) qc += m.nodes[n] / 4.0;
    EXPECT_EQ(surface_at(b, qc), m.quad_surface[i]);
  }
  // Lines lie on their curves.
  for (std::size_t i = 0; i < m.lines.size(); ++i)
    EXPECT_EQ(curve_at(b, 0.5 * (m.nodes[m.lines[i][0]] + m.nodes[m.lines[i][1]])), m.line_curve[i]);
  // Node owners are the lowest-dimensional entity through the node's position.
  for (Index n = 0; n < m.num_nodes(); ++n) {
    const Vec3& p = m.nodes[n];
    EntityRef expect{Dim::Volume, kNone};
    if (VertexId v = vertex_at(b, p); v != kNone) expect = {Dim::Vertex, v};
    else if (CurveId c = curve_at(b, p); c != kNone) expect = {Dim::Curve, c};
    else if (SurfaceId s = surface_at(b, p); s != kNone) expect = {Dim::Surface, s};
    EXPECT_EQ(m.node_owner[n].dim, expect.dim) << "node " << n;
    if (expect.dim != Dim::Volume) {
      EXPECT_EQ(m.node_owner[n].id, expect.id) << "node " << n;
    } else {
      // The lowest volume of the hexes at the node.
      VolumeId lowest = kNone;
      for (Index i = 0; i < m.num_hexes(); ++i)
        if (std::find(m.hexes[i].begin(), m.hexes[i].end(), n) != m.hexes[i].end())
          lowest = lowest == kNone ? m.hex_volume[i] : std::min(lowest, m.hex_volume[i]);
      EXPECT_EQ(m.node_owner[n].id, lowest);
    }
  }
  // Vertex nodes sit at the vertices.
  ASSERT_EQ(m.vertex_node.size(), static_cast<std::size_t>(b.num_vertices()));
  for (VertexId v = 0; v < b.num_vertices(); ++v) {
    ASSERT_NE(m.vertex_node[v], kNone);
    EXPECT_NEAR((m.nodes[m.vertex_node[v]] - b.vertex_point(v)).norm(), 0, kEps);
  }
}

bool same_mesh(const HexMesh& a, const HexMesh& b) {
  return a.nodes == b.nodes && a.node_owner == b.node_owner && a.hexes == b.hexes && a.hex_volume == b.hex_volume &&
         a.quads == b.quads && a.quad_surface == b.quad_surface && a.lines == b.lines && a.line_curve == b.line_curve &&
         a.vertex_node == b.vertex_node;
}

// --- topology_of ---------------------------------------------------------------------------------

TEST(TopologyOf, Box) {
  const BRep b = box_brep(Vec3(0, 0, 0), Vec3(2, 1, 1), 2);
  const MeshTopology t = topology_of(b);
  EXPECT_EQ(t.num_vertices, 8);
  ASSERT_EQ(t.num_curves(), 12);
  ASSERT_EQ(t.num_surfaces(), 6);
  ASSERT_EQ(t.num_volumes(), 1);
  for (CurveId c = 0; c < 12; ++c) {
    ASSERT_EQ(t.curve_vertices[c].size(), 2u);
    // Its end vertices are at the polyline's ends.
    const auto& pts = b.curves[c].points;
    const Vec3 ends[2] = {b.points[pts.front()], b.points[pts.back()]};
    for (Index v : t.curve_vertices[c]) {
      const Vec3& p = t.vertex_points[v];
      EXPECT_TRUE((p - ends[0]).norm() < kEps || (p - ends[1]).norm() < kEps);
    }
  }
  for (SurfaceId s = 0; s < 6; ++s) {
    // Four bounding curves, each lying on the surface, no repeats.
    ASSERT_EQ(t.surface_curves[s].size(), 4u);
    EXPECT_TRUE(std::is_sorted(t.surface_curves[s].begin(), t.surface_curves[s].end()));
    for (Index c : t.surface_curves[s])
      for (Index p : b.curves[c].points) EXPECT_EQ(surface_at(b, b.points[p]) == kNone, false);
    EXPECT_EQ(t.surface_volumes[s][0], 0);
    EXPECT_EQ(t.surface_volumes[s][1], kNone);
  }
  EXPECT_EQ(t.volume_surfaces[0], (std::vector<Index>{0, 1, 2, 3, 4, 5}));
  EXPECT_EQ(t.volume_names[0], "box");
  ASSERT_EQ(t.vertex_names.size(), 8u);
  EXPECT_EQ(t.curve_names.size(), 12u);
  EXPECT_EQ(t.surface_names.size(), 6u);
  for (VertexId v = 0; v < 8; ++v) EXPECT_EQ(t.vertex_points[v], b.vertex_point(v));
}

TEST(TopologyOf, SharedSurfaceHasTwoVolumes) {
  const BRep b = two_box_brep();
  const MeshTopology t = topology_of(b);
  ASSERT_EQ(t.num_volumes(), 2);
  Index interfaces = 0;
  for (SurfaceId s = 0; s < t.num_surfaces(); ++s) {
    if (t.surface_volumes[s][1] == kNone) continue;
    ++interfaces;
    EXPECT_EQ(t.surface_volumes[s], (std::array<Index, 2>{0, 1}));
    for (Index v : {0, 1}) {
      const auto& vs = t.volume_surfaces[v];
      EXPECT_TRUE(std::binary_search(vs.begin(), vs.end(), s));
    }
  }
  EXPECT_EQ(interfaces, 1);
  EXPECT_EQ(t.volume_surfaces[0].size() + t.volume_surfaces[1].size(), 12u);
}

// --- mesh_from_embedding -------------------------------------------------------------------------

TEST(MeshFromEmbedding, BoxBlock) {
  // Box [0.5,1.5]x[0.25,1.25]x[0.75,1.5] on a grid of h = 0.25 from the origin: 4x4x3 cells.
  const Vec3 lo(0.5, 0.25, 0.75), hi(1.5, 1.25, 1.5);
  const BRep b = box_brep(lo, hi, 2);
  const Grid g(Vec3::Zero(), 0.25, {8, 7, 9});
  auto inside = [&](const Vec3& p) {
    return (p.array() > lo.array()).all() && (p.array() < hi.array()).all() ? 0 : kNone;
  };
  const Embedding e = perfect_embedding(b, g, inside);
  const HexMesh m = mesh_from_embedding(b, e);
  EXPECT_EQ(m.num_hexes(), 4 * 4 * 3);
  EXPECT_EQ(m.num_nodes(), 5 * 5 * 4);
  EXPECT_EQ(m.quads.size(), 2u * (16 + 12 + 12));
  EXPECT_EQ(m.lines.size(), 4u * (4 + 4 + 3));
  check_mesh(b, e, m);
  // The first hex is the lowest cell, its nodes numbered 0..7.
  EXPECT_EQ(m.hexes[0], (std::array<Index, 8>{0, 1, 2, 3, 4, 5, 6, 7}));
  EXPECT_NEAR((m.nodes[0] - lo).norm(), 0, kEps);
}

TEST(MeshFromEmbedding, TwoVolumesShareInterfaceQuads) {
  const BRep b = two_box_brep();
  const Grid g(Vec3(-0.5, -0.5, -0.5), 0.25, {12, 8, 8});
  auto label = [](const Vec3& p) -> VolumeId {
    if ((p.array() <= 0).any() || p[1] >= 1 || p[2] >= 1 || p[0] >= 2) return kNone;
    return p[0] < 1 ? 0 : 1;
  };
  const Embedding e = perfect_embedding(b, g, label);
  const HexMesh m = mesh_from_embedding(b, e);
  EXPECT_EQ(m.num_hexes(), 2 * 64);
  check_mesh(b, e, m);
  // The 16 interface quads point from volume 0 into volume 1 (+x).
  Index interface = 0;
  for (std::size_t i = 0; i < m.quads.size(); ++i) {
    if (m.topology.surface_volumes[m.quad_surface[i]][1] == kNone) continue;
    ++interface;
    EXPECT_GT(quad_normal(m, m.quads[i])[0], 0);
  }
  EXPECT_EQ(interface, 16);
  // Interface nodes not on a curve belong to the interface surface; hex-interior nodes of volume 1
  // stay volume 1 even though they neighbour nothing else.
  std::set<Dim> dims;
  for (const EntityRef& o : m.node_owner) dims.insert(o.dim);
  EXPECT_EQ(dims.size(), 4u);
}

TEST(MeshFromEmbedding, RigidTransformKeepsOrientation) {
  // The same block, with the grid rotated and shifted: positions come back to model space.
  const Vec3 lo(0.5, 0.25, 0.75), hi(1.5, 1.25, 1.5);
  const BRep b = box_brep(lo, hi, 1);
  GridTransform xf;
  xf.rotation = Eigen::AngleAxisd(0.7, Vec3(1, -2, 0.5).normalized()).toRotationMatrix();
  xf.translation = Vec3(3, -1, 2);
  // Model geometry placed so that in grid space it is the block above.
  BRep moved = b;
  for (Vec3& p : moved.points) p = xf.to_model(p);
  const Grid g(Vec3::Zero(), 0.25, {8, 7, 9}, xf);
  auto inside = [&](const Vec3& p) {
    const Vec3 q = xf.to_grid(p);
    return (q.array() > lo.array()).all() && (q.array() < hi.array()).all() ? 0 : kNone;
  };
  const Embedding e = perfect_embedding(moved, g, inside);
  const HexMesh m = mesh_from_embedding(moved, e);
  check_mesh(moved, e, m);
  for (Index n = 0; n < m.num_nodes(); ++n) {
    const Vec3 q = xf.to_grid(m.nodes[n]) / 0.25;  // lattice coordinates are integers
    EXPECT_NEAR((q - q.array().round().matrix()).norm(), 0, 1e-9);
  }
}

TEST(MeshFromEmbedding, MirroringTransformStillPositive) {
  const BRep b = box_brep(Vec3(0, 0, 0), Vec3(1, 1, 1), 1);
  GridTransform xf;
  xf.rotation = Eigen::Vector3d(1, 1, -1).asDiagonal();  // a reflection
  BRep moved = b;
  for (Vec3& p : moved.points) p = xf.to_model(p);
  const Grid g(Vec3(-0.5, -0.5, -0.5), 0.5, {4, 4, 4}, xf);
  auto inside = [&](const Vec3& p) {
    const Vec3 q = xf.to_grid(p);
    return (q.array() > 0).all() && (q.array() < 1).all() ? 0 : kNone;
  };
  const Embedding e = perfect_embedding(moved, g, inside);
  const HexMesh m = mesh_from_embedding(moved, e);
  check_mesh(moved, e, m);
}

TEST(MeshFromEmbedding, EmptyEmbeddingGivesEmptyMesh) {
  const BRep b = box_brep(Vec3(0, 0, 0), Vec3(1, 1, 1), 1);
  const Embedding e(Grid(Vec3::Zero(), 0.5, {3, 3, 3}));
  const HexMesh m = mesh_from_embedding(b, e);
  EXPECT_EQ(m.num_hexes(), 0);
  EXPECT_EQ(m.num_nodes(), 0);
  EXPECT_EQ(m.vertex_node, std::vector<Index>(8, kNone));
  EXPECT_NO_THROW(validate_arrays(m));
}

TEST(MeshFromEmbedding, OwnedEntitiesAwayFromCellsGetNodes) {
  // A face, an edge and a node owned with no owned cell at them: the mesh still carries them
  // (the verifier's business), with appended nodes.
  const BRep b = box_brep(Vec3(0, 0, 0), Vec3(1, 1, 1), 1);
  const Grid g(Vec3::Zero(), 0.5, {4, 4, 4});
  Embedding e(g);
  e.set_cell_owner(0, 0);
  const GridIndex far = g.node_id(3, 3, 3);
  e.claim_face(Grid::face_id(far, 2), 5);
  e.claim_edge(Grid::edge_id(far, 0), 1);
  e.claim_node(far, 7);
  const HexMesh m = mesh_from_embedding(b, e);
  EXPECT_NO_THROW(validate_arrays(m));
  EXPECT_EQ(m.num_hexes(), 1);
  EXPECT_EQ(m.num_nodes(), 8 + 4);  // the hex's 8, the face's 4 (the edge and the node are on the face)
  EXPECT_EQ(m.quads.size(), 1u);
  EXPECT_EQ(m.lines.size(), 1u);
  EXPECT_EQ(m.vertex_node[7], m.lines[0][0]);
  EXPECT_EQ(m.node_owner[m.vertex_node[7]], (EntityRef{Dim::Vertex, 7}));
  EXPECT_EQ(m.node_owner[m.lines[0][1]].dim, Dim::Curve);
}

TEST(MeshFromEmbedding, Deterministic) {
  const BRep b = two_box_brep(3);
  const Grid g(Vec3(-0.25, -0.25, -0.25), 0.125, {20, 12, 12});
  auto label = [](const Vec3& p) -> VolumeId {
    if ((p.array() <= 0).any() || p[1] >= 1 || p[2] >= 1 || p[0] >= 2) return kNone;
    return p[0] < 1 ? 0 : 1;
  };
  const Embedding e1 = perfect_embedding(b, g, label);
  const Embedding e2 = perfect_embedding(b, g, label);
  const HexMesh m1 = mesh_from_embedding(b, e1), m2 = mesh_from_embedding(b, e2);
  EXPECT_TRUE(same_mesh(m1, m2));
  EXPECT_EQ(m1.num_hexes(), 2 * 512);
}

TEST(MeshFromEmbedding, InOutBaseGrids) {
  // The in-out baselines own every boundary face: their meshes pass the structural checks, also
  // where the base grid is not topologically equivalent to the model (cshape, pyramid).
  for (const char* name : {"cshape", "pyramid4", "two_boxes"}) {
    const BRep b = generate_model(name);
    const BRepQuery q(b);
    GridOptions go;
    go.cells = 20;
    const Grid g = make_grid(b.points, {}, go);
    for (InOutMode mode : {InOutMode::Inside, InOutMode::InsideOrIntersected}) {
      Embedding e(g);
      InOutOptions o;
      o.mode = mode;
      embed_inout(q, e, o);
      const HexMesh m = mesh_from_embedding(b, e);
      SCOPED_TRACE(name);
      check_structure(e, m);
      EXPECT_EQ(m.quads.size(), e.face_owners().size());
      EXPECT_EQ(m.lines.size(), e.edge_owners().size());
      // Two runs, one and two threads: the same mesh.
      Embedding e1(g);
      {
        tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
        embed_inout(q, e1, o);
      }
      EXPECT_TRUE(same_mesh(m, mesh_from_embedding(b, e1)));
    }
  }
}

TEST(MeshFromEmbedding, ProgressAndCancel) {
  const BRep b = box_brep(Vec3(0, 0, 0), Vec3(1, 1, 1), 1);
  const Grid g(Vec3::Zero(), 0.25, {4, 4, 40});
  Embedding e(g);
  for (GridIndex c = 0; c < g.num_cells(); ++c) e.set_cell_owner(c, 0);
  MeshFromEmbeddingOptions o;
  double last = -1;
  o.progress = [&](std::string_view, double f) {
    EXPECT_GE(f, last);
    last = f;
    return true;
  };
  mesh_from_embedding(b, e, o);
  EXPECT_DOUBLE_EQ(last, 1.0);
  o.progress = [](std::string_view, double) { return false; };
  EXPECT_THROW(mesh_from_embedding(b, e, o), Cancelled);
}

}  // namespace
}  // namespace hexembed
