#pragma once
// Shared by the completion tests: a base mesh of a generated model, embedded in code.
#include "hexembed/cad/generate.hpp"
#include "hexembed/embed/embed_features.hpp"
#include "hexembed/mesh/from_embedding.hpp"

#include <gtest/gtest.h>

namespace hexembed::test {

/// The base mesh (paper section 4) of a generated model ("pyramid4", "cshape", ...) on a grid of
/// `cells` along the longest side; fails the calling test when the embedding fails.
inline HexMesh base_mesh(const BRep& brep, std::int64_t cells) {
  const BRepQuery query(brep);
  GridOptions go;
  go.cells = cells;
  Embedding emb(make_grid(brep.points, {}, go));
  const EmbedReport r = embed_features(query, emb);
  EXPECT_TRUE(r.ok()) << (r.failures.empty() ? "" : r.failures[0].reason);
  return mesh_from_embedding(brep, emb);
}

}  // namespace hexembed::test
