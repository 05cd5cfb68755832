#pragma once
// Shared by the pipeline tests: a grid through a model's vertices, one run's context on a model,
// and the stages a report timed.
#include "hexembed/cad/generate.hpp"
#include "hexembed/pipeline/attempt.hpp"

#include <string>
#include <utility>
#include <vector>

namespace hexembed::test {

/// Placement 0's grid options: `cells` along the longest side, planes through the vertices.
inline GridOptions through_vertices(const BRep& b, std::int64_t cells) {
  GridOptions go;
  go.cells = cells;
  for (VertexId v = 0; v < b.num_vertices(); ++v) go.plane_points.push_back(b.vertex_point(v));
  return go;
}

/// A model with what a run on it shares (MeshRun refers to the members: not copied or moved).
struct ModelRun {
  BRep brep;
  BRepQuery query;
  MeshOptions options;
  RunReport report;
  MeshRun run;

  explicit ModelRun(BRep b, MeshOptions o = {})
      : brep(std::move(b)), query(brep), options(std::move(o)), run(brep, query, options, report) {}
  ModelRun(const ModelRun&) = delete;
  ModelRun& operator=(const ModelRun&) = delete;
};

/// The names of the stages `report` timed, the one still open included.
inline std::vector<std::string> stage_names(RunReport report) {
  report.end();
  std::vector<std::string> out;
  for (const auto& s : report.data()["stages"]) out.push_back(s["name"]);
  return out;
}

}  // namespace hexembed::test
