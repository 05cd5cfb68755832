#include "hexembed/pipeline/model_info.hpp"

#include "hexembed/brep/query.hpp"

#include <fmt/format.h>

namespace hexembed {

namespace {

/// Vertices of valence above 6: no Cartesian grid node can take their curves (paper 4.1).
void predict_valence(const BRep& brep, std::vector<PredictedProblem>& out) {
  for (VertexId v = 0; v < brep.num_vertices(); ++v) {
    const Index k = vertex_valence(brep, v);
    if (k > 6)
      out.push_back({{Dim::Vertex, v},
                     "valence",
                     brep.vertex_point(v),
                     fmt::format("{} curves meet here; a Cartesian grid node has only 6 edges", k)});
  }
}

/// The smallest feature needs cells of half its size (two across it).
void predict_resolution(const FeatureSize& f, std::vector<PredictedProblem>& out) {
  if (f.size <= 0) return;
  out.push_back({f.a, "resolution", std::nullopt,
                 fmt::format("the smallest feature ({}, {:.4g}) needs a cell size of at most {:.4g}", f.kind, f.size,
                             0.5 * f.size)});
}

}  // namespace

ModelInfo model_info(const BRep& brep) {
  const BRepQuery query(brep);
  ModelInfo info;
  info.import = brep.info;
  info.vertices = brep.num_vertices();
  info.curves = brep.num_curves();
  info.surfaces = brep.num_surfaces();
  info.volumes = brep.num_volumes();
  info.stats = measure_brep(brep, query);
  if (info.stats.max_valence_vertex != kNone) info.max_valence_point = brep.vertex_point(info.stats.max_valence_vertex);
  predict_valence(brep, info.predicted);
  predict_resolution(info.stats.smallest_feature, info.predicted);
  return info;
}

ModelInfo model_info(const std::filesystem::path& path, const ImportOptions& options) {
  return model_info(import_model(path, options));
}

}  // namespace hexembed
