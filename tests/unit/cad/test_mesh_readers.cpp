#include "expect_error.hpp"
#include "hexembed/cad/mesh_readers.hpp"

#include "hexembed/core/errors.hpp"
#include "mesh_fixtures.hpp"
#include "test_support.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace hexembed {
namespace {

using test::TestMesh;
using ::testing::AllOf;
using ::testing::HasSubstr;

using test::expect_error;

/// The raw mesh describes the same triangles as `m` (corner coordinates in order), up to `tol`.
void expect_same_triangles(const RawMesh& r, const TestMesh& m, double tol) {
  ASSERT_EQ(r.triangles.size(), m.triangles.size());
  for (std::size_t t = 0; t < m.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const Vec3 a = r.points[r.triangles[t][k]], b = m.points[m.triangles[t][k]];
      ASSERT_LE((a - b).norm(), tol) << "triangle " << t << " corner " << k;
    }
}

// ---- STL -----------------------------------------------------------------------------------------

TEST(ReadStl, AsciiRoundTrip) {
  const TestMesh m = test::icosphere(1);
  const RawMesh r = read_stl(test::stl_ascii(m), "a.stl");
  EXPECT_EQ(r.format, "STL");
  EXPECT_EQ(r.encoding, "ascii");
  EXPECT_EQ(r.points.size(), 3 * m.triangles.size());  // a soup: welding is the pipeline's job
  expect_same_triangles(r, m, 0.0);
}

TEST(ReadStl, BinaryRoundTripAlsoWhenTheHeaderSaysSolid) {
  const TestMesh m = test::icosphere(1);
  for (const std::string header : {"plain header", "solid looks like ascii"}) {
    const RawMesh r = read_stl(test::stl_binary(m, header), "b.stl");
    EXPECT_EQ(r.encoding, "binary") << header;
    expect_same_triangles(r, m, 1e-6);  // float precision
  }
}

TEST(ReadStl, AsciiVariants) {
  // Upper-case keywords, CRLF, several solids, a quad facet (fan-triangulated), '+' signs, exponents.
  const std::string s =
      "SOLID one\r\nfacet normal 0 0 1\r\nOUTER LOOP\r\nvertex 0 0 0\r\nvertex +1 0 0\r\nvertex 1 1E0 0\r\n"
      "vertex 0 1 0\r\nendloop\r\nendfacet\r\nendsolid one\r\nsolid two\nfacet normal nan nan nan\nouter loop\n"
      "vertex 0 0 1e-400\nvertex 1 0 1\nvertex 0 1 1\nendloop\nendfacet\nendsolid\n";
  const RawMesh r = read_stl(s, "v.stl");
  ASSERT_EQ(r.triangles.size(), 3u);
  EXPECT_EQ(r.points[r.triangles[1][2]], Vec3(0, 1, 0));
  EXPECT_EQ(r.points[r.triangles[2][0]], Vec3(0, 0, 0));  // an underflowing coordinate is 0
}

TEST(ReadStl, TruncatedBinaryNamesTheFileAndSizes) {
  const std::string full = test::stl_binary(test::cube());
  expect_error<InvalidInput>([&] { read_stl(full.substr(0, full.size() - 7), "cut.stl"); },
                             {"cut.stl", "truncated", "12 triangles"});
  expect_error<InvalidInput>([&] { read_stl(std::string(40, 'x'), "tiny.stl"); }, {"tiny.stl", "not an STL"});
  // A truncated binary whose header starts with "solid" is still recognised as binary (NUL bytes).
  const std::string solid = test::stl_binary(test::cube(), "solid");
  expect_error<InvalidInput>([&] { read_stl(solid.substr(0, 200), "cut2.stl"); }, {"cut2.stl", "truncated"});
  // Trailing bytes are tolerated with a warning.
  const RawMesh r = read_stl(full + "xyz", "extra.stl");
  EXPECT_EQ(r.triangles.size(), 12u);
  EXPECT_EQ(r.warnings.size(), 1u);
}

TEST(ReadStl, GarbledAsciiNamesTheLine) {
  std::string s = test::stl_ascii(test::cube());
  const auto at = s.find("vertex");  // line 4
  s.replace(at + 7, 1, "x");
  expect_error<InvalidInput>([&] { read_stl(s, "g.stl"); }, {"g.stl: line 4", "expected a number"});
  expect_error<InvalidInput>([&] { read_stl("solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n", "e.stl"); },
                             {"e.stl: line 4", "ends inside a facet"});
  expect_error<InvalidInput>(
      [&] { read_stl("solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 1 1\nendloop\nendfacet\nendsolid\n", "two.stl"); },
      {"two.stl", "2 vertices"});
  expect_error<InvalidInput>(
      [&] { read_stl("solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 nan 0\nvertex 1 1 1\n", "n.stl"); },
      {"n.stl: line 4", "non-finite"});
}

TEST(ReadStl, NonFiniteBinaryCoordinateNamesTheOffset) {
  TestMesh m = test::cube();
  m.points[5].y() = std::numeric_limits<double>::infinity();
  expect_error<InvalidInput>([&] { read_stl(test::stl_binary(m), "inf.stl"); }, {"inf.stl: byte offset", "non-finite"});
}

// ---- OBJ -----------------------------------------------------------------------------------------

TEST(ReadObj, AllIndexStylesGiveTheSameTriangles) {
  const TestMesh m = test::prism(7);
  for (int style = 0; style < 4; ++style) {
    const RawMesh r = read_obj(test::obj_text(m, style), "s.obj");
    EXPECT_EQ(r.points.size(), m.points.size()) << style;
    expect_same_triangles(r, m, 0.0);
    EXPECT_TRUE(r.groups.empty());
  }
}

TEST(ReadObj, PolygonsNegativeIndicesAndGroups) {
  const std::string s =
      "# comment\nmtllib x.mtl\no body\nv 0 0 0\nv 1 0 0\nv 1 1 0 1.0\nv 0 1 0 0.5 0.5 0.5\n"
      "vt 0 0\nvn 0 0 1\ns off\ng top\nusemtl red\nf 1/1/1 2/1/1 3/1/1 4/1/1  # a quad\r\n"
      "usemtl blue\nf -4 -2 -1\ng top\nusemtl red\nf 1 3 2\nl 1 2\n";
  const RawMesh r = read_obj(s, "p.obj");
  ASSERT_EQ(r.triangles.size(), 4u);
  EXPECT_EQ(r.triangles[0], (Triangle{0, 1, 2}));
  EXPECT_EQ(r.triangles[1], (Triangle{0, 2, 3}));
  EXPECT_EQ(r.triangles[2], (Triangle{0, 2, 3}));
  ASSERT_EQ(r.groups, (std::vector<Index>{0, 0, 1, 0}));
  EXPECT_EQ(r.group_names, (std::vector<std::string>{"body/top/red", "body/top/blue"}));
}

TEST(ReadObj, SingleGroupIsNoGroup) {
  const RawMesh r = read_obj("g only\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 3 2 1\n", "one.obj");
  EXPECT_TRUE(r.groups.empty());
  EXPECT_TRUE(r.group_names.empty());
}

TEST(ReadObj, BadIndicesNameTheLine) {
  const std::string v = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  expect_error<InvalidInput>([&] { read_obj(v + "f 1 2 4\n", "r.obj"); }, {"r.obj: line 4", "index 4", "out of range"});
  expect_error<InvalidInput>([&] { read_obj(v + "f 1 2 x3\n", "x.obj"); }, {"x.obj: line 4", "'x3'"});
  expect_error<InvalidInput>([&] { read_obj(v + "f 0 1 2\n", "z.obj"); }, {"z.obj: line 4", "index 0"});
  expect_error<InvalidInput>([&] { read_obj(v + "f -4 1 2\n", "n.obj"); }, {"n.obj: line 4", "index -4"});
  expect_error<InvalidInput>([&] { read_obj(v + "f 1 2\n", "two.obj"); }, {"two.obj: line 4", "2 vertices"});
  expect_error<InvalidInput>([&] { read_obj("v 0 0\n", "v.obj"); }, {"v.obj: line 1", "3 coordinates"});
  expect_error<InvalidInput>([&] { read_obj("v 0 0 inf\n", "i.obj"); }, {"i.obj: line 1", "non-finite"});
  // A forward reference (the vertex is defined after the face) is out of range at that line.
  expect_error<InvalidInput>([&] { read_obj("v 0 0 0\nv 1 0 0\nf 1 2 3\nv 0 1 0\n", "f.obj"); }, {"f.obj: line 3"});
}

// ---- OFF -----------------------------------------------------------------------------------------

TEST(ReadOff, RoundTripAndVariants) {
  const TestMesh m = test::icosphere(1);
  const RawMesh r = read_off(test::off_text(m), "m.off");
  EXPECT_EQ(r.format, "OFF");
  EXPECT_EQ(r.points.size(), m.points.size());
  expect_same_triangles(r, m, 0.0);
  // Counts on the header line, COFF colours, a pentagon with a colour, blank lines and comments.
  const std::string s =
      "COFF 5 1 0\n\n# c\n0 0 0 255 0 0 255\n1 0 0 255 0 0 255\n1 1 0 1 1 1 1\n0.5 1.5 0 0 0 0 0\n"
      "0 1 0 9 9 9 9 # comment\n5 0 1 2 3 4 0.5 0.5 0.5\n";
  const RawMesh c = read_off(s, "c.off");
  ASSERT_EQ(c.triangles.size(), 3u);
  EXPECT_EQ(c.triangles[2], (Triangle{0, 3, 4}));
  // The header keyword is optional.
  EXPECT_EQ(read_off("3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "h.off").triangles.size(), 1u);
}

TEST(ReadOff, TruncatedAndGarbled) {
  expect_error<InvalidInput>([&] { read_off("OFF\n4 2 0\n0 0 0\n1 0 0\n", "t.off"); }, {"t.off", "2 of 4 vertices"});
  expect_error<InvalidInput>([&] { read_off("OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "f.off"); },
                             {"f.off", "1 of 2 faces"});
  expect_error<InvalidInput>([&] { read_off("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", "r.off"); },
                             {"r.off: line 6", "index 3"});
  expect_error<InvalidInput>([&] { read_off("OFF\n3 1 0\n0 0 0\n1 z 0\n0 1 0\n3 0 1 2\n", "z.off"); },
                             {"z.off: line 4", "'z'"});
  expect_error<InvalidInput>([&] { read_off("PLY\n", "p.off"); }, {"p.off: line 1", "not an OFF"});
  expect_error<InvalidInput>([&] { read_off("OFF BINARY\n", "b.off"); }, {"b.off", "binary OFF"});
  // A huge count in a tiny file fails on the data, it does not allocate for the count.
  expect_error<InvalidInput>([&] { read_off("OFF\n2000000000 2000000000 0\n0 0 0\n", "big.off"); },
                             {"big.off", "of 2000000000 vertices"});
}

// ---- PLY -----------------------------------------------------------------------------------------

TEST(ReadPly, AllEncodingsAndTypes) {
  const TestMesh m = test::icosphere(1);
  for (const std::string enc : {"ascii", "binary_little_endian", "binary_big_endian"})
    for (int variant = 0; variant < 2; ++variant) {
      const bool doubles = variant == 1;
      const RawMesh r = read_ply(test::ply_text(m, enc, doubles, doubles, doubles), "m.ply");
      EXPECT_EQ(r.encoding, enc);
      EXPECT_EQ(r.points.size(), m.points.size());
      expect_same_triangles(r, m, enc == "ascii" || doubles ? 0.0 : 1e-6);
    }
}

TEST(ReadPly, PolygonsAndSkippedElements) {
  const std::string s =
      "ply\r\nformat ascii 1.0\r\ncomment x\r\nobj_info y\r\nelement material 1\r\nproperty list uchar float c\r\n"
      "element vertex 4\r\nproperty double z\r\nproperty double y\r\nproperty double x\r\n"
      "element face 1\r\nproperty uchar flag\r\nproperty list uint8 int32 vertex_index\r\nend_header\r\n"
      "2 0.5 0.5\n0 0 0\n0 0 1\n0 1 1\n0 1 0\n9 4 0 1 2 3\n";
  const RawMesh r = read_ply(s, "q.ply");
  ASSERT_EQ(r.triangles.size(), 2u);
  EXPECT_EQ(r.points[2], Vec3(1, 1, 0));  // z y x order in the file
  EXPECT_EQ(r.triangles[1], (Triangle{0, 2, 3}));
  EXPECT_EQ(r.warnings.size(), 1u);  // the material element
}

TEST(ReadPly, TruncatedAndGarbled) {
  const TestMesh m = test::cube();
  const std::string le = test::ply_text(m, "binary_little_endian");
  expect_error<InvalidInput>([&] { read_ply(le.substr(0, le.size() - 10), "t.ply"); }, {"t.ply: byte offset", "ends inside"});
  const std::string be = test::ply_text(m, "binary_big_endian");
  expect_error<InvalidInput>([&] { read_ply(be.substr(0, be.find("end_header") + 11 + 50), "v.ply"); },
                             {"v.ply: byte offset", "truncated"});
  const std::string ascii = test::ply_text(m, "ascii");
  expect_error<InvalidInput>([&] { read_ply(ascii.substr(0, ascii.size() - 4), "a.ply"); }, {"a.ply: line", "ends inside"});
  expect_error<InvalidInput>([&] { read_ply("ply\nformat ascii 1.0\nelement vertex 3\n", "h.ply"); },
                             {"h.ply", "end_header"});
  expect_error<InvalidInput>([&] { read_ply("plx\n", "m.ply"); }, {"m.ply", "not a PLY"});
  expect_error<InvalidInput>(
      [&] { read_ply("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n0 0\n", "x.ply"); },
      {"x.ply", "no scalar property 'z'"});
  expect_error<InvalidInput>(
      [&] {
        read_ply("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                 "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n",
                 "i.ply");
      },
      {"i.ply: line 13", "index 7"});
  expect_error<InvalidInput>(
      [&] {
        read_ply("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
                 "element face 0\nproperty list uchar int vertex_indices\nend_header\n0 nan 0\n",
                 "n.ply");
      },
      {"n.ply", "non-finite"});
  // A header announcing 2^31-2 binary vertices in a small file: refused before allocating.
  expect_error<InvalidInput>(
      [&] {
        read_ply("ply\nformat binary_little_endian 1.0\nelement vertex 2147483646\nproperty float x\nproperty float y\n"
                 "property float z\nelement face 0\nproperty list uchar int vertex_indices\nend_header\n0000",
                 "big.ply");
      },
      {"big.ply", "truncated"});
}

// ---- Files ----------------------------------------------------------------------------------------

TEST(ReadFiles, FromPathsAndErrors) {
  const auto dir = test::temp_dir("mesh_readers_files");
  const TestMesh m = test::cube();
  for (const auto& [name, content] : test::all_encodings(m)) {
    const auto path = dir / name;
    test::write_text(path, content);
    const RawMesh r = read_triangle_mesh_file(path);
    EXPECT_EQ(r.triangles.size(), 12u) << name;
    expect_same_triangles(r, m, 1e-6);
  }
  test::write_text(dir / "UPPER.STL", test::stl_ascii(m));
  EXPECT_EQ(read_triangle_mesh_file(dir / "UPPER.STL").triangles.size(), 12u);
  expect_error<IOError>([&] { read_stl(dir / "missing.stl"); }, {"missing.stl"});
  expect_error<IOError>([&] { read_obj(dir); }, {"directory"});
  expect_error<InvalidInput>([&] { read_triangle_mesh_file(dir / "x.step"); }, {"x.step"});
}

TEST(ReadFiles, FilesWrittenByMeshio) {
  // An independent writer: meshio (Python) writes a cube in every format it has; each reads back as
  // the same 12 triangles over the same corners.
  if (test::run_command("/usr/bin/python3 -c 'import meshio'") != 0) GTEST_SKIP() << "python3 meshio not available";
  const auto dir = test::temp_dir("mesh_readers_meshio");
  const std::string script = (dir / "w.py").string();
  test::write_text(dir / "w.py",
                   "import meshio, numpy as np, sys\n"
                   "d = sys.argv[1]\n"
                   "p = np.array([[x, y, z] for z in (0, 1) for y in (0, 1) for x in (0, 1)], dtype=float) * 2.5\n"
                   "q = [[0,2,3,1],[4,5,7,6],[0,1,5,4],[2,6,7,3],[0,4,6,2],[1,3,7,5]]\n"
                   "t = np.array([[a,b,c] for a,b,c,e in q] + [[a,c,e] for a,b,c,e in q])\n"
                   "m = meshio.Mesh(p, [('triangle', t)])\n"
                   "meshio.write(d + '/a.stl', m, binary=False)\n"
                   "meshio.write(d + '/b.stl', m, binary=True)\n"
                   "meshio.write(d + '/c.obj', m)\n"
                   "meshio.write(d + '/d.off', m)\n"
                   "meshio.write(d + '/e.ply', m, binary=False)\n"
                   "meshio.write(d + '/f.ply', m, binary=True)\n"
                   "np.savetxt(d + '/tri.txt', p[t].reshape(-1, 3))\n");
  std::string out;
  ASSERT_EQ(test::run_command("/usr/bin/python3 " + script + " " + dir.string(), &out), 0) << out;
  std::vector<Vec3> expected;
  {
    std::ifstream in(dir / "tri.txt");
    double x, y, z;
    while (in >> x >> y >> z) expected.emplace_back(x, y, z);
  }
  ASSERT_EQ(expected.size(), 36u);
  for (const char* name : {"a.stl", "b.stl", "c.obj", "d.off", "e.ply", "f.ply"}) {
    const RawMesh r = read_triangle_mesh_file(dir / name);
    ASSERT_EQ(r.triangles.size(), 12u) << name;
    for (std::size_t t = 0; t < 12; ++t)
      for (int k = 0; k < 3; ++k) EXPECT_LE((r.points[r.triangles[t][k]] - expected[3 * t + k]).norm(), 1e-6) << name;
  }
}

}  // namespace
}  // namespace hexembed
