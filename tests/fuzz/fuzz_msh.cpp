// fuzz-link: hexembed::io
// Fuzz target of the MSH 4.1 reader: any bytes either read into a mesh whose arrays are consistent
// (validate_arrays holds) or are refused with InvalidInput. Anything else (a crash, another
// exception, a huge allocation from a garbage count) is a bug.
#include "hexembed/core/errors.hpp"
#include "hexembed/io/msh.hpp"

#include <cstddef>
#include <cstdint>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const hexembed::HexMesh mesh =
        hexembed::read_msh_data(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.msh");
    hexembed::validate_arrays(mesh);  // throws std::logic_error (escapes: a reader bug) when inconsistent
  } catch (const hexembed::InvalidInput&) {
  }
  return 0;
}
