#include "hexembed/brep/measure.hpp"

#include "hexembed/brep/finalize.hpp"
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

/// The point at half the arc length of a curve.
Vec3 curve_midpoint(const BRep& brep, CurveId c, double length) {
  const auto& p = brep.curves[c].points;
  double run = 0.0;
  for (std::size_t i = 0; i + 1 < p.size(); ++i) {
    const Vec3 &a = brep.points[p[i]], &b = brep.points[p[i + 1]];
    const double seg = (b - a).norm();
    if (run + seg >= 0.5 * length && seg > 0.0) return a + (0.5 * length - run) / seg * (b - a);
    run += seg;
  }
  return brep.points[p.front()];
}

/// Per surface, the sorted surfaces sharing a curve with it (its curve neighbourhood).
std::vector<std::vector<SurfaceId>> surface_neighbours(const BRep& brep) {
  std::vector<std::vector<SurfaceId>> nb(brep.surfaces.size());
  for (const Curve& c : brep.curves) {
    for (SurfaceId s : c.surfaces) {
      for (SurfaceId t : c.surfaces) {
        if (s != t) nb[s].push_back(t);
      }
    }
  }
  for (auto& v : nb) {
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
  }
  return nb;
}

/// Thin walls and narrow gaps: from each triangle centroid, a ray into each volume side (thin
/// wall: -n into `inner`, +n into `outer`) and into the outside (narrow gap: +n when `outer` is
/// kNone). The first crossing beyond the triangle counts if it lies on a surface that is not the
/// source's curve neighbour (a neighbour is reached across a corner, not across the material).
std::vector<FeatureSize> ray_features(const BRep& brep, const BRepQuery& query, double diag) {
  const auto nb = surface_neighbours(brep);
  const double t_min = 1e-9 * diag;
  FeatureSize none;
  none.size = std::numeric_limits<double>::infinity();
  // Triangles are numbered globally (surface by surface) and cut into fixed chunks; each chunk
  // keeps its best candidate and the chunks are reduced in order.
  std::vector<std::size_t> offset(brep.surfaces.size() + 1, 0);
  for (std::size_t s = 0; s < brep.surfaces.size(); ++s) offset[s + 1] = offset[s] + brep.surfaces[s].triangles.size();
  constexpr std::size_t kChunk = 4096;
  const std::size_t chunks = (offset.back() + kChunk - 1) / kChunk;
  // Per chunk, the best candidate of each surface it touches (a chunk spans few surfaces).
  std::vector<std::map<SurfaceId, FeatureSize>> per_chunk(chunks);
  tbb::parallel_for(std::size_t{0}, chunks, [&](std::size_t ci) {
    std::map<SurfaceId, FeatureSize> local;
    const std::size_t end = std::min(offset.back(), (ci + 1) * kChunk);
    std::size_t si =
        static_cast<std::size_t>(std::upper_bound(offset.begin(), offset.end(), ci * kChunk) - offset.begin()) - 1;
    for (std::size_t g = ci * kChunk; g < end; ++g) {
      while (g >= offset[si + 1]) ++si;
      const auto s = static_cast<SurfaceId>(si);
      const Surface& surf = brep.surfaces[si];
      const Triangle& tri = surf.triangles[g - offset[si]];
      const Vec3 &a = brep.points[tri[0]], &b = brep.points[tri[1]], &c = brep.points[tri[2]];
      Vec3 n = (b - a).cross(c - a);
      const double len = n.norm();
      if (!(len > 0.0)) continue;
      n /= len;
      const Vec3 centroid = (a + b + c) / 3.0;
      for (int side = 0; side < 2; ++side) {
        // side 0: -n enters `inner`; side 1: +n enters `outer` (or the outside: a gap).
        const double sign = side == 0 ? -1.0 : 1.0;
        const VolumeId entered = side == 0 ? surf.inner : surf.outer;
        if (side == 0 && surf.inner == kNone) continue;
        RayHit hit;
        if (!query.first_hit(centroid, sign * n, t_min, hit)) continue;
        const auto& neighbours = nb[si];
        if (hit.surface != s && std::binary_search(neighbours.begin(), neighbours.end(), hit.surface)) continue;
        FeatureSize f;
        f.size = hit.t;  // n is unit
        f.where = centroid + (0.5 * hit.t * sign) * n;
        f.a = {Dim::Surface, s};
        f.b = {Dim::Surface, hit.surface};
        f.kind = entered == kNone ? "narrow gap" : "thin wall";
        auto [it, fresh] = local.try_emplace(s, f);
        if (!fresh && smaller_feature(f, it->second)) it->second = f;
      }
    }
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
  // Narrow surfaces: the width w of the rectangle with the surface's area A and perimeter P
  // (A = wL, P = 2(w + L)): exact for rectangles and strips, a quarter of the perimeter for round
  // shapes (no real solution). A surface without boundary has no width.
  for (SurfaceId s = 0; s < brep.num_surfaces(); ++s) {
    const auto& tris = brep.surfaces[static_cast<std::size_t>(s)].triangles;
    std::map<std::pair<Index, Index>, int> uses;
    for (const Triangle& t : tris)
      for (int k = 0; k < 3; ++k) ++uses[{std::min(t[k], t[(k + 1) % 3]), std::max(t[k], t[(k + 1) % 3])}];
    double perimeter = 0.0;
    Index rim_point = kNone;
    for (const auto& [e, n] : uses) {
      if (n != 1) continue;
      perimeter +=
          (brep.points[static_cast<std::size_t>(e.first)] - brep.points[static_cast<std::size_t>(e.second)]).norm();
      rim_point = e.first;
    }
    if (!(perimeter > 0)) continue;
    FeatureSize f;
    const double half = 0.5 * perimeter, area = surface_area(brep, s);
    const double disc = half * half - 4.0 * area;
    f.size = disc > 0 ? 0.5 * (half - std::sqrt(disc)) : 0.25 * perimeter;
    f.where = brep.points[static_cast<std::size_t>(rim_point)];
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
