#pragma once
/// @file embedding.hpp
/// Ownership of grid entities by B-Rep entities (paper section 4: the collision-free mapping
/// E_{G->M} = {M_i^r -> G_i^r}). Cells are stored densely (a volume id per cell); nodes, edges and
/// faces sparsely, since only those near the boundary are ever owned by a vertex, curve or surface.
///
/// Collision-free: each grid entity is owned by at most one B-Rep entity of its own dimension
/// (nodes by vertices, edges by curves, faces by surfaces, cells by volumes). A node on a curve edge
/// that no vertex owns is implicitly the curve's; the mesh stage derives that.

#include "hexembed/brep/brep.hpp"
#include "hexembed/grid/base_grid.hpp"

#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

namespace hexembed {

/// Cell label for a cell that a stage has decided is in no volume (outside the model): unlike
/// kNone (undecided), later stages must not put it into a volume.
inline constexpr VolumeId kExcluded = -2;

/// Ownership of a grid's entities. Memory: 4 bytes per cell plus ~40 bytes per owned node/edge/face.
class Embedding {
 public:
  Embedding() = default;
  /// Allocates the dense cell array for `grid` (all cells unowned). Throws ResourceError when the
  /// machine lacks the memory (checked before allocating).
  explicit Embedding(const BaseGrid& grid);
  /// The same on the uniform grid `grid`.
  explicit Embedding(const Grid& grid) : Embedding(BaseGrid(grid)) {}

  [[nodiscard]] const BaseGrid& grid() const { return grid_; }

  // --- cells (dense) ----------------------------------------------------------------------------
  /// The volume owning cell c; kNone when undecided, kExcluded when decided to be outside.
  [[nodiscard]] VolumeId cell_owner(GridIndex c) const { return cell_owner_[static_cast<std::size_t>(c)]; }
  void set_cell_owner(GridIndex c, VolumeId v) { cell_owner_[static_cast<std::size_t>(c)] = v; }
  [[nodiscard]] const std::vector<VolumeId>& cell_owners() const { return cell_owner_; }
  [[nodiscard]] std::vector<VolumeId>& cell_owners() { return cell_owner_; }

  // --- nodes, edges, faces (sparse) -------------------------------------------------------------
  /// Owner of a node (a vertex id) or kNone.
  [[nodiscard]] VertexId node_owner(GridIndex n) const { return find(node_owner_, n); }
  /// Owner of an edge (a curve id) or kNone.
  [[nodiscard]] CurveId edge_owner(GridIndex e) const { return find(edge_owner_, e); }
  /// Owner of a face (a surface id) or kNone.
  [[nodiscard]] SurfaceId face_owner(GridIndex f) const { return find(face_owner_, f); }

  /// Assign ownership. Returns false (and changes nothing) when the entity is owned by another
  /// B-Rep entity already: a collision the calling stage must resolve. Re-assigning the same owner
  /// returns true.
  bool claim_node(GridIndex n, VertexId v) { return claim(node_owner_, n, v); }
  bool claim_edge(GridIndex e, CurveId c) { return claim(edge_owner_, e, c); }
  bool claim_face(GridIndex f, SurfaceId s) { return claim(face_owner_, f, s); }
  /// Remove ownership (backtracking within a stage).
  void release_node(GridIndex n) { node_owner_.erase(n); }
  void release_edge(GridIndex e) { edge_owner_.erase(e); }
  void release_face(GridIndex f) { face_owner_.erase(f); }

  [[nodiscard]] const std::unordered_map<GridIndex, Index>& node_owners() const { return node_owner_; }
  [[nodiscard]] const std::unordered_map<GridIndex, Index>& edge_owners() const { return edge_owner_; }
  [[nodiscard]] const std::unordered_map<GridIndex, Index>& face_owners() const { return face_owner_; }

  /// Sorted (id, owner) pairs: iterate these, not the hash maps, wherever order reaches the output.
  [[nodiscard]] std::vector<std::pair<GridIndex, Index>> sorted_nodes() const { return sorted(node_owner_); }
  [[nodiscard]] std::vector<std::pair<GridIndex, Index>> sorted_edges() const { return sorted(edge_owner_); }
  [[nodiscard]] std::vector<std::pair<GridIndex, Index>> sorted_faces() const { return sorted(face_owner_); }

  /// Number of cells owned by a volume (owner >= 0).
  [[nodiscard]] GridIndex count_owned_cells() const;

 private:
  using Map = std::unordered_map<GridIndex, Index>;
  static Index find(const Map& m, GridIndex k) {
    auto it = m.find(k);
    return it == m.end() ? kNone : it->second;
  }
  static bool claim(Map& m, GridIndex k, Index owner) {
    auto [it, inserted] = m.try_emplace(k, owner);
    return inserted || it->second == owner;
  }
  static std::vector<std::pair<GridIndex, Index>> sorted(const Map& m);

  BaseGrid grid_;
  std::vector<VolumeId> cell_owner_;
  Map node_owner_, edge_owner_, face_owner_;
};

/// Per-entity outcome of an embedding stage (what could not be captured, and why).
struct EntityDiagnostic {
  EntityRef entity;
  std::string kind;    ///< e.g. "valence", "thin feature", "blocked path", "collision"
  Vec3 where = Vec3::Zero();  ///< model units
  std::string reason;  ///< one sentence for the user
  double suggested_cell_size = 0.0;  ///< a cell size that would capture it (0 = unknown)
};

/// What a stage reports: counts and diagnostics. `ok()` when nothing failed.
struct EmbedReport {
  std::vector<EntityDiagnostic> failures;
  std::vector<std::string> notes;
  [[nodiscard]] bool ok() const { return failures.empty(); }

  /// Appends a failure of `entity` located at grid-space point `where_grid` (stored in model units
  /// through the grid's transform), suggesting half the size of the cell containing it.
  void fail(const BaseGrid& grid, EntityRef entity, std::string kind, const Vec3& where_grid, std::string reason);
};

}  // namespace hexembed
