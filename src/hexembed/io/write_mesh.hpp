#pragma once
/// @file write_mesh.hpp
/// Picks the writer by file extension: .msh (MSH 4.1), .vtu (VTK XML), .exo/.e (Exodus II), .inp
/// (Abaqus).

#include "hexembed/io/inp.hpp"
#include "hexembed/io/msh.hpp"
#include "hexembed/io/vtu.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace hexembed {

/// Options for every writer.
struct WriteOptions {
  MshOptions msh;
  VtuOptions vtu;
  InpOptions inp;
};

/// The extensions `write_mesh` knows (lower case, with the dot).
std::vector<std::string> mesh_extensions();

/// Throws InvalidInput naming `path` when its extension is not one `write_mesh` knows.
void check_mesh_extension(const std::filesystem::path& path);

/// Writes `mesh` in the format given by `path`'s extension. Throws InvalidInput for an unknown
/// extension, IOError when the file cannot be written.
void write_mesh(const HexMesh& mesh, const std::filesystem::path& path, const WriteOptions& options = {});

}  // namespace hexembed
