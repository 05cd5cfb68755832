#pragma once
/// @file grid.hpp
/// The Cartesian grid (paper section 4): cubic cells of edge `h` over an axis-aligned box in grid
/// space. Every grid entity has an integer id and all adjacency is arithmetic (nothing is stored):
///
///   node  (i,j,k), 0 <= i <= nx         n = i + (nx+1)*(j + (ny+1)*k)
///   edge  3*n + a: from node n along axis a (0 = x, 1 = y, 2 = z)
///   face  3*n + a: at node n's corner, normal along axis a, spanned by the other two axes
///   cell  (i,j,k), 0 <= i < nx          c = i + nx*(j + ny*k)  (its minimum corner is node (i,j,k))
///
/// Grid space is model space after `GridTransform` (a rigid motion, optionally aligning the model's
/// principal axes with the grid axes: the geometry is transformed, never the grid).

#include "hexembed/core/types.hpp"

#include <Eigen/Geometry>

#include <array>
#include <cstdint>
#include <vector>

namespace hexembed {

/// Rigid motion from model space to grid space: x_grid = rotation * x_model + translation.
struct GridTransform {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Vec3 translation = Vec3::Zero();

  [[nodiscard]] Vec3 to_grid(const Vec3& x) const { return rotation * x + translation; }
  [[nodiscard]] Vec3 to_model(const Vec3& x) const { return rotation.transpose() * (x - translation); }
  [[nodiscard]] Vec3 vector_to_grid(const Vec3& v) const { return rotation * v; }
  [[nodiscard]] Vec3 vector_to_model(const Vec3& v) const { return rotation.transpose() * v; }
  [[nodiscard]] bool is_identity() const { return rotation.isIdentity(0.0) && translation.isZero(0.0); }
};

/// A Cartesian grid in grid space. Cheap to copy (a few numbers).
class Grid {
 public:
  Grid() = default;
  /// `origin`: position of node (0,0,0) in grid space; `h` cell edge (grid-space = model units);
  /// `cells`: nx, ny, nz >= 1. Throws InvalidInput for h <= 0 or non-positive dimensions.
  Grid(const Vec3& origin, double h, const std::array<std::int64_t, 3>& cells, GridTransform transform = {});

  [[nodiscard]] const Vec3& origin() const { return origin_; }
  [[nodiscard]] double spacing() const { return h_; }
  [[nodiscard]] const std::array<std::int64_t, 3>& cells() const { return n_; }
  [[nodiscard]] const GridTransform& transform() const { return transform_; }

  [[nodiscard]] GridIndex num_cells() const { return n_[0] * n_[1] * n_[2]; }
  [[nodiscard]] GridIndex num_nodes() const { return (n_[0] + 1) * (n_[1] + 1) * (n_[2] + 1); }

  // --- ids <-> lattice coordinates --------------------------------------------------------------
  [[nodiscard]] GridIndex node_id(std::int64_t i, std::int64_t j, std::int64_t k) const {
    return i + (n_[0] + 1) * (j + (n_[1] + 1) * k);
  }
  [[nodiscard]] GridIndex node_id(const Int3& c) const { return node_id(c[0], c[1], c[2]); }
  [[nodiscard]] Int3 node_coord(GridIndex n) const {
    const std::int64_t nx1 = n_[0] + 1, ny1 = n_[1] + 1;
    return {n % nx1, (n / nx1) % ny1, n / (nx1 * ny1)};
  }
  [[nodiscard]] GridIndex cell_id(std::int64_t i, std::int64_t j, std::int64_t k) const {
    return i + n_[0] * (j + n_[1] * k);
  }
  [[nodiscard]] GridIndex cell_id(const Int3& c) const { return cell_id(c[0], c[1], c[2]); }
  [[nodiscard]] Int3 cell_coord(GridIndex c) const { return {c % n_[0], (c / n_[0]) % n_[1], c / (n_[0] * n_[1])}; }
  [[nodiscard]] bool node_in_range(const Int3& c) const {
    return c[0] >= 0 && c[1] >= 0 && c[2] >= 0 && c[0] <= n_[0] && c[1] <= n_[1] && c[2] <= n_[2];
  }
  [[nodiscard]] bool cell_in_range(const Int3& c) const {
    return c[0] >= 0 && c[1] >= 0 && c[2] >= 0 && c[0] < n_[0] && c[1] < n_[1] && c[2] < n_[2];
  }

  /// Edge from node n along axis a; an edge id exists only when the far node is in range.
  [[nodiscard]] static GridIndex edge_id(GridIndex node, int axis) { return 3 * node + axis; }
  [[nodiscard]] static GridIndex face_id(GridIndex node, int axis) { return 3 * node + axis; }
  [[nodiscard]] static GridIndex base_node(GridIndex edge_or_face) { return edge_or_face / 3; }
  [[nodiscard]] static int axis_of(GridIndex edge_or_face) { return static_cast<int>(edge_or_face % 3); }

  /// The two nodes of an edge (the base node first).
  [[nodiscard]] std::array<GridIndex, 2> edge_nodes(GridIndex e) const;
  /// The four nodes of a face, in cyclic order, counter-clockwise about +axis.
  [[nodiscard]] std::array<GridIndex, 4> face_nodes(GridIndex f) const;
  /// The two cells of a face: [0] on the -axis side, [1] on the +axis side (kNoGrid off the grid).
  [[nodiscard]] std::array<GridIndex, 2> face_cells(GridIndex f) const;
  /// The up-to-four cells around an edge, in cyclic order about +axis (kNoGrid off the grid).
  [[nodiscard]] std::array<GridIndex, 4> edge_cells(GridIndex e) const;
  /// The eight corner nodes of a cell in the VTK/Gmsh hexahedron order (bottom z face
  /// counter-clockwise from the minimum corner, then the top face).
  [[nodiscard]] std::array<GridIndex, 8> cell_nodes(GridIndex c) const;
  /// The six faces of a cell: -x, +x, -y, +y, -z, +z.
  [[nodiscard]] std::array<GridIndex, 6> cell_faces(GridIndex c) const;

  // --- positions (grid space) ---------------------------------------------------------------------
  [[nodiscard]] Vec3 node_position(const Int3& c) const {
    return origin_ + h_ * Vec3(static_cast<double>(c[0]), static_cast<double>(c[1]), static_cast<double>(c[2]));
  }
  [[nodiscard]] Vec3 node_position(GridIndex n) const { return node_position(node_coord(n)); }
  [[nodiscard]] Vec3 cell_center(GridIndex c) const;
  [[nodiscard]] Vec3 edge_midpoint(GridIndex e) const;
  [[nodiscard]] Vec3 face_center(GridIndex f) const;
  /// Lattice coordinate of the node nearest to grid-space point p (clamped into the grid).
  [[nodiscard]] Int3 nearest_node(const Vec3& p) const;
  /// Lattice coordinate of the cell containing grid-space point p (clamped into the grid).
  [[nodiscard]] Int3 containing_cell(const Vec3& p) const;

 private:
  Vec3 origin_ = Vec3::Zero();
  double h_ = 1.0;
  std::array<std::int64_t, 3> n_{1, 1, 1};
  GridTransform transform_;
};

/// How the grid is sized and placed.
struct GridOptions {
  double cell_size = 0.0;      ///< h in model units; 0 = use `cells`
  std::int64_t cells = 0;      ///< cells along the longest side of the (aligned) box; 0 = use cell_size
  double padding_cells = 1.5;  ///< empty cells around the model's box on each side
  bool align = false;          ///< rotate the geometry to its tightest bounding box first
  /// Model points (the B-Rep vertices) the grid planes should pass through: along each axis the
  /// grid is shifted by less than half a cell so that the most of them lie on a grid plane (then
  /// axis-parallel planar faces and their curves fall on grid planes and vertices on nodes).
  /// Empty: the grid is centred on the model's box.
  std::vector<Vec3> plane_points;
  /// Upper limit on the number of cells (absurd resolutions are refused before allocating).
  std::int64_t max_cells = 2'000'000'000;
};

/// Along one axis: the shift in (-h/2, h/2] of grid planes at `base + k h` that puts the most of
/// `coords` within 1e-6 h of a plane; ties go to the smallest shift (0 when no two coordinates
/// agree modulo h and none is already on a plane). Model units.
double plane_snap_shift(std::vector<double> coords, double base, double h);

/// How many of the 3 n coordinates of `points` lie on a grid plane of spacing `h` (model units)
/// when each axis is shifted as `plane_snap_shift` would shift it (points given in the grid's frame).
std::size_t points_on_planes(const std::vector<Vec3>& points, double h);

/// A cell size and how many point coordinates it puts on grid planes.
struct CommensurateSize {
  double cell_size = 0.0;     ///< model units
  std::size_t on_planes = 0;  ///< as counted by `points_on_planes`
};

/// The cell size in [h_min, h_max] (model units) that puts the most coordinates of `points` (the
/// B-Rep vertices, in the grid's frame) on grid planes, ties to the largest; `h_max` unless a smaller
/// size puts strictly more on planes. Candidates are the gaps between consecutive distinct
/// coordinates along each axis divided into whole cells. For blocky models and assemblies a size
/// that divides every gap puts every vertex on a node and every axis-parallel face on a grid plane,
/// where the embedding of section 4 has no ties to break. Never throws; `h_max` for empty input.
CommensurateSize commensurate_cell_size(const std::vector<Vec3>& points, double h_max, double h_min);

/// The grid over `points` (model units) with the transform chosen by `options.align`.
/// `area_normals`: area-weighted triangle normals of the model (used by alignment; may be empty).
/// Throws InvalidInput for no points, non-finite input, neither or both of cell_size/cells, a
/// resolution above max_cells or below one cell; ResourceError is the caller's check (see
/// estimate_grid_bytes).
Grid make_grid(const std::vector<Vec3>& points, const std::vector<Vec3>& area_normals, const GridOptions& options);

/// The rigid transform that maps `points` to a frame whose axes are those of a tight bounding box
/// (principal axes, then refined by rotating about each axis to minimise the box volume);
/// the identity for an already axis-aligned model (it keeps a box's faces on grid planes).
GridTransform aligning_transform(const std::vector<Vec3>& points, const std::vector<Vec3>& area_normals);

/// Bytes the dense per-cell storage of a grid with `cells` cells needs (for the memory check made
/// before anything is allocated).
std::uint64_t estimate_grid_bytes(std::int64_t cells);

}  // namespace hexembed
