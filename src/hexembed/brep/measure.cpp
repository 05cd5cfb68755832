#include "hexembed/brep/measure.hpp"

#include "hexembed/brep/finalize.hpp"
#include "hexembed/brep/probes.hpp"
#include "hexembed/brep/query.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <tuple>
#include <vector>

namespace hexembed {

namespace {

/// Thin walls and narrow gaps (`FeatureRays`): per surface, the shortest of its rays.
std::vector<FeatureSize> ray_features(const BRep& brep, const BRepQuery& query, double diag) {
  const FeatureRays rays(brep, query, diag);
  FeatureSize none;
  none.size = std::numeric_limits<double>::infinity();
  // Per chunk, the best candidate of each surface it touches (a chunk spans few surfaces); the
  // chunks are reduced in order.
  std::vector<std::map<SurfaceId, FeatureSize>> per_chunk(rays.chunks());
  tbb::parallel_for(std::size_t{0}, rays.chunks(), [&](std::size_t ci) {
    std::map<SurfaceId, FeatureSize> local;
    rays.shoot(ci, [&](const FeatureRay& r) {
      FeatureSize f;
      f.size = r.length;
      f.where = r.midpoint();
      f.a = {Dim::Surface, r.from};
      f.b = {Dim::Surface, r.hit};
      f.kind = r.gap ? "narrow gap" : "thin wall";
      auto [it, fresh] = local.try_emplace(r.from, f);
      if (!fresh && smaller_feature(f, it->second)) it->second = f;
    });
    per_chunk[ci] = std::move(local);
  });
  std::vector<FeatureSize> best(brep.surfaces.size(), none);
  for (const auto& chunk : per_chunk)
    for (const auto& [s, f] : chunk)
      if (smaller_feature(f, best[static_cast<std::size_t>(s)])) best[static_cast<std::size_t>(s)] = f;
  return best;
}

}  // namespace

bool smaller_feature(const FeatureSize& x, const FeatureSize& y) {
  if (x.size != y.size) return x.size < y.size;
  return std::tuple(static_cast<int>(x.a.dim), x.a.id, static_cast<int>(x.b.dim), x.b.id) <
         std::tuple(static_cast<int>(y.a.dim), y.a.id, static_cast<int>(y.b.dim), y.b.id);
}

std::vector<FeatureSize> features_below(const BRepStats& stats, double size) {
  std::vector<FeatureSize> out;
  for (const FeatureSize& f : stats.features) {
    if (!(f.size < size)) break;  // sorted
    out.push_back(f);
  }
  return out;
}

double feature_of(const BRep& brep, const BRepStats& stats, EntityRef entity) {
  // Step 1: the curves and surfaces whose features count for the entity.
  std::vector<EntityRef> parts;
  if (entity.dim == Dim::Vertex && entity.id >= 0 && entity.id < brep.num_vertices()) {
    for (CurveId c : brep.vertices[static_cast<std::size_t>(entity.id)].curves) {
      parts.push_back({Dim::Curve, c});
      for (SurfaceId s : brep.curves[static_cast<std::size_t>(c)].surfaces) parts.push_back({Dim::Surface, s});
    }
  } else if (entity.dim == Dim::Volume && entity.id >= 0 && entity.id < brep.num_volumes()) {
    for (const SurfaceUse& u : brep.volumes[static_cast<std::size_t>(entity.id)].surfaces)
      parts.push_back({Dim::Surface, u.surface});
  } else {
    parts.push_back(entity);
  }
  // Step 2: the smallest of their features.
  double best = std::numeric_limits<double>::infinity();
  for (const FeatureSize& f : stats.features)
    if (std::find(parts.begin(), parts.end(), f.a) != parts.end()) best = std::min(best, f.size);
  return best;
}

Index vertex_valence(const BRep& brep, VertexId v) {
  Index n = 0;
  for (CurveId c : brep.vertices[v].curves) {
    n += (brep.curves[c].start == v ? 1 : 0) + (brep.curves[c].end == v ? 1 : 0);
  }
  return n;
}

BRepStats measure_brep(const BRep& brep, const BRepQuery& query) {
  BRepStats st;
  st.box = bounding_box(brep);
  st.diagonal = st.box.size().norm();
  for (VertexId v = 0; v < brep.num_vertices(); ++v) {
    const Index val = vertex_valence(brep, v);
    if (val > st.max_vertex_valence) {
      st.max_vertex_valence = val;
      st.max_valence_vertex = v;
    }
  }
  for (VolumeId v = 0; v < brep.num_volumes(); ++v) st.total_volume += enclosed_volume(brep, v);
  for (const Surface& s : brep.surfaces) st.triangles += static_cast<Index>(s.triangles.size());

  // Features per entity: each curve's length; each surface's narrow width, thinnest wall or
  // narrowest gap (the smallest of them). The smallest of all is the model's smallest feature.
  FeatureSize best;
  best.size = std::numeric_limits<double>::infinity();
  std::vector<FeatureSize> per_surface(brep.surfaces.size(), best);
  for (CurveId c = 0; c < brep.num_curves(); ++c) {
    FeatureSize f;
    f.size = curve_length(brep, c);
    f.where = curve_midpoint(brep, c, f.size);
    f.a = {Dim::Curve, c};
    f.kind = "short curve";
    if (std::isfinite(f.size)) st.features.push_back(f);
    if (smaller_feature(f, best)) best = f;
  }
  // Narrow surfaces: the width of the rectangle with the surface's area and perimeter
  // (`rectangle_width`). A surface without boundary has no width.
  for (SurfaceId s = 0; s < brep.num_surfaces(); ++s) {
    const SurfaceAdjacency adj = surface_adjacency(brep, s);
    if (!(adj.perimeter > 0)) continue;
    FeatureSize f;
    f.size = rectangle_width(surface_area(brep, s), adj.perimeter);
    f.where = brep.points[static_cast<std::size_t>(edge_key_lo(adj.rim.back().first))];
    f.a = {Dim::Surface, s};
    f.kind = "narrow surface";
    per_surface[static_cast<std::size_t>(s)] = f;
    if (smaller_feature(f, best)) best = f;
  }
  const std::vector<FeatureSize> rays = ray_features(brep, query, st.diagonal);
  for (std::size_t s = 0; s < rays.size(); ++s) {
    if (smaller_feature(rays[s], per_surface[s])) per_surface[s] = rays[s];
    if (smaller_feature(rays[s], best)) best = rays[s];
  }
  for (const FeatureSize& f : per_surface)
    if (std::isfinite(f.size)) st.features.push_back(f);
  std::sort(st.features.begin(), st.features.end(), smaller_feature);
  if (std::isfinite(best.size)) st.smallest_feature = best;
  return st;
}

}  // namespace hexembed
