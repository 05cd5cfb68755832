#include "hexembed/embed/embed_vertices.hpp"

#include "hexembed/brep/primitives.hpp"
#include "hexembed/brep/query.hpp"
#include "hexembed/cad/generate.hpp"
#include "hexembed/core/errors.hpp"

#include <gtest/gtest.h>

#include "faceted_models.hpp"

#include <algorithm>
#include <cmath>
#include <set>

namespace hexembed {
namespace {

/// A grid of spacing h whose node (0,0,0) sits at `origin`, covering [lo, hi] with 2 cells to spare.
Grid grid_over(const Vec3& origin, double h, const Vec3& hi) {
  std::array<std::int64_t, 3> n{};
  for (int a = 0; a < 3; ++a) n[a] = static_cast<std::int64_t>(std::ceil((hi[a] - origin[a]) / h)) + 2;
  return Grid(origin, h, n);
}

/// assign_vertex_nodes on the uniform grid `g`, as lattice coordinates.
std::vector<Int3> assign_coords(const Grid& g, std::span<const Vec3> points,
                                std::span<const std::vector<VertexId>> related, int radius,
                                std::vector<bool>* displaced = nullptr,
                                std::span<const std::vector<ArcFront>> fronts = {}) {
  std::vector<Int3> out;
  for (GridIndex n : assign_vertex_nodes(BaseGrid(g), points, related, radius, displaced, fronts))
    out.push_back(g.node_coord(n));
  return out;
}

/// Unit vector of a grid edge from `node` (its direction as seen from that node).
Vec3 edge_dir_from(const Grid& g, GridIndex e, GridIndex node) {
  const auto en = g.edge_nodes(e);
  const GridIndex other = en[0] == node ? en[1] : en[0];
  return (g.node_position(other) - g.node_position(node)).normalized();
}

/// Checks the ownership invariants around every vertex node, independently of the stage's own
/// bookkeeping: each owned face at the node has exactly one adjacent cell of the volume; each owned
/// edge at the node is between two owned faces; the node's owned edges are the vertex's curve ends.
void check_vertex_neighbourhoods(const BRep& b, const Embedding& emb, const VertexEmbedding& ve) {
  const Grid& g = emb.grid().uniform();
  for (VertexId v = 0; v < b.num_vertices(); ++v) {
    const VertexChoice& vc = ve.vertices[v];
    if (vc.status != VertexStatus::Embedded) continue;
    EXPECT_EQ(emb.node_owner(vc.node), v);
    for (const StarChoice& sc : vc.stars) {
      for (const SectorChoice& sec : sc.sectors) {
        for (GridIndex f : sec.grid_faces) {
          EXPECT_EQ(emb.face_owner(f), sec.surface);
          const auto fn = g.face_nodes(f);
          EXPECT_TRUE(std::count(fn.begin(), fn.end(), vc.node)) << "face not at the vertex node";
          const auto fc = g.face_cells(f);
          int inside = 0;
          for (GridIndex c : fc) inside += (c != kNoGrid && emb.cell_owner(c) == sc.volume);
          EXPECT_EQ(inside, 1) << "vertex " << v << " face " << f;
        }
      }
      for (GridIndex c : sc.inside_cells) {
        EXPECT_EQ(emb.cell_owner(c), sc.volume);
        const auto cn = g.cell_nodes(c);
        EXPECT_TRUE(std::count(cn.begin(), cn.end(), vc.node));
      }
    }
    std::set<CurveId> curves;
    for (const CurveEndChoice& e : vc.ends) {
      ASSERT_NE(e.grid_edge, kNoGrid);
      EXPECT_EQ(emb.edge_owner(e.grid_edge), e.curve);
      const auto en = g.edge_nodes(e.grid_edge);
      EXPECT_TRUE(en[0] == vc.node || en[1] == vc.node);
      EXPECT_EQ(ve.find_end(v, e.curve, e.at_start), &e);
    }
  }
}

struct StageRun {
  EmbedReport report;
  VertexEmbedding ve;
};

StageRun run_stage(const BRep& b, Embedding& emb, const VertexOptions& opt = {}) {
  const BRepQuery q(b);
  StageRun r;
  r.report = embed_vertices(b, q, emb, opt, &r.ve);
  return r;
}

void expect_box_corners(const BRep& b, const Embedding& emb, const VertexEmbedding& ve) {
  const Grid& g = emb.grid().uniform();
  Vec3 centre = Vec3::Zero();
  for (VertexId v = 0; v < 8; ++v) centre += b.vertex_point(v) / 8.0;
  for (VertexId v = 0; v < 8; ++v) {
    const VertexChoice& vc = ve.vertices[v];
    ASSERT_EQ(vc.status, VertexStatus::Embedded) << "vertex " << v;
    // The node is the nearest to the corner.
    EXPECT_EQ(g.node_coord(vc.node), g.nearest_node(b.vertex_point(v)));
    // 3 half-edges, each along its box edge (towards the other end of the curve).
    ASSERT_EQ(vc.ends.size(), 3u);
    for (const CurveEndChoice& e : vc.ends) {
      const Curve& cu = b.curves[e.curve];
      const Vec3 along = (b.vertex_point(e.at_start ? cu.end : cu.start) - b.vertex_point(v)).normalized();
      EXPECT_NEAR(edge_dir_from(g, e.grid_edge, vc.node).dot(along), 1.0, 1e-12) << "vertex " << v;
    }
    // 3 quarter faces, one per surface, each spanned by two of the chosen edges; 1 inside octant
    // whose cell lies towards the box centre.
    ASSERT_EQ(vc.stars.size(), 1u);
    const StarChoice& sc = vc.stars[0];
    ASSERT_EQ(sc.sectors.size(), 3u);
    std::set<SurfaceId> surfaces;
    for (const SectorChoice& sec : sc.sectors) {
      EXPECT_EQ(sec.grid_faces.size(), 1u);
      EXPECT_EQ(sec.ideal_faces, 1);
      EXPECT_NEAR(sec.m, 1.0, 1e-12);
      surfaces.insert(sec.surface);
    }
    EXPECT_EQ(surfaces.size(), 3u);
    ASSERT_EQ(sc.inside_cells.size(), 1u);
    const Vec3 to_cell = g.cell_center(sc.inside_cells[0]) - g.node_position(vc.node);
    const Vec3 to_centre = centre - b.vertex_point(v);
    for (int a = 0; a < 3; ++a) EXPECT_GT(to_cell[a] * to_centre[a], 0.0) << "vertex " << v;
    EXPECT_TRUE(sc.normals_agree);
  }
}

TEST(EmbedVertices, BoxCornersOnNodes) {
  const BRep b = box_brep(Vec3(0, 0, 0), Vec3(2, 1.5, 1), 2);
  Embedding emb(grid_over(Vec3(-0.5, -0.5, -0.5), 0.25, Vec3(2, 1.5, 1)));
  const StageRun r = run_stage(b, emb);
  EXPECT_TRUE(r.report.ok()) << (r.report.failures.empty() ? "" : r.report.failures[0].reason);
  expect_box_corners(b, emb, r.ve);
  check_vertex_neighbourhoods(b, emb, r.ve);
  EXPECT_EQ(emb.node_owners().size(), 8u);
  EXPECT_EQ(emb.edge_owners().size(), 24u);  // 8 corners x 3 (the box edges are longer than a cell)
  EXPECT_EQ(emb.face_owners().size(), 24u);
  EXPECT_EQ(emb.count_owned_cells(), 8);
}

TEST(EmbedVertices, BoxCornersOffNodes) {
  const BRep b = box_brep(Vec3(0.11, -0.07, 0.3), Vec3(1.93, 1.38, 1.21), 3);
  Embedding emb(grid_over(Vec3(-0.5, -0.5, -0.5), 0.25, Vec3(2, 1.5, 1.3)));
  const StageRun r = run_stage(b, emb);
  EXPECT_TRUE(r.report.ok());
  expect_box_corners(b, emb, r.ve);
  check_vertex_neighbourhoods(b, emb, r.ve);
}

TEST(EmbedVertices, RotatedGridTransform) {
  // The geometry is mapped into grid space: a box rotated by 90 degrees about z, with a transform
  // that rotates it back, embeds like an axis-aligned one.
  const BRep b = box_brep(Vec3(0, 0, 0), Vec3(1.5, 2, 1), 1);
  GridTransform xf;
  xf.rotation = Eigen::AngleAxisd(0.5 * 3.14159265358979323846, Vec3::UnitZ()).toRotationMatrix();
  // Grid space: x_g = R x; the box maps to [-2, 0] x [0, 1.5] x [0, 1].
  const Grid base = grid_over(Vec3(-2.5, -0.5, -0.5), 0.25, Vec3(0.5, 2, 1.5));
  Embedding emb(Grid(base.origin(), base.spacing(), base.cells(), xf));
  const StageRun r = run_stage(b, emb);
  EXPECT_TRUE(r.report.ok());
  for (VertexId v = 0; v < 8; ++v) {
    const VertexChoice& vc = r.ve.vertices[v];
    ASSERT_EQ(vc.status, VertexStatus::Embedded);
    EXPECT_NEAR((emb.grid().node_position(vc.node) - xf.to_grid(b.vertex_point(v))).norm(), 0.0, 1e-9);
    EXPECT_EQ(vc.stars[0].inside_cells.size(), 1u);
  }
  check_vertex_neighbourhoods(b, emb, r.ve);
}

TEST(EmbedVertices, Deterministic) {
  const BRep b = box_brep(Vec3(0.11, -0.07, 0.3), Vec3(1.93, 1.38, 1.21), 2);
  const Grid g = grid_over(Vec3(-0.5, -0.5, -0.5), 0.25, Vec3(2, 1.5, 1.3));
  Embedding e1(g), e2(g);
  run_stage(b, e1);
  run_stage(b, e2);
  EXPECT_EQ(e1.sorted_nodes(), e2.sorted_nodes());
  EXPECT_EQ(e1.sorted_edges(), e2.sorted_edges());
  EXPECT_EQ(e1.sorted_faces(), e2.sorted_faces());
  EXPECT_EQ(e1.cell_owners(), e2.cell_owners());
}

TEST(EmbedVertices, CollisionOfCloseVertices) {
  // A plate 0.1 thick on a grid of 0.25: each top corner wants the node of the bottom corner below.
  const BRep b = box_brep(Vec3(0, 0, 0), Vec3(1, 1, 0.1), 1);
  Embedding emb(grid_over(Vec3(-0.5, -0.5, -0.5), 0.25, Vec3(1, 1, 0.1)));
  const StageRun r = run_stage(b, emb);
  std::set<GridIndex> nodes;
  const Grid& g = emb.grid().uniform();
  for (VertexId v = 0; v < 8; ++v) {
    const VertexChoice& vc = r.ve.vertices[v];
    ASSERT_NE(vc.node, kNoGrid);
    nodes.insert(vc.node);
    const Vec3 p = b.vertex_point(v);
    const bool bottom = p.z() < 0.05;
    // The closer (bottom) corner keeps the nearest node; the top one moves.
    EXPECT_EQ(vc.displaced, !bottom);
    if (bottom) {
      EXPECT_EQ(g.node_coord(vc.node), g.nearest_node(p));
    } else {
      // Displaced to the nearest free node: the one above (adjacent only to its own bottom corner,
      // with which it shares a curve), not to a farther node.
      Int3 want = g.nearest_node(p);
      want[2] += 1;
      EXPECT_EQ(g.node_coord(vc.node), want);
    }
  }
  EXPECT_EQ(nodes.size(), 8u);  // collision-free
  EXPECT_TRUE(std::any_of(r.report.notes.begin(), r.report.notes.end(),
                          [](const std::string& n) { return n.find("collision resolution") != std::string::npos; }));
  // The plate is one cell thick: every corner still embeds consistently.
  EXPECT_TRUE(r.report.ok()) << (r.report.failures.empty() ? "" : r.report.failures[0].reason);
  check_vertex_neighbourhoods(b, emb, r.ve);
}

TEST(EmbedVertices, AssignNodesAvoidsUnrelatedNeighbours) {
  // Three vertices wanting node (2,2,2); vertex 0 is the closest. Vertex 1 is related to 0 (a curve),
  // vertex 2 is not: vertex 2 must avoid the nodes adjacent to vertex 0's node when it can.
  const Grid g(Vec3(0, 0, 0), 1.0, {6, 6, 6});
  const std::vector<Vec3> pts{Vec3(2.0, 2.0, 2.0), Vec3(2.3, 2.0, 2.0), Vec3(1.8, 2.0, 2.1)};
  const std::vector<std::vector<VertexId>> related{{1}, {0}, {}};
  std::vector<bool> displaced;
  const auto c = assign_coords(g, pts, related, 2, &displaced);
  EXPECT_EQ(c[0], (Int3{2, 2, 2}));
  EXPECT_FALSE(displaced[0]);
  EXPECT_TRUE(displaced[1]);
  EXPECT_TRUE(displaced[2]);
  // Vertex 1 (processed first: closer to the node it wanted) takes the nearest free node (3,2,2).
  EXPECT_EQ(c[1], (Int3{3, 2, 2}));
  // Vertex 2 takes the nearest free node not adjacent to vertex 0's or vertex 1's node, which is
  // brute-forced here over the search box.
  auto adjacent = [](const Int3& a, const Int3& b) {
    return std::abs(a[0] - b[0]) + std::abs(a[1] - b[1]) + std::abs(a[2] - b[2]) == 1;
  };
  double best = 1e300;
  Int3 want{};
  for (std::int64_t k = 0; k <= 4; ++k)
    for (std::int64_t j = 0; j <= 4; ++j)
      for (std::int64_t i = 0; i <= 4; ++i) {
        const Int3 n{i, j, k};
        if (n == c[0] || n == c[1] || adjacent(n, c[0]) || adjacent(n, c[1])) continue;
        const double d = (g.node_position(n) - pts[2]).squaredNorm();
        if (d < best - 1e-12) {
          best = d;
          want = n;
        }
      }
  EXPECT_EQ(c[2], want);
  EXPECT_FALSE(adjacent(c[2], c[0]));
  EXPECT_THROW((void)assign_coords(g, pts, std::vector<std::vector<VertexId>>(2), 2), InvalidInput);
}

TEST(EmbedVertices, AssignNodesInFrontOfArcs) {
  // A vertex at (2.4, 2.3, 2.2): its nearest node is (2,2,2). An arc leaving along +x puts that
  // node behind it; the wanted node is then the nearest cell corner in front: (3,2,2).
  const Grid g(Vec3(0, 0, 0), 1.0, {6, 6, 6});
  const std::vector<Vec3> pts{Vec3(2.4, 2.3, 2.2)};
  const std::vector<std::vector<VertexId>> related{{}};
  const std::vector<std::vector<ArcFront>> none{{}};
  EXPECT_EQ(assign_coords(g, pts, related, 2, nullptr, none)[0], (Int3{2, 2, 2}));
  const std::vector<std::vector<ArcFront>> plus_x{{{Vec3(1, 0, 0), 0}}};
  EXPECT_EQ(assign_coords(g, pts, related, 2, nullptr, plus_x)[0], (Int3{3, 2, 2}));
  // Two arcs leaving along +x and +y: the corner in front of both.
  const std::vector<std::vector<ArcFront>> xy{{{Vec3(1, 0, 0), 0}, {Vec3(0, 1, 0), 1}}};
  EXPECT_EQ(assign_coords(g, pts, related, 2, nullptr, xy)[0], (Int3{3, 3, 2}));
  // Opposite arcs (+x and -x): every corner is behind one of them; the nearest is kept.
  const std::vector<std::vector<ArcFront>> opposite{{{Vec3(1, 0, 0), 0}, {Vec3(-1, 0, 0), 1}}};
  EXPECT_EQ(assign_coords(g, pts, related, 2, nullptr, opposite)[0], (Int3{2, 2, 2}));
  // With a tolerance of a quarter cell (an arc turning by less than half a turn) a node 0.2 cells
  // behind counts as in front: (2,2,2) is kept; 0.4 cells behind does not.
  const std::vector<std::vector<ArcFront>> tolerant{{{Vec3(1, 0, 0), 0, 0.25}}};
  EXPECT_EQ(assign_coords(g, std::vector<Vec3>{Vec3(2.2, 2.3, 2.2)}, related, 2, nullptr, tolerant)[0],
            (Int3{2, 2, 2}));
  EXPECT_EQ(assign_coords(g, pts, related, 2, nullptr, tolerant)[0], (Int3{3, 2, 2}));
  // A vertex on a node is behind nothing: it stays.
  const std::vector<Vec3> on{Vec3(2, 2, 2)};
  EXPECT_EQ(assign_coords(g, on, related, 2, nullptr, plus_x)[0], (Int3{2, 2, 2}));
  EXPECT_THROW((void)assign_coords(g, pts, related, 2, nullptr, std::vector<std::vector<ArcFront>>(2)), InvalidInput);
}

// Two half circles between the same two vertices (a circle split at a diameter): at each vertex
// the arcs leave in opposite directions, so every cell corner lies behind one of them. The nearest
// corners lie behind the same half circle at both vertices, which would then have both its ends
// behind it (and a projection onto it from there lands on its other end). The second vertex takes
// the nearest corner behind the other half instead.
TEST(EmbedVertices, AssignNodesKeepsAHalfCircleFromHavingBothEndsBehind) {
  const Grid g(Vec3(0, 0, 0), 1.0, {8, 8, 8});
  // The diameter along x from (2.2, 2.5, 2.3) to (5.8, 2.5, 2.3); the half circles leave along
  // -z (curve 0, below) and +z (curve 1, above). Both vertices lie 0.3 above the plane z = 2.
  const std::vector<Vec3> pts{Vec3(2.2, 2.5, 2.3), Vec3(5.8, 2.5, 2.3)};
  const std::vector<std::vector<VertexId>> related{{1}, {0}};
  const std::vector<std::vector<ArcFront>> fronts{{{Vec3(0, 0, -1), 0, 0.0, true}, {Vec3(0, 0, 1), 1, 0.0, true}},
                                                  {{Vec3(0, 0, -1), 0, 0.0, true}, {Vec3(0, 0, 1), 1, 0.0, true}}};
  const auto c = assign_coords(g, pts, related, 2, nullptr, fronts);
  // Vertex 0 keeps its nearest node (z = 2, behind curve 1 by 0.3, ties in y broken by distance);
  // vertex 1 takes z = 3, behind curve 0 by 0.7, though z = 2 is nearer.
  EXPECT_EQ(c[0][2], 2);
  EXPECT_EQ(c[1][2], 3);
  EXPECT_EQ(c[0][0], 2);
  EXPECT_EQ(c[1][0], 6);
  // Without the other arc's end in play, or for arcs shorter than half a turn (whose projection
  // stays at the end), each vertex takes its nearest corner.
  const std::vector<std::vector<ArcFront>> separate{{{Vec3(0, 0, -1), 0, 0.0, true}, {Vec3(0, 0, 1), 1, 0.0, true}},
                                                    {{Vec3(0, 0, -1), 2, 0.0, true}, {Vec3(0, 0, 1), 3, 0.0, true}}};
  const std::vector<std::vector<ArcFront>> shorter{{{Vec3(0, 0, -1), 0}, {Vec3(0, 0, 1), 1}},
                                                   {{Vec3(0, 0, -1), 0}, {Vec3(0, 0, 1), 1}}};
  for (const auto& f : {separate, shorter}) {
    const auto d = assign_coords(g, pts, related, 2, nullptr, f);
    EXPECT_EQ(d[0][2], 2);
    EXPECT_EQ(d[1][2], 2);
  }
}

// A curve that is curved further on but leaves its vertex straight is no arc start there: at the
// hinge leaf's corner the straight bottom line (curved only where it runs into the knuckle) and
// the rising arc leave 142 degrees apart, and counting both as arcs left only the cell corner
// inside the solid, 1.2 cells away, whose edges could not carry the straight curve along x.
TEST(EmbedVertices, CurveLeavingStraightIsNoArcStart) {
  const BRep b = test::faceted_prism(test::hinge_profile(), 4.0);
  ASSERT_EQ(b.num_vertices(), 4);
  // Cell 0.5; the planes x = 0 and z = 0 pass through the corner (0, 3, 0), which lies 0.634 of a
  // cell into its cell along y (between the planes y = 2.683 and y = 3.183).
  Embedding emb(grid_over(Vec3(-2, 3.183 - 12 * 0.5, -2), 0.5, Vec3(6, 6, 7)));
  const StageRun r = run_stage(b, emb);
  EXPECT_TRUE(r.report.ok()) << (r.report.failures.empty() ? "" : r.report.failures[0].reason);
  int corners = 0;
  for (VertexId v = 0; v < b.num_vertices(); ++v) {
    const Vec3 p = b.vertex_point(v);
    if (std::abs(p.y() - 3.0) > 1e-9 || std::abs(p.z()) > 1e-9) continue;  // the top corners
    ++corners;
    const GridIndex want = emb.grid().nearest_node(emb.grid().transform().to_grid(p));
    EXPECT_EQ(r.ve.vertices[v].node, want) << "vertex " << v << " at " << p.transpose();
    EXPECT_NEAR((emb.grid().node_position(r.ve.vertices[v].node) - p).norm(), 0.183, 1e-9);
  }
  EXPECT_EQ(corners, 2);
  check_vertex_neighbourhoods(b, emb, r.ve);
}

TEST(EmbedVertices, CurveBetweenAdjacentNodesTakesTheirEdge) {
  // A box 3 x 3 x 1.1 cells: its short vertical edges (1.1 cells) join vertices on adjacent nodes
  // wherever rounding puts them one node apart. Each such curve must be paired, at both of its
  // vertices, with the one grid edge between the two nodes, whatever mu prefers.
  const BRep b = box_brep(Vec3(0.05, 0.05, 0.05), Vec3(3.05, 3.05, 1.15));
  Embedding emb(Grid(Vec3(-2, -2, -2), 1.0, {8, 8, 6}));
  const BRepQuery q(b);
  VertexEmbedding ve;
  const EmbedReport r = embed_vertices(b, q, emb, {}, &ve);
  ASSERT_TRUE(r.ok()) << r.failures[0].reason;
  const Grid& g = emb.grid().uniform();
  int adjacent = 0;
  for (CurveId c = 0; c < b.num_curves(); ++c) {
    const Curve& cu = b.curves[static_cast<std::size_t>(c)];
    const Int3 a = g.node_coord(ve.vertices[static_cast<std::size_t>(cu.start)].node);
    const Int3 e = g.node_coord(ve.vertices[static_cast<std::size_t>(cu.end)].node);
    if (std::abs(a[0] - e[0]) + std::abs(a[1] - e[1]) + std::abs(a[2] - e[2]) != 1) continue;
    ++adjacent;
    const CurveEndChoice* s = ve.find_end(cu.start, c, true);
    const CurveEndChoice* t = ve.find_end(cu.end, c, false);
    ASSERT_TRUE(s && t);
    EXPECT_EQ(s->grid_edge, t->grid_edge) << "curve " << c;
    const auto ends = g.edge_nodes(s->grid_edge);
    EXPECT_TRUE((ends[0] == g.node_id(a) && ends[1] == g.node_id(e)) || (ends[1] == g.node_id(a) && ends[0] == g.node_id(e)));
  }
  EXPECT_EQ(adjacent, 4);  // the four vertical edges
}

TEST(EmbedVertices, UnusedOctantsAreDecidedOutside) {
  // After a vertex is embedded, every octant at its node is either one of its inside cells or
  // decided outside, so that a later vertex cannot take it inside.
  const BRep b = box_brep(Vec3(0.1, 0.1, 0.1), Vec3(3.1, 3.1, 3.1));
  Embedding emb(Grid(Vec3(-2, -2, -2), 1.0, {8, 8, 8}));
  const BRepQuery q(b);
  VertexEmbedding ve;
  ASSERT_TRUE(embed_vertices(b, q, emb, {}, &ve).ok());
  const Grid& g = emb.grid().uniform();
  for (const VertexChoice& vc : ve.vertices) {
    int inside = 0, outside = 0;
    for (int o = 0; o < 8; ++o) {
      const Int3 x = g.node_coord(vc.node);
      const GridIndex c = g.cell_id(Int3{x[0] - 1 + (o & 1), x[1] - 1 + ((o >> 1) & 1), x[2] - 1 + ((o >> 2) & 1)});
      inside += emb.cell_owner(c) == 0;
      outside += emb.cell_owner(c) == kExcluded;
    }
    EXPECT_EQ(inside, 1);  // a box corner: one octant inside
    EXPECT_EQ(outside, 7);
  }
}

TEST(EmbedVertices, PyramidApexValence4) {
  const BRep b = generate_model("pyramid4");
  // The apex is the vertex at (0, 0, 1).
  VertexId apex = kNone;
  for (VertexId v = 0; v < b.num_vertices(); ++v) {
    if ((b.vertex_point(v) - Vec3(0, 0, 1)).norm() < 1e-9) apex = v;
  }
  ASSERT_NE(apex, kNone);
  Embedding emb(grid_over(Vec3(-1.5, -1.5, -0.5), 0.25, Vec3(1, 1, 1)));
  const StageRun r = run_stage(b, emb);
  const VertexChoice& vc = r.ve.vertices[apex];
  ASSERT_EQ(vc.status, VertexStatus::Embedded);
  EXPECT_NEAR((emb.grid().node_position(vc.node) - Vec3(0, 0, 1)).norm(), 0.0, 1e-12);
  // 4 distinct half-edges.
  ASSERT_EQ(vc.ends.size(), 4u);
  std::set<int> hes;
  for (const CurveEndChoice& e : vc.ends) hes.insert(e.half_edge);
  EXPECT_EQ(hes.size(), 4u);
  // 4 surfaces' paths forming a simple cycle.
  ASSERT_EQ(vc.stars.size(), 1u);
  const StarChoice& sc = vc.stars[0];
  ASSERT_EQ(sc.sectors.size(), 4u);
  std::vector<int> cycle;
  std::set<SurfaceId> surfaces;
  for (std::size_t i = 0; i < 4; ++i) {
    const auto& p = sc.sectors[i].path;
    ASSERT_GE(p.size(), 2u);
    if (i > 0) {
      EXPECT_EQ(p.front(), sc.sectors[i - 1].path.back());
    }
    cycle.insert(cycle.end(), p.begin(), p.end() - 1);
    surfaces.insert(sc.sectors[i].surface);
  }
  EXPECT_EQ(sc.sectors.back().path.back(), sc.sectors.front().path.front());
  EXPECT_EQ(surfaces.size(), 4u);
  const CycleSplit split = NodeStar::octahedron().split_cycle(cycle);
  ASSERT_TRUE(split.valid);
  EXPECT_EQ(split.right, sc.inside);
  // The inside octants lie below the apex (z < 0 side of the node), and include all 4 lower ones
  // or a subset consistent with the side faces; every inside cell centre is below the apex.
  ASSERT_FALSE(sc.inside_cells.empty());
  for (GridIndex c : sc.inside_cells) EXPECT_LT(emb.grid().cell_center(c).z(), 1.0);
  for (int o = 4; o < 8; ++o) EXPECT_FALSE(sc.inside & (StarMask{1} << o)) << "octant above the apex";
  EXPECT_TRUE(sc.normals_agree);
  check_vertex_neighbourhoods(b, emb, r.ve);
  // The base corners (valence 3) embed too.
  EXPECT_TRUE(r.report.ok()) << (r.report.failures.empty() ? "" : r.report.failures[0].reason);
}

TEST(EmbedVertices, PyramidValence7IsDiagnosed) {
  const BRep b = generate_model("pyramid7");
  Embedding emb(grid_over(Vec3(-1.5, -1.5, -0.5), 0.25, Vec3(1, 1, 1)));
  const StageRun r = run_stage(b, emb);
  int valence_failures = 0;
  for (const EntityDiagnostic& d : r.report.failures) {
    if (d.kind != "valence") continue;
    ++valence_failures;
    EXPECT_EQ(d.entity.dim, Dim::Vertex);
    EXPECT_NEAR((d.where - Vec3(0, 0, 1)).norm(), 0.0, 1e-9);
    EXPECT_EQ(d.suggested_cell_size, 0.0);
    EXPECT_NE(d.reason.find("6 edges"), std::string::npos);
    EXPECT_EQ(r.ve.vertices[d.entity.id].status, VertexStatus::Valence);
    EXPECT_EQ(emb.node_owner(r.ve.vertices[d.entity.id].node), d.entity.id);  // the node is still held
  }
  EXPECT_EQ(valence_failures, 1);
}

TEST(EmbedVertices, TwoVolumesShareTheInterfacePath) {
  // Two boxes sharing the face x = 1: the 4 interface corners have one star per volume; the
  // interface surface's faces are the same for both, the inside cells of the two volumes differ.
  const BRep b = two_box_brep(1);
  Embedding emb(grid_over(Vec3(-0.5, -0.5, -0.5), 0.25, Vec3(2, 1, 1)));
  const StageRun r = run_stage(b, emb);
  EXPECT_TRUE(r.report.ok()) << (r.report.failures.empty() ? "" : r.report.failures[0].reason);
  int interface_vertices = 0;
  for (VertexId v = 0; v < b.num_vertices(); ++v) {
    const VertexChoice& vc = r.ve.vertices[v];
    ASSERT_EQ(vc.status, VertexStatus::Embedded);
    if (vc.stars.size() != 2) continue;
    ++interface_vertices;
    EXPECT_EQ(vc.ends.size(), 4u);
    EXPECT_EQ(vc.stars[0].inside & vc.stars[1].inside, 0);
    EXPECT_EQ(vc.stars[0].inside_cells.size(), 1u);
    EXPECT_EQ(vc.stars[1].inside_cells.size(), 1u);
  }
  EXPECT_EQ(interface_vertices, 4);
  // Every owned face next to a vertex node has exactly one cell per adjacent volume.
  for (const auto& [f, s] : emb.sorted_faces()) {
    const auto fc = emb.grid().face_cells(f);
    const Surface& su = b.surfaces[s];
    const VolumeId c0 = emb.cell_owner(fc[0]), c1 = emb.cell_owner(fc[1]);
    if (su.outer == kNone) {
      EXPECT_EQ((c0 == su.inner) + (c1 == su.inner), 1);
    } else {
      EXPECT_TRUE((c0 == su.inner && c1 == su.outer) || (c0 == su.outer && c1 == su.inner)) << "face " << f;
    }
  }
}

TEST(EmbedVertices, ClaimsOfOthersAreRespected) {
  // Every grid edge at corner 0's node is already owned by a curve that does not end there: the
  // corner cannot be embedded (diagnosed as a collision), nothing else is taken from the owner, and
  // the other corners are unaffected.
  const BRep b = box_brep(Vec3(0, 0, 0), Vec3(1, 1, 1), 1);
  Embedding emb(grid_over(Vec3(-0.5, -0.5, -0.5), 0.25, Vec3(1, 1, 1)));
  const Grid& g = emb.grid().uniform();
  const Int3 corner = g.nearest_node(b.vertex_point(0));
  const CurveId foreign = 11;  // the z edge at (hi, hi): not incident to vertex 0
  std::vector<GridIndex> taken;
  const NodeStar star(emb.grid(), g.node_id(corner));
  for (const NodeStar::HalfEdge& he : star.half_edges()) {
    ASSERT_TRUE(emb.claim_edge(he.edge, foreign));
    taken.push_back(he.edge);
  }
  const StageRun r = run_stage(b, emb);
  ASSERT_EQ(r.report.failures.size(), 1u);
  const EntityDiagnostic& d = r.report.failures[0];
  EXPECT_EQ(d.kind, "collision");
  EXPECT_EQ(d.entity, (EntityRef{Dim::Vertex, 0}));
  EXPECT_EQ(d.where, b.vertex_point(0));
  EXPECT_GT(d.suggested_cell_size, 0.0);
  EXPECT_LT(d.suggested_cell_size, g.spacing());
  EXPECT_EQ(r.ve.vertices[0].status, VertexStatus::Collision);
  for (GridIndex e : taken) EXPECT_EQ(emb.edge_owner(e), foreign);
  for (const NodeStar::Octant& o : star.octants()) EXPECT_EQ(emb.cell_owner(o.cell), kNone);
  for (VertexId v = 1; v < 8; ++v) EXPECT_EQ(r.ve.vertices[v].status, VertexStatus::Embedded);
}

TEST(EmbedVertices, ProgressAndCancel) {
  const BRep b = box_brep(Vec3(0, 0, 0), Vec3(1, 1, 1), 1);
  Embedding emb(grid_over(Vec3(-0.5, -0.5, -0.5), 0.25, Vec3(1, 1, 1)));
  VertexOptions opt;
  double last = -1.0;
  bool monotone = true;
  opt.progress = [&](std::string_view stage, double f) {
    EXPECT_EQ(stage, "embed vertices");
    monotone = monotone && f >= last;
    last = f;
    return true;
  };
  run_stage(b, emb, opt);
  EXPECT_TRUE(monotone);
  EXPECT_EQ(last, 1.0);
  Embedding emb2(emb.grid());
  opt.progress = [](std::string_view, double f) { return f < 0.5; };
  EXPECT_THROW(run_stage(b, emb2, opt), Cancelled);
}

}  // namespace
}  // namespace hexembed
