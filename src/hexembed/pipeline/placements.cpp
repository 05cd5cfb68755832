#include "hexembed/pipeline/placements.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <optional>

namespace hexembed {

namespace {

constexpr std::array<std::string_view, 4> kPlacementNames = {
    "through the vertices", "centred on the box", "a quarter cell off the vertices", "through the box's centre"};

/// Points actually used by the B-Rep's triangles.
std::vector<Vec3> used_points(const BRep& brep) {
  std::vector<char> used(brep.points.size(), 0);
  for (const Surface& s : brep.surfaces)
    for (const Triangle& t : s.triangles)
      for (Index p : t) used[static_cast<std::size_t>(p)] = 1;
  std::vector<Vec3> out;
  for (std::size_t i = 0; i < used.size(); ++i)
    if (used[i]) out.push_back(brep.points[i]);
  return out;
}

/// Area-weighted triangle normals of every surface.
std::vector<Vec3> area_normals(const BRep& brep) {
  std::vector<Vec3> out;
  for (const Surface& s : brep.surfaces) {
    for (const Triangle& t : s.triangles) {
      const Vec3& a = brep.points[t[0]];
      out.push_back(0.5 * (brep.points[t[1]] - a).cross(brep.points[t[2]] - a));
    }
  }
  return out;
}

/// The centre of the box of the B-Rep's point pool.
Vec3 box_centre(const BRep& brep) {
  Vec3 lo = brep.points.front(), hi = brep.points.front();
  for (const Vec3& p : brep.points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  return 0.5 * (lo + hi);
}

/// The state of `choose_placement`: the valid base meshes not completed yet (in placement order),
/// the best failure so far and the attempt chosen.
class PlacementScan {
 public:
  PlacementScan(MeshRun& run, bool compare_geometry) : run_(run), compare_geometry_(compare_geometry) {}

  /// Takes one placement's base mesh (`last`: no placement follows); true when the scan stops:
  /// a mesh was chosen, or the embedding is hopeless on every placement.
  bool take(PlacementAttempt at, bool last) {
    const bool hopeless = at.hopeless();
    const bool clean = at.ok && (at.off_geometry() == 0 || !compare_geometry_);
    if (!last && !hopeless && !clean) note_next(at);
    if (at.ok)
      valid_.push_back(std::move(at));
    else
      keep_failure(std::move(at));
    if (hopeless) return true;
    if (!clean && !last) return false;
    return complete_valid(last);
  }

  /// The attempt chosen, else the best failure.
  PlacementAttempt result() && { return chosen_ ? std::move(*chosen_) : std::move(*best_failure_); }

 private:
  /// The note that placement `at` is given up for the next one.
  void note_next(const PlacementAttempt& at) {
    const std::string_view here = placement_name(at.placement), next = placement_name(at.placement + 1);
    run_.note(MeshNote::Kind::Placement,
              at.ok ? fmt::format("on the grid {} {} entities lie off their geometry (far from it or overhanging a "
                                  "half-turn arc or surface); trying the grid {}",
                                  here, at.off_geometry(), next)
                    : fmt::format("the grid {} did not give a valid mesh; trying the grid {}", here, next),
              at.placement);
  }

  void keep_failure(PlacementAttempt&& at) {
    if (!best_failure_ || better_attempt(at, *best_failure_)) best_failure_ = std::move(at);
  }

  /// The valid base meshes so far, fewest off their geometry first: completed (final stage) until
  /// one has no inverted hex, which is chosen. True when one was.
  bool complete_valid(bool last) {
    if (compare_geometry_)
      std::stable_sort(valid_.begin(), valid_.end(), [](const PlacementAttempt& x, const PlacementAttempt& y) {
        return x.off_geometry() < y.off_geometry();
      });
    for (PlacementAttempt& v : valid_) {
      if (run_.options().stage == MeshStage::Final && v.embedding.ok() && v.verify.ok()) complete_attempt(run_, v);
      if (v.ok) {
        chosen_ = std::move(v);
        break;
      }
      if (!last)
        run_.note(MeshNote::Kind::Placement, "hexes stayed inverted after completion on that grid; trying another",
                  v.placement);
      keep_failure(std::move(v));
    }
    valid_.clear();
    return chosen_.has_value();
  }

  MeshRun& run_;
  bool compare_geometry_;
  std::vector<PlacementAttempt> valid_;
  std::optional<PlacementAttempt> best_failure_;
  std::optional<PlacementAttempt> chosen_;
};

}  // namespace

GridInput grid_input(const BRep& brep) { return {used_points(brep), area_normals(brep)}; }

std::string_view placement_name(int placement) {
  return placement >= 0 && placement < static_cast<int>(kPlacementNames.size())
             ? kPlacementNames[static_cast<std::size_t>(placement)]
             : "?";
}

int placement_count(const GridOptions& first, MeshMethod method) {
  return !first.plane_points.empty() && method == MeshMethod::Embed ? static_cast<int>(kPlacementNames.size()) : 1;
}

std::vector<GridOptions> grid_placements(const BRep& brep, const GridOptions& first, const Grid& first_grid,
                                         MeshMethod method) {
  std::vector<GridOptions> out{first};
  if (placement_count(first, method) == 1) return out;
  GridOptions centred = first;
  centred.plane_points.clear();
  out.push_back(centred);
  GridOptions quarter = first;
  const Vec3 shift = first_grid.transform().vector_to_model(Vec3::Constant(0.25 * first_grid.spacing()));
  for (Vec3& p : quarter.plane_points) p += shift;
  out.push_back(quarter);
  GridOptions through_centre = first;
  const Vec3 c = box_centre(brep);
  through_centre.plane_points = {c, c};
  out.push_back(through_centre);
  return out;
}

PlacementAttempt choose_placement(MeshRun& run, const GridInput& input, const std::vector<GridOptions>& placements,
                                  const Grid& first_grid, bool compare_geometry) {
  PlacementScan scan(run, compare_geometry);
  const int forced = run.options().placement, count = static_cast<int>(placements.size());
  for (int pi = 0; pi < count; ++pi) {
    if (forced >= 0 && pi != forced) continue;
    const bool last = pi + 1 == count || forced >= 0;
    const GridOptions& go = placements[static_cast<std::size_t>(pi)];
    const Grid grid = pi == 0 ? first_grid : make_grid(input.points, input.normals, go);
    if (scan.take(run_base(run, pi, grid, go.plane_points.empty()), last)) break;
  }
  return std::move(scan).result();
}

}  // namespace hexembed
