// Import dispatch by file extension: CAD files to `import_cad` (import_cad.cpp), triangle meshes to
// `import_triangle_mesh` (import_mesh.cpp). See import.hpp.
#include "hexembed/cad/import.hpp"

#include "hexembed/core/errors.hpp"

#include <algorithm>
#include <cctype>
#include <system_error>

namespace hexembed {

namespace {

const std::vector<std::string>& cad_extensions() {
  static const std::vector<std::string> e = {".step", ".stp", ".iges", ".igs", ".brep", ".brp"};
  return e;
}

const std::vector<std::string>& mesh_extensions() {
  static const std::vector<std::string> e = {".stl", ".obj", ".off", ".ply"};
  return e;
}

std::string known_list() {
  std::string s;
  for (const std::string& e : model_extensions()) s += (s.empty() ? "" : ", ") + e;
  return s;
}

bool contains(const std::vector<std::string>& v, const std::string& x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}

std::string lower_extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

}  // namespace

std::vector<std::string> model_extensions() {
  std::vector<std::string> all = cad_extensions();
  all.insert(all.end(), mesh_extensions().begin(), mesh_extensions().end());
  return all;
}

bool is_cad_model(const std::filesystem::path& path) { return contains(cad_extensions(), lower_extension(path)); }

BRep import_model(const std::filesystem::path& path, const ImportOptions& options) {
  namespace fs = std::filesystem;
  const std::string name = path.string();
  // 1. The file: present, a regular file, not empty.
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) throw IOError(name + ": no such file");
  if (fs::is_directory(st)) throw IOError(name + ": is a directory, not a file");
  // 2. The format, from the lower-cased extension.
  const std::string ext = lower_extension(path);
  if (ext.empty()) throw InvalidInput(name + ": no file extension to tell the format (known: " + known_list() + ")");
  const bool cad = contains(cad_extensions(), ext);
  if (!cad && !contains(mesh_extensions(), ext))
    throw InvalidInput(name + ": unknown format '" + ext + "' (known: " + known_list() + ")");
  const auto size = fs::file_size(path, ec);
  if (ec) throw IOError(name + ": cannot read the file size (" + ec.message() + ")");
  if (size == 0) throw InvalidInput(name + ": the file is empty");
  // 3. The importer.
  return cad ? import_cad(path, options) : import_triangle_mesh(path, options);
}

}  // namespace hexembed
