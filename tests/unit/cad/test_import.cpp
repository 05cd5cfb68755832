#include "expect_error.hpp"
#include "hexembed/cad/import.hpp"

#include "hexembed/core/errors.hpp"
#include "mesh_fixtures.hpp"
#include "test_support.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>

namespace hexembed {
namespace {

using ::testing::HasSubstr;

using test::expect_error;

TEST(ModelExtensions, ListsEveryFormatLowerCaseWithTheDot) {
  const std::vector<std::string> ext = model_extensions();
  for (const char* e : {".step", ".stp", ".iges", ".igs", ".brep", ".brp", ".stl", ".obj", ".off", ".ply"})
    EXPECT_NE(std::find(ext.begin(), ext.end(), e), ext.end()) << e;
  for (const std::string& e : ext) {
    ASSERT_FALSE(e.empty());
    EXPECT_EQ(e[0], '.');
    EXPECT_TRUE(std::none_of(e.begin(), e.end(), [](unsigned char c) { return std::isupper(c); })) << e;
  }
  std::vector<std::string> sorted = ext;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(std::adjacent_find(sorted.begin(), sorted.end()), sorted.end());
}

TEST(IsCadModel, TheCadFormatsInAnyCaseAndNothingElse) {
  for (const char* p : {"a.step", "dir/b.STP", "c.iges", "d.Igs", "e.brep", "f.BRP"}) EXPECT_TRUE(is_cad_model(p)) << p;
  for (const char* p : {"a.stl", "b.OBJ", "c.off", "d.ply", "e.msh", "step", "", "dir.step/file"})
    EXPECT_FALSE(is_cad_model(p)) << p;
}

TEST(ImportModel, DispatchesTriangleMeshesByLowerCasedExtension) {
  const auto dir = test::temp_dir("import_dispatch");
  const test::TestMesh cube = test::cube();
  for (const std::string name : {"cube.stl", "CUBE.STL", "cube.Obj", "cube.off", "cube.PLY"}) {
    std::string lower = name;
    std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
    const std::string ext = lower.substr(lower.find('.'));
    const std::string content = ext == ".stl"   ? test::stl_binary(cube)
                                : ext == ".obj" ? test::obj_text(cube)
                                : ext == ".off" ? test::off_text(cube)
                                                : test::ply_text(cube, "ascii");
    test::write_text(dir / name, content);
    const BRep b = import_model(dir / name);
    EXPECT_EQ(b.num_surfaces(), 6) << name;
    EXPECT_EQ(b.num_curves(), 12) << name;
    EXPECT_EQ(b.num_vertices(), 8) << name;
    EXPECT_EQ(b.num_volumes(), 1) << name;
    EXPECT_EQ(b.info.source, (dir / name).string());
  }
}

TEST(ImportModel, OptionsReachTheMeshImporter) {
  const auto dir = test::temp_dir("import_options");
  test::write_text(dir / "prism.obj", test::obj_text(test::prism(12)));  // sides meet at 30 degrees
  ImportOptions o;
  o.feature_angle_deg = 20.0;
  EXPECT_EQ(import_model(dir / "prism.obj", o).num_surfaces(), 14);
  o.feature_angle_deg = 45.0;
  EXPECT_EQ(import_model(dir / "prism.obj", o).num_surfaces(), 3);
}

TEST(ImportModel, ErrorsNameTheFile) {
  const auto dir = test::temp_dir("import_errors");
  test::write_text(dir / "model.xyz", "whatever");
  expect_error<InvalidInput>([&] { import_model(dir / "model.xyz"); },
                             {(dir / "model.xyz").string() + ": unknown format '.xyz' (known: ", ".step", ".ply"});
  test::write_text(dir / "noext", "whatever");
  expect_error<InvalidInput>([&] { import_model(dir / "noext"); }, {"noext", "no file extension"});
  expect_error<IOError>([&] { import_model(dir / "missing.stl"); }, {"missing.stl: no such file"});
  expect_error<IOError>([&] { import_model(dir); }, {"directory"});
  for (const char* name : {"empty.stl", "empty.step", "empty.OBJ"}) {
    test::write_text(dir / name, "");
    expect_error<InvalidInput>([&] { import_model(dir / name); }, {std::string(name) + ": the file is empty"});
  }
  // A garbled file of a CAD format reaches the CAD importer, which refuses it with the file name.
  test::write_text(dir / "garbage.step", "this is not STEP\n");
  expect_error<InvalidInput>([&] { import_model(dir / "garbage.step"); }, {"garbage.step"});
}

}  // namespace
}  // namespace hexembed
