// mesh_part MODEL OUT [CELLS]: meshes a CAD model with hexembed's library (the installed package) and writes
// the mesh in the format of OUT's extension (.msh .exo .inp .vtu). Prints the B-Rep's entity counts and what
// each kind of entity owns in the mesh; exits 0 when the mesh is valid (verified topologically equivalent to
// the B-Rep, no inverted hex) and every B-Rep entity owns mesh entities of its own dimension, 1 when not,
// 2 on bad input (one error line).
#include <hexembed/cad/import.hpp>
#include <hexembed/core/errors.hpp>
#include <hexembed/io/write_mesh.hpp>
#include <hexembed/pipeline/mesh_model.hpp>

#include <cstdio>
#include <exception>
#include <string>
#include <vector>

namespace {

/// How many entities of a kind own nothing in the mesh: `owner` holds the owning entity of each mesh entity.
int unowned(const std::vector<hexembed::Index>& owner, hexembed::Index count) {
  std::vector<bool> owns(static_cast<std::size_t>(count), false);
  for (hexembed::Index e : owner)
    if (e >= 0 && e < count) owns[static_cast<std::size_t>(e)] = true;
  int missing = 0;
  for (bool o : owns) missing += o ? 0 : 1;
  return missing;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: mesh_part MODEL OUT [CELLS]\n");
    return 2;
  }
  try {
    hexembed::MeshOptions options;
    options.cells = argc > 3 ? std::stoll(argv[3]) : 0;
    options.source = argv[1];  // names the model in messages; a CAD file is re-tessellated for the projection
    const hexembed::BRep brep = hexembed::import_model(argv[1], hexembed::import_options(options));
    const hexembed::MeshResult result = hexembed::mesh_model(brep, options);
    const hexembed::HexMesh& mesh = result.mesh;

    std::printf("brep: %d vertices, %d curves, %d surfaces, %d volumes\n", brep.num_vertices(), brep.num_curves(),
                brep.num_surfaces(), brep.num_volumes());
    std::printf("mesh: %d nodes, %d hexes, %zu quads, %zu lines; min scaled Jacobian %.3f\n", mesh.num_nodes(),
                mesh.num_hexes(), mesh.quads.size(), mesh.lines.size(), result.quality.min_scaled_jacobian);
    int missing = unowned(mesh.line_curve, brep.num_curves()) + unowned(mesh.quad_surface, brep.num_surfaces()) +
                  unowned(mesh.hex_volume, brep.num_volumes());
    for (hexembed::VertexId v = 0; v < brep.num_vertices(); ++v)  // a vertex owns its node
      missing += v < static_cast<hexembed::Index>(mesh.vertex_node.size()) && mesh.vertex_node[v] >= 0 ? 0 : 1;
    std::printf("entities owning no mesh entity: %d; verified: %s; valid: %s\n", missing,
                result.verify.ok() ? "yes" : "no", result.ok ? "yes" : "no");
    for (const auto& d : result.diagnostics)
      std::printf("%s %d: %s: %s\n", hexembed::dim_name(d.entity.dim), d.entity.id, d.kind.c_str(), d.reason.c_str());
    if (!result.ok || missing > 0) return 1;

    hexembed::write_mesh(mesh, argv[2], hexembed::result_write_options(result, false));
    std::printf("wrote %s\n", argv[2]);
    return 0;
  } catch (const hexembed::InvalidInput& e) {
    std::fprintf(stderr, "mesh_part: error: %s\n", e.what());
  } catch (const hexembed::IOError& e) {
    std::fprintf(stderr, "mesh_part: error: %s\n", e.what());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mesh_part: error: %s\n", e.what());
    return 1;
  }
  return 2;
}
