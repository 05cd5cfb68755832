#pragma once
/// @file from_embedding.hpp
/// Converts an embedded grid into an unstructured hex mesh with ownership.

#include "hexembed/brep/brep.hpp"
#include "hexembed/embed/embedding.hpp"
#include "hexembed/core/progress.hpp"
#include "hexembed/mesh/hex_mesh.hpp"

namespace hexembed {

/// The B-Rep's topology in the mesh's form (bounding entities, names, vertex positions).
MeshTopology topology_of(const BRep& brep);

/// Options of `mesh_from_embedding`.
struct MeshFromEmbeddingOptions {
  ProgressFn progress;
};

/// The owned cells of `embedding` as hexes (in cell-id order), their corner nodes (numbered in order
/// of first use, positions mapped back to model space through the grid transform), quads for every
/// face owned by a surface, lines for every edge owned by a curve, and each node's owner: the vertex
/// that owns it, else the curve of an owned edge at it, else the surface of an owned face at it, else
/// the volume of a hex at it (the lowest volume id). Deterministic.
HexMesh mesh_from_embedding(const BRep& brep, const Embedding& embedding, const MeshFromEmbeddingOptions& options = {});

}  // namespace hexembed
