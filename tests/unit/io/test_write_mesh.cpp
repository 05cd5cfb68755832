// Tests of io/write_mesh.cpp: the writer is chosen by extension (case-insensitive); unknown
// extensions are refused before anything is written.

#include "hexembed/io/write_mesh.hpp"

#include "hexembed/core/errors.hpp"
#include "hexembed/mesh/structured.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <string>

namespace hexembed {
namespace {

namespace fs = std::filesystem;

std::string head(const fs::path& p, std::size_t n) {
  std::ifstream in(p, std::ios::binary);
  std::string s(n, '\0');
  in.read(s.data(), static_cast<std::streamsize>(n));
  s.resize(static_cast<std::size_t>(in.gcount()));
  return s;
}

TEST(WriteMesh, PicksTheWriterByExtension) {
  const fs::path dir = test::temp_dir("write_mesh");
  const HexMesh m = structured_box_mesh(Vec3::Zero(), Vec3::Ones(), {1, 1, 1});
  write_mesh(m, dir / "a.msh");
  write_mesh(m, dir / "b.MSH");
  write_mesh(m, dir / "c.vtu");
  write_mesh(m, dir / "d.Vtu");
  EXPECT_EQ(head(dir / "a.msh", 19), "$MeshFormat\n4.1 0 8");
  EXPECT_EQ(head(dir / "b.MSH", 19), "$MeshFormat\n4.1 0 8");
  EXPECT_EQ(head(dir / "c.vtu", 5), "<?xml");
  EXPECT_EQ(head(dir / "d.Vtu", 5), "<?xml");
  WriteOptions binary;
  binary.msh.binary = true;
  write_mesh(m, dir / "e.msh", binary);
  EXPECT_EQ(head(dir / "e.msh", 19), "$MeshFormat\n4.1 1 8");
  // The file read back is the mesh (read_msh is tested in test_msh.cpp).
  EXPECT_EQ(read_msh(dir / "e.msh").num_hexes(), m.num_hexes());
}

TEST(WriteMesh, UnknownExtensionsAreInvalidInput) {
  const fs::path dir = test::temp_dir("write_mesh_bad");
  const HexMesh m = structured_box_mesh(Vec3::Zero(), Vec3::Ones(), {1, 1, 1});
  for (const char* name : {"x.stl", "x", "x.msh.bak", "x.vtk"}) {
    try {
      write_mesh(m, dir / name);
      ADD_FAILURE() << name << ": no exception";
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(dir / name));
  }
  EXPECT_NO_THROW(check_mesh_extension("out/Part.MSH"));
  EXPECT_THROW(check_mesh_extension("part.step"), InvalidInput);
  const auto ext = mesh_extensions();
  EXPECT_NE(std::find(ext.begin(), ext.end(), ".msh"), ext.end());
  EXPECT_NE(std::find(ext.begin(), ext.end(), ".vtu"), ext.end());
  for (const auto& e : ext) EXPECT_NO_THROW(check_mesh_extension("a" + e));
}

}  // namespace
}  // namespace hexembed
