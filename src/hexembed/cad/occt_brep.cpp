/// @file occt_brep.cpp
/// The shared OpenCASCADE shape -> faceted B-Rep path (see occt_brep.hpp): imprinting, tessellation,
/// the watertight point pool (kernel vertices, edge polylines shared by their faces, seams merged,
/// poles and apexes collapsed), orientation per solid use, and finalize.
#include "hexembed/cad/occt_brep.hpp"

#include "hexembed/brep/finalize.hpp"
#include "hexembed/cad/overlaps.hpp"
#include "hexembed/cad/surface_crossings.hpp"
#include "hexembed/core/errors.hpp"
#include "hexembed/core/progress.hpp"

#include <BOPAlgo_Builder.hxx>
#include <BRepBndLib.hxx>
#include <BRepMesh_IncrementalMesh.hxx>
#include <BRepTools.hxx>
#include <BRep_Builder.hxx>
#include <BRep_Tool.hxx>
#include <Bnd_Box.hxx>
#include <IMeshTools_Parameters.hxx>
#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <Message_PrinterOStream.hxx>
#include <Poly_PolygonOnTriangulation.hxx>
#include <Poly_Triangulation.hxx>
#include <Standard_Failure.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopLoc_Location.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopTools_ListOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Compound.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Face.hxx>
#include <TopoDS_Vertex.hxx>
#include <gp_Pnt.hxx>
#include <gp_Trsf.hxx>

#include <algorithm>
#include <array>
#include <cmath>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

namespace hexembed::occt {

namespace {

Vec3 to_vec(const gp_Pnt& p) { return {p.X(), p.Y(), p.Z()}; }

/// Step 1: the distinct solids of the shape (in exploration order) and a warning for loose faces.
std::vector<TopoDS_Shape> collect_solids(const TopoDS_Shape& shape, ImportInfo& info) {
  TopTools_IndexedMapOfShape map;
  for (TopExp_Explorer ex(shape, TopAbs_SOLID); ex.More(); ex.Next()) map.Add(ex.Current());
  std::vector<TopoDS_Shape> solids;
  solids.reserve(static_cast<std::size_t>(map.Extent()));
  for (int i = 1; i <= map.Extent(); ++i) solids.push_back(map(i));
  // Faces outside the solids that are not faces of a solid too (a BREP written by gmsh lists every
  // entity again at the top level).
  TopTools_IndexedMapOfShape solid_faces, loose_faces;
  for (int i = 1; i <= map.Extent(); ++i) TopExp::MapShapes(map(i), TopAbs_FACE, solid_faces);
  for (TopExp_Explorer ex(shape, TopAbs_FACE, TopAbs_SOLID); ex.More(); ex.Next())
    if (!solid_faces.Contains(ex.Current())) loose_faces.Add(ex.Current());
  const Index loose = loose_faces.Extent();
  if (loose > 0 && !solids.empty())
    info.warnings.push_back(std::to_string(loose) + " face(s) outside any solid were ignored");
  return solids;
}

/// Step 2: imprint and glue touching solids so that a shared face is one TopoDS_Face used by both.
/// Replaces `solids` by their images (same order) and carries the names over. Overlapping solids
/// (a piece of the result that belongs to two inputs) throw, or with OverlapPolicy::Subtract are cut
/// apart first (overlaps.hpp) and fused again. An input split in several pieces throws.
/// The full general fuse is used (no BOPAlgo_GlueShift/GlueFull): the glue options skip the
/// face/face intersections, so interpenetrating solids would pass unnoticed (each would need a
/// pairwise BRepAlgoAPI_Common, dearer than the fuse). What gmsh's fragment does, too.
void imprint_solids(std::vector<TopoDS_Shape>& solids, ShapeNames& names, const ImportOptions& options, double fuzzy,
                    const std::string& source, ImportInfo& info) {
  Fuse fuse = general_fuse(solids, fuzzy, source);
  if (const std::vector<Overlap> overlaps = find_overlaps(fuse); !overlaps.empty()) {
    if (options.overlaps == OverlapPolicy::Error) fail(source, overlap_message(solids, names, overlaps.front()));
    subtract_overlaps(solids, names, overlaps, options.overlap_priority, fuzzy, source, info);
    fuse = general_fuse(solids, fuzzy, source);
    if (const std::vector<Overlap> left = find_overlaps(fuse); !left.empty())
      fail(source, "after cutting the overlaps apart, " + overlap_message(solids, names, left.front()));
  }
  BOPAlgo_Builder& builder = *fuse.builder;
  const TopTools_IndexedMapOfShape& result = fuse.result;
  const std::vector<std::vector<int>>& pieces = fuse.pieces;
  for (std::size_t i = 0; i < solids.size(); ++i) {
    if (pieces[i].size() != 1)
      fail(source, solid_label(names, solids[i], i) + (pieces[i].empty() ? " vanished while imprinting"
                                                                         : " is cut into pieces by another solid "
                                                                           "(the solids overlap)"));
  }
  if (static_cast<std::size_t>(result.Extent()) > solids.size())
    fail(source, "imprinting made " + std::to_string(result.Extent()) + " solids out of " +
                     std::to_string(solids.size()) + ": the solids overlap");

  // Carry the names over to the images (faces split by imprinting keep their name on every piece).
  ShapeNames renamed;
  for (ShapeNames::Iterator it(names); it.More(); it.Next()) {
    const TopoDS_Shape& s = it.Key();
    if (s.ShapeType() == TopAbs_SOLID) continue;
    const TopTools_ListOfShape& mods = builder.Modified(s);
    if (mods.IsEmpty()) {
      if (!builder.IsDeleted(s)) renamed.Bind(s, it.Value());
    } else {
      for (TopTools_ListOfShape::Iterator m(mods); m.More(); m.Next()) renamed.Bind(m.Value(), it.Value());
    }
  }
  for (std::size_t i = 0; i < solids.size(); ++i) {
    const TopoDS_Shape image = result(pieces[i][0]);
    if (const std::string* n = names.Seek(solids[i]); n != nullptr) renamed.Bind(image, *n);
    solids[i] = image;
  }
  names = std::move(renamed);
}

/// Kernel topology after imprinting: indexed maps (1-based, as OpenCASCADE) and edge classes.
struct Topology {
  TopTools_IndexedMapOfShape faces, edges, vertices;
  std::vector<char> seam, degenerate;  // per edge, 0-based
};

Topology map_topology(const std::vector<TopoDS_Shape>& solids) {
  Topology t;
  for (const TopoDS_Shape& s : solids) TopExp::MapShapes(s, TopAbs_FACE, t.faces);
  for (int f = 1; f <= t.faces.Extent(); ++f) TopExp::MapShapes(t.faces(f), TopAbs_EDGE, t.edges);
  for (int e = 1; e <= t.edges.Extent(); ++e) TopExp::MapShapes(t.edges(e), TopAbs_VERTEX, t.vertices);
  t.seam.assign(static_cast<std::size_t>(t.edges.Extent()), 0);
  t.degenerate.assign(static_cast<std::size_t>(t.edges.Extent()), 0);
  for (int e = 1; e <= t.edges.Extent(); ++e)
    t.degenerate[static_cast<std::size_t>(e - 1)] = BRep_Tool::Degenerated(TopoDS::Edge(t.edges(e))) ? 1 : 0;
  // A seam is an edge used twice by one face (both sides of a periodic surface's parametrisation).
  // BRep_Tool::IsClosed alone is not enough: two faces cut from one cylinder share an edge that
  // has two pcurves on that surface, yet it bounds two faces once each and is a real curve.
  std::vector<int> seen_in(static_cast<std::size_t>(t.edges.Extent()), 0);
  for (int f = 1; f <= t.faces.Extent(); ++f) {
    const TopoDS_Face& face = TopoDS::Face(t.faces(f));
    for (TopExp_Explorer ex(face, TopAbs_EDGE); ex.More(); ex.Next()) {
      const std::size_t e = static_cast<std::size_t>(t.edges.FindIndex(ex.Current()) - 1);
      if (t.degenerate[e]) continue;
      if (seen_in[e] == f && BRep_Tool::IsClosed(TopoDS::Edge(ex.Current()), face)) t.seam[e] = 1;
      seen_in[e] = f;
    }
  }
  return t;
}

/// The point pool under construction and the per-edge polylines shared by the faces.
struct PoolBuilder {
  std::vector<Vec3> points;
  std::vector<Index> vertex_point;             // per kernel vertex (0-based)
  std::vector<std::vector<Index>> edge_points;  // per kernel edge: polyline in the reference polygon's order
  std::vector<std::array<int, 2>> edge_ends;    // per kernel edge: kernel vertices (0-based) at front/back
  Index mismatched_edges = 0;

  Index add(const Vec3& p) {
    points.push_back(p);
    return static_cast<Index>(points.size() - 1);
  }
};

/// Parametric first and last vertices of an edge (independent of the edge's orientation).
std::pair<TopoDS_Vertex, TopoDS_Vertex> edge_vertices(const TopoDS_Shape& edge) {
  TopoDS_Vertex v1, v2;
  TopExp::Vertices(TopoDS::Edge(edge.Oriented(TopAbs_FORWARD)), v1, v2);
  return {v1, v2};
}

/// Collapsing a pole or an apex can fold two parametric triangles onto each other (the same three
/// points in opposite orders, zero area: a node on a cone's generator next to the apex). Each such
/// pair cancels out topologically: remove both, keeping the surface closed and manifold.
void cancel_folds(std::vector<Triangle>& tris) {
  std::vector<std::pair<Triangle, std::size_t>> keyed(tris.size());
  for (std::size_t i = 0; i < tris.size(); ++i) {
    Triangle k = tris[i];
    std::sort(k.begin(), k.end());
    keyed[i] = {k, i};
  }
  std::sort(keyed.begin(), keyed.end());
  // Orientation parity of a triangle relative to its sorted key: even permutation = same orientation.
  auto parity = [](const Triangle& t) {
    const Triangle r{t[1], t[2], t[0]}, rr{t[2], t[0], t[1]};
    Triangle k = t;
    std::sort(k.begin(), k.end());
    return t == k || r == k || rr == k;
  };
  std::vector<char> drop(tris.size(), 0);
  for (std::size_t i = 0; i < keyed.size();) {
    std::size_t j = i;
    while (j < keyed.size() && keyed[j].first == keyed[i].first) ++j;
    std::vector<std::size_t> even, odd;
    for (std::size_t k = i; k < j; ++k) (parity(tris[keyed[k].second]) ? even : odd).push_back(keyed[k].second);
    for (std::size_t k = 0; k < std::min(even.size(), odd.size()); ++k) drop[even[k]] = drop[odd[k]] = 1;
    i = j;
  }
  std::size_t w = 0;
  for (std::size_t i = 0; i < tris.size(); ++i)
    if (!drop[i]) tris[w++] = tris[i];
  tris.resize(w);
}

/// Step 4, per face: maps every triangulation node of `face` to a pool point (edge nodes through
/// the edges' shared polylines, interior nodes new) and returns the face's triangles in the
/// orientation of the underlying surface's normal; collapsed triangles are dropped.
std::vector<Triangle> face_triangles(const TopoDS_Face& face, int face_index, const Topology& topo, PoolBuilder& pool,
                                     const std::string& source) {
  TopLoc_Location loc;
  const Handle(Poly_Triangulation)& tri = BRep_Tool::Triangulation(face, loc);
  if (tri.IsNull() || tri->NbTriangles() == 0)
    fail(source, "face " + std::to_string(face_index) + " could not be tessellated");
  const gp_Trsf trsf = loc.Transformation();
  auto node = [&](int k) { return to_vec(tri->Node(k).Transformed(trsf)); };
  std::vector<Index> node_point(static_cast<std::size_t>(tri->NbNodes()), kNone);

  for (TopExp_Explorer ex(face, TopAbs_EDGE); ex.More(); ex.Next()) {
    const TopoDS_Edge& edge = TopoDS::Edge(ex.Current());
    const std::size_t e = static_cast<std::size_t>(topo.edges.FindIndex(edge) - 1);
    const Handle(Poly_PolygonOnTriangulation)& poly = BRep_Tool::PolygonOnTriangulation(edge, tri, loc);
    if (topo.degenerate[e]) {
      // A pole or an apex: every node of the collapsed edge is the vertex's point.
      const auto [v1, v2] = edge_vertices(edge);
      if (v1.IsNull()) continue;
      const Index p = pool.vertex_point[static_cast<std::size_t>(topo.vertices.FindIndex(v1) - 1)];
      if (!poly.IsNull()) {
        for (int k = 1; k <= poly->NbNodes(); ++k) node_point[static_cast<std::size_t>(poly->Node(k) - 1)] = p;
      } else {  // no polygon stored: collapse the nodes lying on the vertex
        const double tol = std::max(BRep_Tool::Tolerance(v1), 1e-12);
        for (int k = 1; k <= tri->NbNodes(); ++k)
          if ((node(k) - pool.points[static_cast<std::size_t>(p)]).norm() <= tol) node_point[static_cast<std::size_t>(k - 1)] = p;
      }
      continue;
    }
    if (poly.IsNull() || poly->NbNodes() < 2)
      fail(source, "edge " + std::to_string(e + 1) + " of face " + std::to_string(face_index) +
                       " has no tessellation (OpenCASCADE could not mesh it)");
    const int n = poly->NbNodes();
    std::vector<Index>& pts = pool.edge_points[e];
    if (pts.empty()) {
      // First face seen with this edge: its polygon defines the edge's polyline.
      auto [v1, v2] = edge_vertices(edge);
      if (v1.IsNull() || v2.IsNull()) fail(source, "edge " + std::to_string(e + 1) + " has no end vertex");
      int a = topo.vertices.FindIndex(v1) - 1, b = topo.vertices.FindIndex(v2) - 1;
      const Vec3 first = node(poly->Node(1));
      const Vec3& pa = pool.points[static_cast<std::size_t>(pool.vertex_point[static_cast<std::size_t>(a)])];
      const Vec3& pb = pool.points[static_cast<std::size_t>(pool.vertex_point[static_cast<std::size_t>(b)])];
      if (a != b && (first - pb).norm() < (first - pa).norm()) std::swap(a, b);
      pts.resize(static_cast<std::size_t>(n));
      pts.front() = pool.vertex_point[static_cast<std::size_t>(a)];
      pts.back() = pool.vertex_point[static_cast<std::size_t>(b)];
      for (int k = 2; k < n; ++k) pts[static_cast<std::size_t>(k - 1)] = pool.add(node(poly->Node(k)));
      pool.edge_ends[e] = {a, b};
    }
    const int m = static_cast<int>(pts.size());
    auto pool_pt = [&](int k) -> const Vec3& { return pool.points[static_cast<std::size_t>(pts[static_cast<std::size_t>(k)])]; };
    if (n == m) {
      // Same discretisation (the normal case): match the direction on a few nodes.
      double fwd = 0.0, rev = 0.0;
      for (int k : {0, 1, n - 2, n - 1}) {
        const Vec3 x = node(poly->Node(k + 1));
        fwd += (x - pool_pt(k)).norm();
        rev += (x - pool_pt(n - 1 - k)).norm();
      }
      const bool reversed = rev < fwd;
      for (int k = 0; k < n; ++k) {
        Index& slot = node_point[static_cast<std::size_t>(poly->Node(k + 1) - 1)];
        if (slot == kNone) slot = pts[static_cast<std::size_t>(reversed ? n - 1 - k : k)];
      }
    } else {
      // Different discretisation on this face (should not happen with BRepMesh): nearest polyline point.
      ++pool.mismatched_edges;
      for (int k = 1; k <= n; ++k) {
        const Vec3 x = node(poly->Node(k));
        int best = 0;
        double best_d = 1e300;
        for (int j = 0; j < m; ++j) {
          const double d = (x - pool_pt(j)).squaredNorm();
          if (d < best_d) best_d = d, best = j;
        }
        Index& slot = node_point[static_cast<std::size_t>(poly->Node(k) - 1)];
        if (slot == kNone) slot = pts[static_cast<std::size_t>(best)];
      }
    }
  }
  for (int k = 1; k <= tri->NbNodes(); ++k) {
    Index& slot = node_point[static_cast<std::size_t>(k - 1)];
    if (slot == kNone) slot = pool.add(node(k));
  }

  std::vector<Triangle> out;
  out.reserve(static_cast<std::size_t>(tri->NbTriangles()));
  const bool mirrored = trsf.IsNegative();
  bool collapsed = false;
  for (int t = 1; t <= tri->NbTriangles(); ++t) {
    int a = 0, b = 0, c = 0;
    tri->Triangle(t).Get(a, b, c);
    Triangle tr{node_point[static_cast<std::size_t>(a - 1)], node_point[static_cast<std::size_t>(b - 1)],
                node_point[static_cast<std::size_t>(c - 1)]};
    if (tr[0] == tr[1] || tr[1] == tr[2] || tr[0] == tr[2]) {
      collapsed = true;
      continue;
    }
    if (mirrored) std::swap(tr[1], tr[2]);
    out.push_back(tr);
  }
  if (collapsed) cancel_folds(out);
  return out;
}

/// Signed volume contribution of triangles (divergence theorem about `origin`).
double signed_volume(const std::vector<Triangle>& tris, const std::vector<Vec3>& pts, const Vec3& origin) {
  double v = 0.0;
  for (const Triangle& t : tris) {
    const Vec3 a = pts[static_cast<std::size_t>(t[0])] - origin, b = pts[static_cast<std::size_t>(t[1])] - origin,
               c = pts[static_cast<std::size_t>(t[2])] - origin;
    v += a.dot(b.cross(c));
  }
  return v / 6.0;
}

std::string face_label(const ShapeNames& names, const TopoDS_Shape& face, int i) {
  std::string s = "face " + std::to_string(i);
  if (const std::string* n = names.Seek(face); n != nullptr && !n->empty()) s += " '" + *n + "'";
  return s;
}

}  // namespace

void silence_messages() {
  static std::once_flag once;
  std::call_once(once, [] {
    const Handle(Message_Messenger)& messenger = Message::DefaultMessenger();
    messenger->RemovePrinters(STANDARD_TYPE(Message_PrinterOStream));
  });
}

std::mutex& exchange_mutex() {
  static std::mutex m;
  return m;
}

void fail(const std::string& source, const std::string& what) { throw InvalidInput(source + ": " + what); }

std::string solid_label(const ShapeNames& names, const TopoDS_Shape& solid, std::size_t i) {
  std::string s = "solid " + std::to_string(i + 1);
  if (const std::string* n = names.Seek(solid); n != nullptr && !n->empty()) s += " '" + *n + "'";
  return s;
}

namespace {

/// Steps 1-8 of `shape_to_brep` (everything but finalize), filling `brep` from `input`.
void build_brep(ShapeInput& input, const ImportOptions& options, const std::string& source, BRep& brep) {
  {
    // Step 1: solids and the model's size.
    std::vector<TopoDS_Shape> solids = collect_solids(input.shape, input.info);
    if (solids.empty()) fail(source, "the file holds no solid");
    Bnd_Box box;
    for (const TopoDS_Shape& s : solids) BRepBndLib::Add(s, box, false);
    if (box.IsVoid()) fail(source, "the solids have no geometry");
    const double diagonal = std::sqrt(box.SquareExtent());
    if (!std::isfinite(diagonal) || diagonal <= 0.0) fail(source, "the model has no extent (bounding box diagonal 0)");
    report_progress(options.progress, "import", 0.1);

    // Step 2: imprint touching solids (STEP keeps no shared faces).
    if (solids.size() > 1) imprint_solids(solids, input.names, options, options.fuzzy * diagonal, source, input.info);
    report_progress(options.progress, "import", 0.3);

    // Step 3: tessellate. Clean first: a file may carry a triangulation made with other settings.
    TopoDS_Compound all;
    BRep_Builder builder;
    builder.MakeCompound(all);
    for (const TopoDS_Shape& s : solids) builder.Add(all, s);
    BRepTools::Clean(all);
    double deflection = options.deflection;
    if (!(deflection > 0.0)) deflection = options.cell_size > 0.0 ? options.cell_size / 10.0 : 1e-3 * diagonal;
    IMeshTools_Parameters params;
    params.Deflection = deflection;
    params.Angle = options.angular_deflection > 0.0 ? options.angular_deflection : 0.35;
    params.Relative = Standard_False;
    params.InParallel = Standard_True;  // faces are meshed independently: the result does not depend on it
    BRepMesh_IncrementalMesh mesher(all, params);
    if (!mesher.IsDone()) fail(source, "tessellation failed (OpenCASCADE BRepMesh)");
    report_progress(options.progress, "import", 0.6);

    // Step 4: one watertight point pool; per face its triangles in the surface's natural orientation.
    const Topology topo = map_topology(solids);
    PoolBuilder pool;
    pool.vertex_point.resize(static_cast<std::size_t>(topo.vertices.Extent()));
    for (int v = 1; v <= topo.vertices.Extent(); ++v)
      pool.vertex_point[static_cast<std::size_t>(v - 1)] = pool.add(to_vec(BRep_Tool::Pnt(TopoDS::Vertex(topo.vertices(v)))));
    pool.edge_points.resize(static_cast<std::size_t>(topo.edges.Extent()));
    pool.edge_ends.assign(static_cast<std::size_t>(topo.edges.Extent()), {-1, -1});
    const int nf = topo.faces.Extent();
    std::vector<std::vector<Triangle>> face_tris(static_cast<std::size_t>(nf));
    for (int f = 1; f <= nf; ++f) {
      face_tris[static_cast<std::size_t>(f - 1)] = face_triangles(TopoDS::Face(topo.faces(f)), f, topo, pool, source);
      if (f % 64 == 0) report_progress(options.progress, "import", 0.6 + 0.3 * f / nf);
    }
    if (pool.mismatched_edges > 0)
      input.info.warnings.push_back(std::to_string(pool.mismatched_edges) +
                                    " edge tessellation(s) differed between faces and were snapped");

    // Step 4b: faces crossing each other (a self-intersecting solid): each face's triangles once,
    // so a face shared by two imprinted solids is not compared with itself. Crossings shallower than
    // the deflection are the chords of nearly tangent faces, not a fault of the model.
    if (options.self_intersections != SelfIntersectionPolicy::Skip) {
      std::vector<Triangle> all_tris;
      std::vector<int> tri_face;
      for (int f = 0; f < nf; ++f)
        for (const Triangle& t : face_tris[static_cast<std::size_t>(f)]) {
          all_tris.push_back(t);
          tri_face.push_back(f);
        }
      check_surface_crossings(
          pool.points, all_tris, std::max(1e-6 * diagonal, deflection),
          [&](Index t) {
            const int f = tri_face[static_cast<std::size_t>(t)];
            return face_label(input.names, topo.faces(f + 1), f + 1);
          },
          "model (its faces cross each other)", source, options, input.info);
    }

    // Step 5: face uses per solid (FORWARD: the surface normal points out of the solid); solids
    // whose uses enclose a negative volume are inside out and get their uses reversed.
    struct Use {
      std::size_t solid;
      bool forward;
    };
    std::vector<std::vector<Use>> uses(static_cast<std::size_t>(nf));
    const Vec3 centre = 0.5 * (to_vec(box.CornerMin()) + to_vec(box.CornerMax()));
    std::vector<double> face_volume(static_cast<std::size_t>(nf));
    for (int f = 0; f < nf; ++f)
      face_volume[static_cast<std::size_t>(f)] = signed_volume(face_tris[static_cast<std::size_t>(f)], pool.points, centre);
    for (std::size_t s = 0; s < solids.size(); ++s) {
      std::vector<std::pair<int, bool>> mine;
      double volume = 0.0;
      for (TopExp_Explorer ex(solids[s], TopAbs_FACE); ex.More(); ex.Next()) {
        const int f = topo.faces.FindIndex(ex.Current()) - 1;
        const TopAbs_Orientation o = ex.Current().Orientation();
        if (o != TopAbs_FORWARD && o != TopAbs_REVERSED)
          fail(source, face_label(input.names, ex.Current(), f + 1) + " is internal to " +
                           solid_label(input.names, solids[s], s) + " (unsupported)");
        mine.emplace_back(f, o == TopAbs_FORWARD);
        volume += (o == TopAbs_FORWARD ? 1.0 : -1.0) * face_volume[static_cast<std::size_t>(f)];
      }
      const bool inside_out = volume < 0.0;
      if (inside_out)
        input.info.warnings.push_back(solid_label(input.names, solids[s], s) + " was inside out and was reversed");
      for (const auto& [f, fwd] : mine) uses[static_cast<std::size_t>(f)].push_back({s, fwd != inside_out});
    }

    // Step 6: surfaces (one per face, inner = the solid the normal points out of) and volumes.
    brep.volumes.resize(solids.size());
    for (std::size_t s = 0; s < solids.size(); ++s)
      if (const std::string* n = input.names.Seek(solids[s]); n != nullptr) brep.volumes[s].name = *n;
    brep.surfaces.resize(static_cast<std::size_t>(nf));
    for (int f = 0; f < nf; ++f) {
      const std::vector<Use>& u = uses[static_cast<std::size_t>(f)];
      Surface& surf = brep.surfaces[static_cast<std::size_t>(f)];
      surf.triangles = std::move(face_tris[static_cast<std::size_t>(f)]);
      if (const std::string* n = input.names.Seek(topo.faces(f + 1)); n != nullptr) surf.name = *n;
      const std::string what = face_label(input.names, topo.faces(f + 1), f + 1);
      if (u.empty() || u.size() > 2) fail(source, what + " is used by " + std::to_string(u.size()) + " solid sides");
      if (u.size() == 2 && u[0].solid == u[1].solid)
        fail(source, what + " lies inside " + solid_label(input.names, solids[u[0].solid], u[0].solid) +
                         " (used from both sides)");
      if (u.size() == 2 && u[0].forward == u[1].forward)
        fail(source, what + " is oriented the same way by " + solid_label(input.names, solids[u[0].solid], u[0].solid) +
                         " and " + solid_label(input.names, solids[u[1].solid], u[1].solid));
      if (u.size() == 1) {
        surf.inner = static_cast<VolumeId>(u[0].solid);
        if (!u[0].forward)
          for (Triangle& t : surf.triangles) std::swap(t[1], t[2]);
      } else {
        const Use& in = u[0].forward ? u[0] : u[1];
        const Use& out = u[0].forward ? u[1] : u[0];
        surf.inner = static_cast<VolumeId>(in.solid);
        surf.outer = static_cast<VolumeId>(out.solid);
      }
    }
    for (int f = 0; f < nf; ++f) {
      const Surface& surf = brep.surfaces[static_cast<std::size_t>(f)];
      brep.volumes[static_cast<std::size_t>(surf.inner)].surfaces.push_back({f, false});
      if (surf.outer != kNone) brep.volumes[static_cast<std::size_t>(surf.outer)].surfaces.push_back({f, true});
    }

    // Step 7: curves (edges that are neither seams nor degenerate) and the vertices ending them.
    const int ne = topo.edges.Extent(), nv = topo.vertices.Extent();
    std::vector<VertexId> vertex_id(static_cast<std::size_t>(nv), kNone);
    Index seams = 0, degenerate = 0;
    for (int e = 0; e < ne; ++e) {
      const std::size_t ue = static_cast<std::size_t>(e);
      if (topo.degenerate[ue]) {
        ++degenerate;
        continue;
      }
      if (topo.seam[ue]) {
        ++seams;
        continue;
      }
      for (int end : pool.edge_ends[ue])
        if (end >= 0) vertex_id[static_cast<std::size_t>(end)] = 0;
    }
    for (int v = 0; v < nv; ++v) {
      if (vertex_id[static_cast<std::size_t>(v)] == kNone) continue;
      vertex_id[static_cast<std::size_t>(v)] = static_cast<VertexId>(brep.vertices.size());
      Vertex vert;
      vert.point = pool.vertex_point[static_cast<std::size_t>(v)];
      brep.vertices.push_back(std::move(vert));
    }
    for (int e = 0; e < ne; ++e) {
      const std::size_t ue = static_cast<std::size_t>(e);
      if (topo.degenerate[ue] || topo.seam[ue]) continue;
      Curve c;
      c.points = std::move(pool.edge_points[ue]);
      if (c.points.size() < 2) fail(source, "edge " + std::to_string(e + 1) + " has no tessellation");
      c.start = vertex_id[static_cast<std::size_t>(pool.edge_ends[ue][0])];
      c.end = vertex_id[static_cast<std::size_t>(pool.edge_ends[ue][1])];
      if (const std::string* n = input.names.Seek(topo.edges(e + 1)); n != nullptr) c.name = *n;
      brep.curves.push_back(std::move(c));
    }
    brep.points = std::move(pool.points);

    // Step 8: what the kernel saw.
    ImportInfo& info = input.info;
    info.kernel_vertices = nv;
    info.kernel_edges = ne;
    info.kernel_faces = nf;
    info.kernel_solids = static_cast<Index>(solids.size());
    info.seam_edges = seams;
    info.degenerate_edges = degenerate;
    info.seam_only_vertices = nv - brep.num_vertices();
    info.tessellation_deflection = deflection;
    brep.info = std::move(input.info);
  }
}

}  // namespace

BRep shape_to_brep(ShapeInput input, const ImportOptions& options) {
  silence_messages();
  const std::string source = input.info.source;  // a copy: input.info moves into the B-Rep
  BRep brep;
  {
    const SignalGuard guard;
    try {
      catch_signals([&] { build_brep(input, options, source, brep); });
    } catch (const Standard_Failure& e) {
      fail(source, std::string("OpenCASCADE failed: ") + e.GetMessageString());
    }
  }

  // Step 9: adjacency, vertex stars and the closedness checks.
  FinalizeOptions fo;
  fo.source = source;
  // The kernel vouches for its solids: only a (numerically) empty or inside-out one is an error. Real
  // models hold solids far below 1e-9 of the diagonal cubed (gmsh_simple_plane's nose: 2e-10).
  fo.zero_volume_tolerance = 1e-15;
  fo.progress = options.progress;
  finalize_brep(brep, fo);
  report_progress(options.progress, "import", 1.0);
  return brep;
}

}  // namespace hexembed::occt
