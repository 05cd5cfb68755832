// fuzz-link: hexembed::cad
// Fuzz target: the OBJ reader on arbitrary bytes, then the triangle-mesh pipeline (weld, manifold and
// orientation checks, feature split, finalize) on whatever it read. Documented failures are
// InvalidInput (garbled, truncated, open, non-manifold, zero volume, ...); anything else escapes and
// fails the run.
#include "hexembed/cad/import.hpp"
#include "hexembed/cad/mesh_readers.hpp"
#include "hexembed/core/errors.hpp"

#include <cstddef>
#include <cstdint>
#include <string_view>
#include <utility>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    hexembed::RawMesh mesh = hexembed::read_obj(bytes, "fuzz.obj");
    if (mesh.triangles.size() <= 100000)  // keep one input fast
      (void)hexembed::brep_from_triangles(std::move(mesh.points), std::move(mesh.triangles), std::move(mesh.groups),
                                          "fuzz.obj");
  } catch (const hexembed::InvalidInput&) {
  }
  return 0;
}
