// Triangle-mesh import (STL, OBJ, OFF, PLY) into the faceted B-Rep: `import_triangle_mesh` and the
// pipeline `brep_from_triangles` (validate, weld, check closed and manifold, orient, nest shells,
// split by feature angle, finalize). See import.hpp.
#include "hexembed/brep/finalize.hpp"
#include "hexembed/cad/feature_split.hpp"
#include "hexembed/cad/import.hpp"
#include "hexembed/cad/mesh_readers.hpp"
#include "hexembed/cad/surface_crossings.hpp"
#include "hexembed/core/errors.hpp"

#include <algorithm>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numbers>
#include <optional>
#include <string>
#include <utility>

namespace hexembed {

namespace {

constexpr const char* kStage = "import mesh";

[[noreturn]] void fail_with(const std::string& source, const std::string& what) {
  throw InvalidInput(source + ": " + what);
}

std::string point_str(const Vec3& p) {
  char buf[128];
  std::snprintf(buf, sizeof(buf), "(%.9g, %.9g, %.9g)", p.x(), p.y(), p.z());
  return buf;
}

std::uint64_t mix64(std::uint64_t x) {  // splitmix64 finaliser
  x ^= x >> 30;
  x *= 0xbf58476d1ce4e5b9ULL;
  x ^= x >> 27;
  x *= 0x94d049bb133111ebULL;
  x ^= x >> 31;
  return x;
}

using Key3 = std::array<std::uint64_t, 3>;

std::uint64_t hash_key(const Key3& k) { return mix64(k[0] ^ mix64(k[1] ^ mix64(k[2]))); }

/// Open-addressing hash set of item ids whose keys are recomputed by `key_of(id)`. A slot holds the
/// id and 32 bits of the key's hash, so a probe rarely has to fetch the key of another item. The
/// table starts at `expected` items and doubles when 70 % full. Lookups are deterministic; nothing
/// ever iterates the table into an output.
template <class KeyOf>
class IdHashSet {
 public:
  IdHashSet(std::size_t expected, KeyOf key_of) : key_of_(std::move(key_of)) {
    std::size_t cap = 16;
    while (cap < expected + expected / 2) cap *= 2;
    slots_.assign(cap, kEmpty);
    mask_ = cap - 1;
  }
  /// The stored id with key `k`, or kNone.
  [[nodiscard]] Index find(const Key3& k) const {
    const std::uint64_t h = hash_key(k), tag = h >> 32;
    for (std::size_t s = h & mask_;; s = (s + 1) & mask_) {
      const std::uint64_t slot = slots_[s];
      if (slot == kEmpty) return kNone;
      const auto id = static_cast<Index>(slot & 0xffffffffu);
      if ((slot >> 32) == tag && key_of_(id) == k) return id;
    }
  }
  /// The stored id with the key of `id`, or stores `id` and returns it.
  Index find_or_insert(Index id) {
    const Key3 k = key_of_(id);
    const std::uint64_t h = hash_key(k), tag = h >> 32;
    for (std::size_t s = h & mask_;; s = (s + 1) & mask_) {
      const std::uint64_t slot = slots_[s];
      if (slot == kEmpty) {
        slots_[s] = (tag << 32) | static_cast<std::uint32_t>(id);
        if (10 * ++size_ > 7 * slots_.size()) grow();
        return id;
      }
      const auto other = static_cast<Index>(slot & 0xffffffffu);
      if ((slot >> 32) == tag && key_of_(other) == k) return other;
    }
  }

 private:
  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};  // ids are below 2^31: never a valid slot

  void grow() {
    std::vector<std::uint64_t> old(2 * slots_.size(), kEmpty);
    old.swap(slots_);
    mask_ = slots_.size() - 1;
    for (const std::uint64_t slot : old) {
      if (slot == kEmpty) continue;
      std::size_t s = hash_key(key_of_(static_cast<Index>(slot & 0xffffffffu))) & mask_;
      while (slots_[s] != kEmpty) s = (s + 1) & mask_;
      slots_[s] = slot;
    }
  }

  KeyOf key_of_;
  std::vector<std::uint64_t> slots_;
  std::size_t mask_ = 0;
  std::size_t size_ = 0;
};

/// Bits of a coordinate with -0 made +0 (so that exactly equal values have equal keys).
std::uint64_t coord_bits(double v) { return std::bit_cast<std::uint64_t>(v == 0.0 ? 0.0 : v); }

/// Flips the triangles with flip[t] set (swapping corners 1 and 2) and renumbers the mates:
/// half-edge k of a flipped triangle becomes half-edge 2 - k.
void apply_flips(std::vector<Triangle>& tris, std::vector<Index>& mate, const std::vector<char>& flip) {
  const auto nh = static_cast<Index>(mate.size());
  auto map = [&](Index h) { return flip[h / 3] ? 3 * (h / 3) + (2 - h % 3) : h; };
  std::vector<Index> out(mate.size());
  for (Index h = 0; h < nh; ++h) out[map(h)] = map(mate[h]);
  mate = std::move(out);
  for (std::size_t t = 0; t < tris.size(); ++t)
    if (flip[t]) std::swap(tris[t][1], tris[t][2]);
}

/// Generalised winding number of a closed oriented triangle set about q (1 inside, 0 outside), by
/// the solid angles of its triangles (Van Oosterom and Strackee): deterministic, and robust where
/// ray parity would hit edges and vertices.
double winding_number(const std::vector<Vec3>& pts, const std::vector<Triangle>& tris, const std::vector<Index>& which,
                      const Vec3& q) {
  double sum = 0.0;
  for (const Index t : which) {
    const Vec3 a = pts[tris[t][0]] - q, b = pts[tris[t][1]] - q, c = pts[tris[t][2]] - q;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    const double num = a.dot(b.cross(c));
    const double den = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
    sum += 2.0 * std::atan2(num, den);
  }
  return sum / (4.0 * std::numbers::pi);
}

/// The pipeline's input: a reader's output or the caller's arrays.
struct MeshData {
  std::vector<Vec3> points;
  std::vector<Triangle> triangles;
  std::vector<Index> groups;
  std::vector<std::string> group_names;  // per group id (may be empty)
  std::string format;
  std::vector<std::string> warnings;
};

/// Steps 5 to 7 of `mesh_to_brep` on closed, oriented shells: feature edges, surfaces, curves,
/// vertices, the import information, finalize.
BRep shells_to_brep(MeshData& in, std::vector<Vec3> points, const std::vector<Triangle>& tris,
                    const std::vector<Index>& mate, const std::vector<Index>& groups, const std::vector<Index>& shell,
                    const std::vector<Index>& shell_volume_id, Index num_volumes, const std::string& source,
                    const ImportOptions& options) {
  const ProgressFn& progress = options.progress;
  const auto nt = static_cast<Index>(tris.size());
  // ---- 5 and 6. Feature edges, surfaces, curves, vertices. -----------------------------------------
  const FeatureSplit split = split_by_features(points, tris, mate, groups, options.feature_angle_deg);
  if (split.dropped_feature_edges > 0)
    in.warnings.push_back(std::to_string(split.dropped_feature_edges) +
                          " feature edges with the same surface on both sides (creases fading out) made no curve");
  report_progress(progress, kStage, 0.8);

  BRep brep;
  brep.points = std::move(points);
  brep.surfaces.resize(static_cast<std::size_t>(split.num_surfaces));
  for (Index t = 0; t < nt; ++t) brep.surfaces[split.triangle_surface[t]].triangles.push_back(tris[t]);
  std::vector<Index> surface_shell(static_cast<std::size_t>(split.num_surfaces), kNone);
  for (Index t = 0; t < nt; ++t) surface_shell[split.triangle_surface[t]] = shell[t];
  brep.volumes.resize(static_cast<std::size_t>(num_volumes));
  std::vector<Index> name_uses(in.group_names.size(), 0);
  for (Index s = 0; s < split.num_surfaces; ++s) {
    Surface& surf = brep.surfaces[s];
    surf.inner = shell_volume_id[surface_shell[s]];
    surf.outer = kNone;
    const Index g = split.surface_group[s];
    if (g >= 0 && g < static_cast<Index>(in.group_names.size()) && !in.group_names[g].empty()) {
      surf.name = in.group_names[g];
      if (++name_uses[g] > 1) surf.name.append(1, '_').append(std::to_string(name_uses[g]));
    }
    brep.volumes[surf.inner].surfaces.push_back(SurfaceUse{s, false});
  }
  for (const Index p : split.vertex_points) {
    Vertex v;
    v.point = p;
    brep.vertices.push_back(std::move(v));
  }
  for (const FeatureCurve& fc : split.curves) {
    Curve c;
    c.points = fc.points;
    c.start = fc.start;
    c.end = fc.end;
    brep.curves.push_back(std::move(c));
  }

  // ---- 7. Import information, finalize. -------------------------------------------------------------
  brep.info.source = source;
  brep.info.format = in.format;
  brep.info.feature_angle_deg = options.feature_angle_deg;
  brep.info.warnings = std::move(in.warnings);
  FinalizeOptions fin;
  fin.source = source;
  fin.progress = options.progress;
  finalize_brep(brep, fin);
  report_progress(progress, kStage, 1.0);
  return brep;
}

BRep mesh_to_brep(MeshData in, const std::string& source, const ImportOptions& options) {
  const ProgressFn& progress = options.progress;
  auto fail = [&](const std::string& what) { fail_with(source, what); };
  report_progress(progress, kStage, 0.0);

  // ---- 1. Validate: options, finite coordinates, indices in range, enough triangles. -------------
  if (!std::isfinite(options.feature_angle_deg) || options.feature_angle_deg < 0.0 || options.feature_angle_deg > 180.0)
    fail("the feature angle must be between 0 and 180 degrees");
  if (!std::isfinite(options.weld_tolerance) || options.weld_tolerance < 0.0)
    fail("the weld tolerance must be a non-negative number");
  const auto np_in = static_cast<Index>(in.points.size());
  const auto nt_in = static_cast<Index>(in.triangles.size());
  if (!in.groups.empty() && static_cast<Index>(in.groups.size()) != nt_in)
    fail("the groups must be one per triangle (" + std::to_string(in.groups.size()) + " for " +
         std::to_string(nt_in) + " triangles)");
  for (Index p = 0; p < np_in; ++p)
    if (!in.points[p].allFinite()) fail("vertex " + std::to_string(p) + " has a non-finite coordinate");
  for (Index t = 0; t < nt_in; ++t)
    for (const Index i : in.triangles[t])
      if (i < 0 || i >= np_in)
        fail("triangle " + std::to_string(t) + " references vertex " + std::to_string(i) + " (there are " +
             std::to_string(np_in) + ")");
  if (nt_in < 4) fail(std::to_string(nt_in) + " triangles: a closed mesh needs at least 4");

  // ---- 2. Weld, then drop degenerate and duplicate triangles. --------------------------------------
  // 2a. The used points and their box.
  std::vector<char> used(static_cast<std::size_t>(np_in), 0);
  for (const Triangle& t : in.triangles)
    for (const Index i : t) used[i] = 1;
  Box3 box;
  Index n_used = 0;
  for (Index p = 0; p < np_in; ++p)
    if (used[p]) {
      box.extend(in.points[p]);
      ++n_used;
    }
  const double diag = box.size().norm();
  const double tol = options.weld_tolerance * diag;
  // 2b. Exact duplicates: the first point in file order with the same coordinates represents them
  //     (cheap, and an STL file repeats each point about six times).
  std::vector<Index> rep(static_cast<std::size_t>(np_in), kNone);
  Index n_exact = 0;
  {
    auto key_of = [&](Index p) {
      const Vec3& q = in.points[p];
      return Key3{coord_bits(q.x()), coord_bits(q.y()), coord_bits(q.z())};
    };
    // Sized for an STL soup (each point about six times); it grows for indexed formats.
    IdHashSet<decltype(key_of)> set(static_cast<std::size_t>(n_used) / 5, key_of);
    for (Index p = 0; p < np_in; ++p)
      if (used[p]) {
        rep[p] = set.find_or_insert(p);
        n_exact += rep[p] == p ? 1 : 0;
      }
  }
  // 2c. Then points within `tol` (skipped when tol is below double resolution): cells of 64 tol
  //     hashed; a point joins the smallest-id representative within tol among the points before it
  //     (file order), looking into a neighbour cell only when it is within tol of that side.
  if (tol > 0.0 && diag / (64.0 * tol) < 1e15) {
    const double h = 64.0 * tol;
    auto cell_of = [&](const Vec3& q) {
      Key3 k;
      for (int a = 0; a < 3; ++a) k[a] = static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor((q[a] - box.lo[a]) / h)));
      return k;
    };
    auto key_of = [&](Index p) { return cell_of(in.points[p]); };
    IdHashSet<decltype(key_of)> cells(static_cast<std::size_t>(n_exact), key_of);
    std::vector<Index> next(static_cast<std::size_t>(np_in), kNone);  // chain of representatives per cell
    for (Index p = 0; p < np_in; ++p) {
      if (!used[p] || rep[p] != p) continue;
      const Vec3& q = in.points[p];
      const Key3 c = cell_of(q);
      int lo[3], hi[3];
      for (int a = 0; a < 3; ++a) {
        const double f = (q[a] - box.lo[a]) / h - std::floor((q[a] - box.lo[a]) / h);
        lo[a] = f * h <= tol ? -1 : 0;
        hi[a] = (1.0 - f) * h <= tol ? 1 : 0;
      }
      const Index own = cells.find(c);
      Index best = kNone;
      for (int dz = lo[2]; dz <= hi[2]; ++dz)
        for (int dy = lo[1]; dy <= hi[1]; ++dy)
          for (int dx = lo[0]; dx <= hi[0]; ++dx) {
            const Key3 k = {c[0] + static_cast<std::uint64_t>(dx), c[1] + static_cast<std::uint64_t>(dy),
                            c[2] + static_cast<std::uint64_t>(dz)};
            for (Index r = (dx | dy | dz) == 0 ? own : cells.find(k); r != kNone; r = next[r])
              if ((in.points[r] - q).norm() <= tol && (best == kNone || r < best)) best = r;
          }
      if (best != kNone) {
        rep[p] = best;  // best < p is its own representative
        continue;
      }
      if (own == kNone) {
        cells.find_or_insert(p);
      } else {
        next[p] = next[own];
        next[own] = p;
      }
    }
    for (Index p = 0; p < np_in; ++p)
      if (used[p]) rep[p] = rep[rep[p]];  // rep[p] <= p: already final
  }
  // 2d. The welded pool: representatives in file order.
  std::vector<Index> new_id(static_cast<std::size_t>(np_in), kNone);
  std::vector<Vec3> points;
  for (Index p = 0; p < np_in; ++p)
    if (used[p] && rep[p] == p) {
      new_id[p] = static_cast<Index>(points.size());
      points.push_back(in.points[p]);
    }
  const auto np = static_cast<Index>(points.size());
  if (n_used > np && in.format != "STL")  // an STL file always repeats its points: nothing to report
    in.warnings.push_back(std::to_string(n_used - np) + " duplicate points welded");
  // 2e. Triangles over the pool; repeated corners (degenerate) dropped.
  std::vector<Triangle> tris;
  std::vector<Index> groups;
  tris.reserve(in.triangles.size());
  Index degenerate = 0;
  for (Index t = 0; t < nt_in; ++t) {
    Triangle tri;
    for (int k = 0; k < 3; ++k) tri[k] = new_id[rep[in.triangles[t][k]]];  // reps are their own reps
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2]) {
      ++degenerate;
      continue;
    }
    tris.push_back(tri);
    if (!in.groups.empty()) groups.push_back(in.groups[t]);
  }
  if (degenerate > 0)
    in.warnings.push_back(std::to_string(degenerate) + " degenerate triangles (two corners welded) dropped");
  // 2f. Repeated corner sets (either orientation): the first one kept. A repeated triangle puts its
  //     edges on three or more triangles unless the pair is a shell of its own (then it has zero
  //     volume), so the search runs only when the edge pairing of step 3 finds such edges.
  HalfEdgePairing pairing = pair_half_edges(tris, np);
  if (pairing.nonmanifold_edges > 0) {
    std::vector<Triangle> sorted_tris(tris);
    for (Triangle& t : sorted_tris) std::sort(t.begin(), t.end());
    auto key_of = [&](Index t) {
      const Triangle& s = sorted_tris[t];
      return Key3{static_cast<std::uint64_t>(s[0]), static_cast<std::uint64_t>(s[1]), static_cast<std::uint64_t>(s[2])};
    };
    IdHashSet<decltype(key_of)> seen(tris.size(), key_of);
    std::size_t kept = 0;
    for (std::size_t t = 0; t < tris.size(); ++t) {
      if (seen.find_or_insert(static_cast<Index>(t)) != static_cast<Index>(t)) continue;
      tris[kept] = tris[t];
      if (!groups.empty()) groups[kept] = groups[t];
      ++kept;
    }
    if (kept < tris.size()) {
      in.warnings.push_back(std::to_string(tris.size() - kept) + " duplicate triangles dropped");
      tris.resize(kept);
      if (!groups.empty()) groups.resize(kept);
      pairing = pair_half_edges(tris, np);
    }
  }
  const auto nt = static_cast<Index>(tris.size());
  if (nt < 4)
    fail("only " + std::to_string(nt) + " triangles remain after welding: a closed mesh needs at least 4");
  // 2g. The self-intersection check of the welded triangles starts on another core; step 4d takes
  //     its result (flips of step 4 reorder no triangle, so its indices stay valid).
  std::optional<CrossingCheckTask> crossings;
  if (options.self_intersections != SelfIntersectionPolicy::Skip) crossings.emplace(points, tris, 0.0);
  report_progress(progress, kStage, 0.3);

  // ---- 3. Manifold and closed: every edge on exactly two triangles, one fan per point. -------------
  auto mid = [&](const std::array<Index, 2>& e) { return point_str(0.5 * (points[e[0]] + points[e[1]])); };
  if (pairing.nonmanifold_edges > 0)
    fail("non-manifold mesh: " + std::to_string(pairing.nonmanifold_edges) +
         " edges are on three or more triangles, the first at " + mid(pairing.first_nonmanifold));
  if (pairing.open_edges > 0)
    fail("open mesh: " + std::to_string(pairing.open_edges) + " edges are on one triangle only, the first at " +
         mid(pairing.first_open));
  std::vector<Index> mate = std::move(pairing.mate);
  if (const std::vector<Index> pinched = nonmanifold_points(tris, mate, np); !pinched.empty())
    fail("non-manifold mesh: " + std::to_string(pinched.size()) +
         " vertices join separate fans of triangles (shells or sheets touching at a point), the first at " +
         point_str(points[pinched.front()]));
  report_progress(progress, kStage, 0.4);

  // ---- 4. Orientation per shell, outward; nested shells are cavities; volumes. ---------------------
  // 4a. Shells by BFS over the mates, flipping neighbours so that shared edges run opposite ways.
  std::vector<Index> shell(static_cast<std::size_t>(nt), kNone);
  std::vector<char> flip(static_cast<std::size_t>(nt), 0);
  Index num_shells = 0;
  {
    std::vector<Index> queue;
    for (Index seed = 0; seed < nt; ++seed) {
      if (shell[seed] != kNone) continue;
      const Index s = num_shells++;
      shell[seed] = s;
      queue.assign(1, seed);
      for (std::size_t qi = 0; qi < queue.size(); ++qi) {
        const Index t = queue[qi];
        for (Index k = 0; k < 3; ++k) {
          const Index h = 3 * t + k, m = mate[h], u = m / 3;
          const bool same_way = tris[t][k] == tris[u][m % 3];
          const char want = static_cast<char>(flip[t] ^ (same_way ? 1 : 0));
          if (shell[u] == kNone) {
            shell[u] = s;
            flip[u] = want;
            queue.push_back(u);
          } else if (flip[u] != want) {
            fail("non-orientable shell (like a Klein bottle) near " + point_str(points[tris[t][k]]));
          }
        }
      }
    }
  }
  apply_flips(tris, mate, flip);
  // 4b. Triangles per shell, signed volumes (about each shell's box centre), boxes.
  std::vector<std::vector<Index>> shell_tris(static_cast<std::size_t>(num_shells));
  for (Index t = 0; t < nt; ++t) shell_tris[shell[t]].push_back(t);
  std::vector<Box3> shell_box(static_cast<std::size_t>(num_shells));
  std::vector<double> shell_volume(static_cast<std::size_t>(num_shells), 0.0);
  for (Index s = 0; s < num_shells; ++s) {
    for (const Index t : shell_tris[s])
      for (const Index i : tris[t]) shell_box[s].extend(points[i]);
    const Vec3 c = 0.5 * (shell_box[s].lo + shell_box[s].hi);
    double v = 0.0;
    for (const Index t : shell_tris[s])
      v += (points[tris[t][0]] - c).dot((points[tris[t][1]] - c).cross(points[tris[t][2]] - c));
    v /= 6.0;
    const double d = shell_box[s].size().norm();
    if (!(std::fabs(v) > 1e-9 * d * d * d))
      fail("zero volume: shell " + std::to_string(s) + " (" + std::to_string(shell_tris[s].size()) +
           " triangles, near " + point_str(shell_box[s].lo) + ") encloses no volume (a flat or folded mesh)");
    shell_volume[s] = std::fabs(v);
    if (v < 0.0)
      for (const Index t : shell_tris[s]) flip[t] = 1;
    else
      for (const Index t : shell_tris[s]) flip[t] = 0;
  }
  apply_flips(tris, mate, flip);
  // 4c. Nesting: shell j is inside shell i when i's box holds j's and the winding number of i at a
  //     point of j is 1. Depth = number of shells around; odd depth = a cavity of the innermost one.
  std::vector<Index> depth(static_cast<std::size_t>(num_shells), 0), parent(static_cast<std::size_t>(num_shells), kNone);
  if (num_shells > 1) {
    std::vector<std::vector<Index>> inside_of(static_cast<std::size_t>(num_shells));
    for (Index j = 0; j < num_shells; ++j) {
      const Vec3& q = points[tris[shell_tris[j].front()][0]];
      for (Index i = 0; i < num_shells; ++i) {
        if (i == j) continue;
        const Box3 &bi = shell_box[i], &bj = shell_box[j];
        if ((bj.lo.array() < bi.lo.array()).any() || (bj.hi.array() > bi.hi.array()).any()) continue;
        if (winding_number(points, tris, shell_tris[i], q) > 0.5) inside_of[j].push_back(i);
      }
      depth[j] = static_cast<Index>(inside_of[j].size());
    }
    for (Index j = 0; j < num_shells; ++j)
      for (const Index i : inside_of[j])
        if (depth[i] == depth[j] - 1) parent[j] = i;
  }
  std::vector<Index> shell_volume_id(static_cast<std::size_t>(num_shells), kNone);
  Index num_volumes = 0;
  for (Index s = 0; s < num_shells; ++s)
    if (depth[s] % 2 == 0) shell_volume_id[s] = num_volumes++;
  for (Index s = 0; s < num_shells; ++s) {
    const bool cavity = depth[s] % 2 == 1;
    if (cavity) {
      if (parent[s] == kNone) fail("shell " + std::to_string(s) + ": inconsistent nesting of shells");
      shell_volume_id[s] = shell_volume_id[parent[s]];
    }
    for (const Index t : shell_tris[s]) flip[t] = cavity ? 1 : 0;
  }
  apply_flips(tris, mate, flip);
  report_progress(progress, kStage, 0.6);

  // ---- 4d. Surfaces crossing each other (overlapping shells, a folded or self-crossing shell): the
  //      check started after step 2 ends here. A crossing is the root cause of anything steps 5 to 7
  //      may find, so it is reported first.
  auto shell_label = [&](Index t) { return "shell " + std::to_string(shell[t]); };
  BRep brep;
  try {
    brep = shells_to_brep(in, std::move(points), tris, mate, groups, shell, shell_volume_id, num_volumes, source,
                          options);
  } catch (const Cancelled&) {
    throw;
  } catch (const std::exception&) {
    if (crossings) crossings->finish(shell_label, "mesh", source, options, brep.info);
    throw;
  }
  if (crossings) crossings->finish(shell_label, "mesh", source, options, brep.info);
  return brep;
}

}  // namespace

BRep brep_from_triangles(std::vector<Vec3> points, std::vector<Triangle> triangles, std::vector<Index> groups,
                         const std::string& source, const ImportOptions& options) {
  MeshData in;
  in.points = std::move(points);
  in.triangles = std::move(triangles);
  in.groups = std::move(groups);
  return mesh_to_brep(std::move(in), source, options);
}

BRep import_triangle_mesh(const std::filesystem::path& path, const ImportOptions& options) {
  const std::string name = path.string();
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  RawMesh (*reader)(std::string_view, const std::string&) = nullptr;
  if (ext == ".stl") reader = &read_stl;
  if (ext == ".obj") reader = &read_obj;
  if (ext == ".off") reader = &read_off;
  if (ext == ".ply") reader = &read_ply;
  if (!reader) throw InvalidInput(name + ": unknown triangle-mesh format '" + ext + "' (known: .stl, .obj, .off, .ply)");
  report_progress(options.progress, kStage, 0.0);
  const std::string bytes = read_file_bytes(path);
  if (bytes.empty()) throw InvalidInput(name + ": the file is empty");
  RawMesh raw = reader(bytes, name);
  MeshData in;
  in.points = std::move(raw.points);
  in.triangles = std::move(raw.triangles);
  in.groups = std::move(raw.groups);
  in.group_names = std::move(raw.group_names);
  in.format = raw.format;
  in.warnings = std::move(raw.warnings);
  return mesh_to_brep(std::move(in), name, options);
}

}  // namespace hexembed
