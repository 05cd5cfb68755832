#include "hexembed/io/write_mesh.hpp"

#include "hexembed/io/exodus.hpp"
#include "hexembed/io/inp.hpp"

#include "hexembed/core/errors.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>

namespace hexembed {

namespace fs = std::filesystem;

namespace {

/// The extension of `path`, lower case, with the dot ("" when there is none).
std::string lower_extension(const fs::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  return ext;
}

}  // namespace

std::vector<std::string> mesh_extensions() { return {".msh", ".vtu", ".exo", ".e", ".inp"}; }

void check_mesh_extension(const fs::path& path) {
  const std::string ext = lower_extension(path);
  const auto known = mesh_extensions();
  if (std::find(known.begin(), known.end(), ext) != known.end()) return;
  std::string list;
  for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
  throw InvalidInput(fmt::format("{}: unknown mesh format '{}' (known: {})", path.string(), ext.empty() ? "no extension" : ext, list));
}

void write_mesh(const HexMesh& mesh, const fs::path& path, const WriteOptions& options) {
  check_mesh_extension(path);
  const std::string ext = lower_extension(path);
  if (ext == ".msh") {
    write_msh(mesh, path, options.msh);
  } else if (ext == ".exo" || ext == ".e") {
    write_exodus(mesh, path);
  } else if (ext == ".inp") {
    write_inp(mesh, path, options.inp);
  } else {
    write_vtu(mesh, path, options.vtu);
  }
}

}  // namespace hexembed
