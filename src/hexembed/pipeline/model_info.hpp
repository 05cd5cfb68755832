#pragma once
/// @file model_info.hpp
/// What `hexembed info` tells about a model before meshing: what the importer made of it, its
/// figures (box, volume, smallest feature, largest vertex valence) and the embedding problems they
/// predict.

#include "hexembed/brep/brep.hpp"
#include "hexembed/brep/measure.hpp"
#include "hexembed/cad/import.hpp"

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace hexembed {

/// A problem the embedding will meet, predicted from the model alone.
struct PredictedProblem {
  EntityRef entity;           ///< the entity (invalid when the model names none)
  std::string kind;           ///< "valence" or "resolution"
  std::optional<Vec3> where;  ///< model units (valence: the vertex)
  std::string reason;         ///< one sentence for the user
};

/// The description of a model.
struct ModelInfo {
  ImportInfo import;  ///< format, unit, CAD kernel counts, tessellation, the importer's warnings
  Index vertices = 0, curves = 0, surfaces = 0, volumes = 0;  ///< B-Rep entity counts
  BRepStats stats;                                            ///< `measure_brep`
  Vec3 max_valence_point = Vec3::Zero();                      ///< where stats.max_valence_vertex is (when it is set)
  /// In this order: every vertex where more than 6 curves meet (paper section 4.1: a grid node has
  /// 6 edges), then the smallest feature with the cell size it needs (half of it: paper section 4
  /// wants cells smaller than the smallest feature) when it is known.
  std::vector<PredictedProblem> predicted;

  /// The model came through a CAD kernel (it has kernel faces), not from a triangle mesh.
  [[nodiscard]] bool cad() const { return import.kernel_faces > 0; }
};

/// Describes a finalized B-Rep. Never throws for one.
ModelInfo model_info(const BRep& brep);

/// Imports `path` (`import_model`) and describes it. Throws what `import_model` throws.
ModelInfo model_info(const std::filesystem::path& path, const ImportOptions& options = {});

}  // namespace hexembed
