// fuzz-link: hexembed::cad
// Fuzz target of the STEP pre-checks (cad/step_text.hpp: the terminator, entity numbers defined once
// and in range, no reference cycle), which run on a STEP file's text before OpenCASCADE parses it
// and must survive any bytes: the only failure they may report is InvalidInput. Fast enough for long
// campaigns, unlike fuzz_step (the whole import through OpenCASCADE).
#include "hexembed/cad/step_text.hpp"
#include "hexembed/core/errors.hpp"

#include <cstddef>
#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    hexembed::check_step_text(std::string(reinterpret_cast<const char*>(data), size), "fuzz.step");
  } catch (const hexembed::InvalidInput&) {
  }
  return 0;
}
