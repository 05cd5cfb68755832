#pragma once
/// @file generate.hpp
/// Parametric models made with OpenCASCADE in code: the project's own test and example models
/// (no third-party file needed). Each returns a finalized faceted B-Rep, or writes a STEP file.

#include "hexembed/brep/brep.hpp"
#include "hexembed/cad/import.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace hexembed {

/// Names accepted by `generate_model` / `write_generated_step`:
///  "box"         unit-ish box [0,2]x[0,1.5]x[0,1] (8 vertices, 12 curves, 6 surfaces)
///  "pyramid4"    square pyramid, apex valence 4 (also "pyramid5", "pyramid6", "pyramid7": n-gon base)
///  "cshape"      C-shaped block with thin arms and a narrow gap (the paper's Fig. 2)
///  "cylinder"    closed circular curves
///  "sphere"      no curves at all
///  "torus"       genus 1
///  "lbracket"    L-bracket with a through hole and a fillet (the bundled example)
///  "two_boxes"   two boxes sharing a face (an assembly)
std::vector<std::string> generated_model_names();

/// The named model as a B-Rep (through the same tessellation path as `import_cad`).
/// Throws InvalidInput for an unknown name.
BRep generate_model(const std::string& name, const ImportOptions& options = {});

/// Writes the named model as a STEP file (atomically). Throws InvalidInput, IOError.
void write_generated_step(const std::string& name, const std::filesystem::path& path);

}  // namespace hexembed
