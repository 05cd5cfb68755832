#pragma once
/// @file mesh_model.hpp
/// The whole pipeline of `hexembed mesh` as one call: the resolution (given, or chosen from the
/// model's features), the grid placements and the comparison between them (placements.hpp), the
/// base grid (the paper's feature embedding, section 4, or an in-out baseline), the hex mesh, the
/// completion (paper section 5) with its retry, the independent verification, and the diagnostics
/// entity by entity with the cell sizes that would capture them. Nothing is printed or written:
/// the caller formats the result and writes the mesh (io/write_mesh.hpp).
///
/// Re-entrant: a call keeps all of its state in its own objects (no global or static mutable
/// state), so calls in several threads are independent.

#include "hexembed/brep/brep.hpp"
#include "hexembed/brep/measure.hpp"
#include "hexembed/complete/complete.hpp"
#include "hexembed/embed/embedding.hpp"
#include "hexembed/embed/resolution.hpp"
#include "hexembed/grid/grid.hpp"
#include "hexembed/io/write_mesh.hpp"
#include "hexembed/mesh/hex_mesh.hpp"
#include "hexembed/pipeline/options.hpp"
#include "hexembed/pipeline/run_report.hpp"
#include "hexembed/quality/inverted_regions.hpp"
#include "hexembed/quality/mesh_quality.hpp"
#include "hexembed/verify/verify.hpp"

#include <filesystem>
#include <optional>
#include <vector>

namespace hexembed {

/// An entity whose feature is smaller than the cell (paper section 4: cells must be smaller than
/// the smallest feature): where the embedding succeeds it keeps the topology, but the entity may be
/// one or two grid entities wide or fall onto the nodes of its neighbour.
struct FeatureBelowCell {
  FeatureSize feature;
  double suggested_cell_size = 0.0;  ///< half the feature: two cells across it (model units)
};

/// An entity the mesh follows at more than a cell from its geometry on average (a chain a cell beside
/// its curve, a patch beside its surface): the topology holds, but a matching by geometry, as
/// hexcheck does, would not find it.
struct FarFromGeometry {
  FarEntity entity;
  /// A cell size that would halve its distance in cells at least: half the cell divided by its mean
  /// distance in cells when that is above 1 (model units).
  double suggested_cell_size = 0.0;
};

/// What `mesh_model` made and found.
struct MeshResult {
  HexMesh mesh;                                ///< the mesh with ownership (also when meshing failed: to look at where)
  Grid grid;                                   ///< the grid the mesh was made on (model units, with its transform)
  int placement = 0;                           ///< which grid placement gave it (placements.hpp)
  bool centred = false;                        ///< that grid is centred on the model's box
  std::optional<ResolutionChoice> resolution;  ///< the cell size chosen when none was given
  MeshQuality quality;                         ///< Verdict's metrics of every hex and their summary
  /// The embedding's per-entity failures (paper section 4), each with a suggested cell size: the
  /// smaller of the embedding's (half the cell) and half the entity's own feature (`feature_of`).
  std::vector<EntityDiagnostic> diagnostics;
  VerifyReport verify;                                ///< the verifier's findings on the mesh
  std::optional<CompleteReport> completion;           ///< final stage: what the completion did
  std::vector<FeatureBelowCell> features_below_cell;  ///< smallest first
  std::vector<FarFromGeometry> far_entities;          ///< from verify.far_entities
  std::vector<FarEntity> overhangs;                   ///< verify.overhangs: half-turn entities overhung
  /// Where hexes stay inverted after completion, region by region (empty unless `inverted()`).
  std::vector<InvertedRegion> inverted_regions;
  std::vector<MeshNote> notes;  ///< the run's notes, in order (also passed to MeshOptions::on_note)
  /// The mesh is valid: embedded (or made by a baseline), verified topologically equivalent to the
  /// B-Rep (the embedding; a baseline's findings are in `verify`) and, completed, no inverted hex.
  bool ok = false;
  /// The report data: stage times ("import" by the overload with a path, "grid", then "embed",
  /// "mesh", "verify" and "complete" per attempt) and the figures of report.hpp. A caller that writes
  /// the mesh times it as a further stage ("write") before `report.write`.
  RunReport report;

  /// Completed, and some hexes stayed inverted.
  [[nodiscard]] bool inverted() const { return completion && quality.inverted > 0; }
};

/// Meshes `brep` (a finalized B-Rep, model units) as `options` say; see the file comment for the
/// steps. A model that cannot be meshed entity by entity is a result with `ok` false and the
/// diagnostics, not an exception. Throws InvalidInput for bad options (`validate_mesh_options`) or a
/// placement that does not apply (the message names `--placement`), or a resolution `make_grid`
/// refuses; ResourceError when a grid does not fit in memory (checked before allocating);
/// TopologyError naming the model when no cell lies in it; Cancelled from the hooks; IOError and
/// InvalidInput from re-reading `options.source` for the finer tessellation.
MeshResult mesh_model(const BRep& brep, const MeshOptions& options);

/// Imports `path` with `import_options(options)` (cad/import.hpp: `import_model`), then meshes it
/// with `options.source = path` (so a CAD file can be re-tessellated for the projection). Throws
/// what `import_model` and the overload above throw.
MeshResult mesh_model(const std::filesystem::path& path, const MeshOptions& options);

/// The writers' options for `result` (io/write_mesh.hpp): the VTU's per-hex arrays
/// "scaled_jacobian", "condition" and "edge_ratio" (an inverted hex's infinite condition number is
/// written as 1e30), MSH binary when `binary_msh`.
WriteOptions result_write_options(const MeshResult& result, bool binary_msh);

}  // namespace hexembed
