// Curve chains (paper 4.2) on a box whose edges lie on grid lines: each chain is the straight run
// of grid edges between its vertices' nodes, collision-free, with the vertex half-edges at its ends.
#include "hexembed/brep/primitives.hpp"
#include "hexembed/embed/curve_paths.hpp"
#include "hexembed/embed/embed_vertices.hpp"
#include "hexembed/embed/inout.hpp"
#include "hexembed/embed/node_star.hpp"
#include "hexembed/embed/surfaces.hpp"

#include <gtest/gtest.h>

#include "faceted_models.hpp"

#include <cmath>
#include <set>

using namespace hexembed;

namespace {

struct Staged {
  BRep brep;
  std::unique_ptr<BRepQuery> query;
  Grid grid;
  std::unique_ptr<Embedding> emb;
  CurveEmbedding curves;
  EmbedReport report;
};

std::unique_ptr<Staged> stage_brep(BRep brep, double h, bool on_boundary) {
  auto s = std::make_unique<Staged>();
  s->brep = std::move(brep);
  s->query = std::make_unique<BRepQuery>(s->brep);
  GridOptions go;
  go.cell_size = h;
  s->grid = make_grid(s->brep.points, {}, go);
  s->emb = std::make_unique<Embedding>(s->grid);
  VertexEmbedding ve;
  EXPECT_TRUE(embed_vertices(s->brep, *s->query, *s->emb, {}, &ve).ok());
  for (const VertexChoice& vc : ve.vertices)
    for (GridIndex c : s->emb->grid().node_cells(vc.node))
      if (c != kNoGrid && s->emb->cell_owner(c) == kNone) s->emb->set_cell_owner(c, kExcluded);
  if (on_boundary) {
    std::vector<VolumeId> cls;
    classify_cells(*s->query, s->grid, cls);
    EXPECT_TRUE(label_cells(*s->query, cls, *s->emb).ok());
  }
  CurvePathOptions co;
  co.on_boundary = on_boundary;
  s->report = embed_curve_paths(*s->query, *s->emb, s->curves, co);
  return s;
}

std::unique_ptr<Staged> stage_box(const Vec3& lo, const Vec3& hi, double h, bool on_boundary) {
  return stage_brep(box_brep(lo, hi, 3), h, on_boundary);
}

}  // namespace

TEST(CurvePaths, BoxEdgesOnGridLinesBecomeStraightChains) {
  for (bool on_boundary : {false, true}) {
    auto s = stage_box(Vec3(0, 0, 0), Vec3(2, 1.5, 1), 0.25, on_boundary);
    ASSERT_TRUE(s->report.ok());
    std::set<GridIndex> all_nodes;
    for (CurveId c = 0; c < s->brep.num_curves(); ++c) {
      const CurvePath& p = s->curves.paths[static_cast<std::size_t>(c)];
      ASSERT_FALSE(p.empty());
      const Curve& cv = s->brep.curves[static_cast<std::size_t>(c)];
      const Vec3 a = s->brep.points[static_cast<std::size_t>(cv.points.front())];
      const Vec3 b = s->brep.points[static_cast<std::size_t>(cv.points.back())];
      // Straight: as many edges as cells along the curve, all along one axis, every node on the curve.
      EXPECT_EQ(static_cast<double>(p.edges.size()), std::round((b - a).norm() / 0.25)) << "curve " << c;
      for (GridIndex e : p.edges) EXPECT_EQ(Grid::axis_of(e), Grid::axis_of(p.edges.front()));
      for (GridIndex n : p.nodes) {
        EXPECT_LT(s->query->closest_on_curve(c, s->grid.node_position(n)).distance, 1e-9);
        EXPECT_EQ(s->emb->edge_owner(p.edges.front()), c);
      }
      // Collision-free: interior nodes belong to this curve only.
      for (std::size_t i = 1; i + 1 < p.nodes.size(); ++i) EXPECT_TRUE(all_nodes.insert(p.nodes[i]).second);
      for (GridIndex e : p.edges) EXPECT_EQ(s->emb->edge_owner(e), c);
    }
  }
}

TEST(CurvePaths, BoxBetweenGridLinesStillGivesCollisionFreeChainsNearTheCurves) {
  auto s = stage_box(Vec3(0.07, 0.11, 0.13), Vec3(2.03, 1.49, 1.02), 0.2, true);
  ASSERT_TRUE(s->report.ok());
  std::set<GridIndex> interior;
  for (CurveId c = 0; c < s->brep.num_curves(); ++c) {
    const CurvePath& p = s->curves.paths[static_cast<std::size_t>(c)];
    ASSERT_FALSE(p.empty());
    for (GridIndex n : p.nodes)
      EXPECT_LT(s->query->closest_on_curve(c, s->grid.node_position(n)).distance, 1.75 * 0.2 + 1e-9);
    for (std::size_t i = 1; i + 1 < p.nodes.size(); ++i) EXPECT_TRUE(interior.insert(p.nodes[i]).second);
    for (std::size_t i = 0; i < p.edges.size(); ++i) {
      const auto en = s->grid.edge_nodes(p.edges[i]);
      EXPECT_TRUE((en[0] == p.nodes[i] && en[1] == p.nodes[i + 1]) || (en[1] == p.nodes[i] && en[0] == p.nodes[i + 1]));
      int first = 0, count = 0;
      EXPECT_TRUE(boundary_run(*s->emb, p.edges[i], 0, &first, &count)) << "chains follow the cells' boundary";
    }
  }
}

// separates_all: the junction test of an assembly's curve edges (section 6).
TEST(CurvePaths, SeparatesAllNamesTheJunctionEdgesOfThreeVolumes) {
  // A 2x2x1 grid; the z edge at the centre node (1, 1, 0) has the four cells around it.
  const Grid grid(Vec3::Zero(), 1.0, {2, 2, 1});
  Embedding emb(grid);
  const GridIndex e = Grid::edge_id(grid.node_id(1, 1, 0), 2);
  const auto cells = grid.edge_cells(e);
  for (GridIndex c : cells) ASSERT_NE(c, kNoGrid);
  // Cells in cyclic order: volume 0, volume 0, volume 1, outside: interfaces 0|1, 1|outside and
  // 0|outside meet at the edge (a T-junction of three surfaces).
  emb.set_cell_owner(cells[0], 0);
  emb.set_cell_owner(cells[1], 0);
  emb.set_cell_owner(cells[2], 1);
  emb.set_cell_owner(cells[3], kExcluded);
  using P = std::pair<VolumeId, VolumeId>;
  EXPECT_TRUE(separates_all(emb, e, {P{0, 1}, P{kNone, 1}, P{kNone, 0}}));
  EXPECT_TRUE(separates_all(emb, e, {P{0, 1}}));
  EXPECT_TRUE(separates_all(emb, e, {}));
  // Volume 2 is not at this edge.
  EXPECT_FALSE(separates_all(emb, e, {P{0, 1}, P{1, 2}}));
  EXPECT_FALSE(separates_all(emb, e, {P{kNone, 2}}));
  // An edge beside the junction: on volume 0's boundary with the outside only.
  emb.set_cell_owner(cells[2], 0);
  EXPECT_TRUE(separates_all(emb, e, {P{kNone, 0}}));
  EXPECT_FALSE(separates_all(emb, e, {P{0, 1}, P{kNone, 0}})) << "a chain here would let the fronts pass the curve";
}

// Closed curves without vertices (section 4.2): the chain starts at a grid edge near the curve's
// first point and must come back to it after a whole turn. Wherever that first point falls
// against the grid (here: the rims of a cylinder turned through one facet in twelve steps), the
// start node may lie just before or just after it on the curve; neither may block the chain, nor
// may the chain close early around a grid face near its start.
TEST(CurvePaths, ClosedCurvesWithoutVerticesCloseAfterAWholeTurn) {
  const double r = 1.3;
  const int n = 36;
  for (const double tilt : {0.0, 0.5})
    for (const double h : {0.25, 0.5})
      for (int k = 0; k < 12; ++k) {
        const double phase = (2.0 * M_PI / n) * k / 12.0;
        auto s = stage_brep(test::faceted_cylinder(r, 0.8, n, phase, tilt), h, true);
        ASSERT_EQ(s->brep.num_vertices(), 0);
        ASSERT_EQ(s->brep.num_curves(), 2);
        ASSERT_TRUE(s->report.ok()) << "tilt " << tilt << ", cell " << h << ", phase step " << k << ": "
                                    << s->report.failures.front().reason;
        for (CurveId c = 0; c < 2; ++c) {
          const CurvePath& p = s->curves.paths[static_cast<std::size_t>(c)];
          ASSERT_FALSE(p.empty());
          EXPECT_EQ(p.nodes.front(), p.nodes.back()) << "a cycle";
          // A staircase around a circle has about 8 r / h edges; a loop that closed early has 4.
          EXPECT_GE(static_cast<double>(p.edges.size()), 6.0 * r / h)
              << "tilt " << tilt << ", cell " << h << ", phase step " << k << ", curve " << c;
          std::set<GridIndex> seen(p.nodes.begin() + 1, p.nodes.end());
          EXPECT_EQ(seen.size(), p.nodes.size() - 1) << "simple";
          for (GridIndex e : p.edges) {
            int first = 0, count = 0;
            EXPECT_TRUE(boundary_run(*s->emb, e, 0, &first, &count)) << "phase step " << k << ": on the boundary";
          }
          for (GridIndex nd : p.nodes)
            EXPECT_LT(s->query->closest_on_curve(c, s->grid.node_position(nd)).distance, 1.75 * h + 1e-9);
        }
      }
}

// A curve the search cannot route is reported where the search got farthest along it: a point on
// the curve, not its middle. A tilted cylinder 1.3 cells thick at a cell of 0.6 blocks a rim.
TEST(CurvePaths, BlockedCurveIsReportedWhereTheSearchStopped) {
  auto s = stage_brep(test::faceted_cylinder(1.3, 0.8, 36, 0.0, 0.5), 0.6, true);
  int blocked = 0;
  for (const EntityDiagnostic& f : s->report.failures) {
    if (f.kind != "blocked path") continue;
    ++blocked;
    ASSERT_EQ(f.entity.dim, Dim::Curve);
    EXPECT_LT(s->query->closest_on_curve(f.entity.id, f.where).distance, 1e-9) << "curve " << f.entity.id;
    EXPECT_NEAR(f.suggested_cell_size, 0.3, 1e-12);
  }
  EXPECT_GE(blocked, 1);
}
