// fuzz-link: hexembed::cad
// Fuzz target: the STEP import (OpenCASCADE's STEP reader with XCAF, imprinting, tessellation,
// the shared point pool and finalize) on arbitrary bytes. OpenCASCADE reads files by name, so each
// input is written to a per-process temporary file first. The documented failure is InvalidInput
// (empty, truncated, garbled, no solid, overlapping solids, open shells after tessellation, ...);
// anything else escapes and fails the run. Half of the inputs without a terminator get one
// appended, so that truncated bodies reach OpenCASCADE's parser instead of the early check. Seeds: small STEP files written by
// `write_generated_step` (box, pyramid4, cylinder, two_boxes) in seeds/step/.
#include "hexembed/cad/import.hpp"
#include "hexembed/core/errors.hpp"

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path file =
      std::filesystem::temp_directory_path() / ("hexembed_fuzz_step_" + std::to_string(::getpid()) + ".step");
  {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    // Most mutations truncate the file, which the importer rejects before parsing (no terminator).
    // For every other such input, close the file so that the damaged body reaches OpenCASCADE's parser.
    const std::string_view bytes(reinterpret_cast<const char*>(data), size);
    if (size % 2 == 0 && bytes.find("END-ISO-10303-21") == std::string_view::npos) out << "\nENDSEC;\nEND-ISO-10303-21;\n";
  }
  try {
    (void)hexembed::import_cad(file);  // default deflection: 1e-3 of the diagonal, bounded work
  } catch (const hexembed::InvalidInput&) {
  }
  std::error_code ec;
  std::filesystem::remove(file, ec);
  return 0;
}
