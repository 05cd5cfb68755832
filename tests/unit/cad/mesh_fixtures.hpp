#pragma once
/// @file mesh_fixtures.hpp
/// Triangle meshes generated in code for the cad tests (cube, cube with a cavity, icosphere, prism,
/// hip roof) and small writers of every triangle-mesh format the readers accept. The writers are
/// written from the format descriptions, apart from the readers under test.

#include "hexembed/brep/brep.hpp"

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace hexembed::test {

/// A triangle soup or indexed mesh.
struct TestMesh {
  std::vector<Vec3> points;
  std::vector<Triangle> triangles;
  std::vector<Index> groups;  // empty or one per triangle
};

/// Appends `b` to `a` (indices shifted).
inline void append(TestMesh& a, const TestMesh& b) {
  const auto off = static_cast<Index>(a.points.size());
  a.points.insert(a.points.end(), b.points.begin(), b.points.end());
  for (Triangle t : b.triangles) a.triangles.push_back({t[0] + off, t[1] + off, t[2] + off});
  a.groups.insert(a.groups.end(), b.groups.begin(), b.groups.end());
}

/// Axis-aligned cube [lo, lo + size]^3 as 8 points and 12 outward triangles.
inline TestMesh cube(const Vec3& lo = Vec3::Zero(), double size = 1.0) {
  TestMesh m;
  for (int k = 0; k < 8; ++k)
    m.points.push_back(lo + size * Vec3(k & 1, (k >> 1) & 1, (k >> 2) & 1));
  // Quads (counter-clockwise seen from outside), each split into two triangles.
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    m.triangles.push_back({q[0], q[1], q[2]});
    m.triangles.push_back({q[0], q[2], q[3]});
  }
  return m;
}

/// Reverses every triangle.
inline TestMesh flipped(TestMesh m) {
  for (Triangle& t : m.triangles) std::swap(t[1], t[2]);
  return m;
}

/// Unit icosphere about `centre`, `levels` subdivisions of the icosahedron (20 * 4^levels triangles).
inline TestMesh icosphere(int levels, const Vec3& centre = Vec3::Zero(), double radius = 1.0) {
  TestMesh m;
  const double g = (1.0 + std::sqrt(5.0)) / 2.0;
  const double v[12][3] = {{-1, g, 0}, {1, g, 0}, {-1, -g, 0}, {1, -g, 0}, {0, -1, g}, {0, 1, g},
                           {0, -1, -g}, {0, 1, -g}, {g, 0, -1}, {g, 0, 1}, {-g, 0, -1}, {-g, 0, 1}};
  for (const auto& p : v) m.points.push_back(Vec3(p[0], p[1], p[2]).normalized());
  m.triangles = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                 {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                 {3, 8, 9},  {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<Index, Index>, Index> mid;
    auto midpoint = [&](Index a, Index b) {
      const auto key = std::minmax(a, b);
      const auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      m.points.push_back((m.points[a] + m.points[b]).normalized());
      const auto id = static_cast<Index>(m.points.size() - 1);
      mid.emplace(key, id);
      return id;
    };
    std::vector<Triangle> next;
    for (const Triangle& t : m.triangles) {
      const Index a = midpoint(t[0], t[1]), b = midpoint(t[1], t[2]), c = midpoint(t[2], t[0]);
      next.push_back({t[0], a, c});
      next.push_back({t[1], b, a});
      next.push_back({t[2], c, b});
      next.push_back({a, b, c});
    }
    m.triangles = std::move(next);
  }
  for (Vec3& p : m.points) p = centre + radius * p;
  return m;
}

/// A prism over a regular n-gon (radius 1, height h): sides split into two triangles, caps fanned
/// about a centre point. Adjacent sides meet at 360/n degrees, the caps at 90.
inline TestMesh prism(int n, double height = 1.0) {
  TestMesh m;
  for (int z = 0; z < 2; ++z)
    for (int i = 0; i < n; ++i) {
      const double a = 2.0 * M_PI * i / n;
      m.points.emplace_back(std::cos(a), std::sin(a), z * height);
    }
  const Index cb = 2 * n, ct = 2 * n + 1;
  m.points.emplace_back(0, 0, 0);
  m.points.emplace_back(0, 0, height);
  for (Index i = 0; i < n; ++i) {
    const Index j = (i + 1) % n;
    m.triangles.push_back({i, j, n + j});
    m.triangles.push_back({i, n + j, n + i});
    m.triangles.push_back({cb, j, i});
    m.triangles.push_back({ct, n + i, n + j});
  }
  return m;
}

/// A hip roof over the rectangle [-7.6, 7.6] x [-1, 1] with its ridge from (-1, 0, H) to (1, 0, H),
/// H = tan 30 deg: the long roof faces slope 30 deg (the ridge turns by 60 deg), the end faces
/// 5 deg, so a hip edge turns by acos(cos 30 cos 5) = 30.4 deg and a base edge by 150 or 175 deg.
inline TestMesh hip_roof() {
  TestMesh m;
  const double h = std::tan(M_PI / 6.0), l = 1.0 + h / std::tan(5.0 * M_PI / 180.0);
  m.points = {{-l, -1, 0}, {l, -1, 0}, {l, 1, 0}, {-l, 1, 0}, {-1, 0, h}, {1, 0, h}};
  m.triangles = {{0, 2, 1}, {0, 3, 2},                   // base, facing down
                 {0, 1, 5}, {0, 5, 4}, {2, 3, 4}, {2, 4, 5},  // long roof faces
                 {1, 2, 5}, {3, 0, 4}};                 // end faces
  return m;
}

/// One outward triangle normal (unnormalised).
inline Vec3 tri_normal(const TestMesh& m, Index t) {
  const Triangle& tr = m.triangles[t];
  return (m.points[tr[1]] - m.points[tr[0]]).cross(m.points[tr[2]] - m.points[tr[0]]);
}

// ---- Writers --------------------------------------------------------------------------------------

inline void write_text(const std::filesystem::path& p, const std::string& s) {
  std::ofstream out(p, std::ios::binary);
  out << s;
}

inline std::string fmt_double(double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.17g", v);
  return buf;
}

inline std::string stl_ascii(const TestMesh& m) {
  std::string s = "solid test\n";
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    const Vec3 n = tri_normal(m, static_cast<Index>(t)).normalized();
    s += "  facet normal " + fmt_double(n.x()) + " " + fmt_double(n.y()) + " " + fmt_double(n.z()) + "\n    outer loop\n";
    for (const Index i : m.triangles[t]) {
      const Vec3& p = m.points[i];
      s += "      vertex " + fmt_double(p.x()) + " " + fmt_double(p.y()) + " " + fmt_double(p.z()) + "\n";
    }
    s += "    endloop\n  endfacet\n";
  }
  return s + "endsolid test\n";
}

template <class T>
void put_le(std::string& s, T v) {
  auto bits = std::bit_cast<std::array<char, sizeof(T)>>(v);
  if constexpr (std::endian::native == std::endian::big) std::reverse(bits.begin(), bits.end());
  s.append(bits.data(), bits.size());
}

template <class T>
void put_be(std::string& s, T v) {
  auto bits = std::bit_cast<std::array<char, sizeof(T)>>(v);
  if constexpr (std::endian::native == std::endian::little) std::reverse(bits.begin(), bits.end());
  s.append(bits.data(), bits.size());
}

/// Binary STL; `header` is padded with NULs to 80 bytes (it may start with "solid").
inline std::string stl_binary(const TestMesh& m, const std::string& header = "binary test") {
  std::string s = header.substr(0, 80);
  s.resize(80, '\0');
  put_le(s, static_cast<std::uint32_t>(m.triangles.size()));
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    const Vec3 n = tri_normal(m, static_cast<Index>(t)).normalized();
    for (int k = 0; k < 3; ++k) put_le(s, static_cast<float>(n[k]));
    for (const Index i : m.triangles[t])
      for (int k = 0; k < 3; ++k) put_le(s, static_cast<float>(m.points[i][k]));
    put_le(s, static_cast<std::uint16_t>(0));
  }
  return s;
}

/// OBJ with 1-based indices; `style` 0: "f 1 2 3", 1: "f 1/1/1", 2: "f 1//1", 3: negative indices
/// (all vertices first, so -n counts back from the end). Groups become "g group_<id>" lines.
inline std::string obj_text(const TestMesh& m, int style = 0) {
  std::string s = "# test OBJ\n";
  for (const Vec3& p : m.points) s += "v " + fmt_double(p.x()) + " " + fmt_double(p.y()) + " " + fmt_double(p.z()) + "\n";
  s += "vt 0 0\nvn 0 0 1\n";
  Index group = -2;
  const auto nv = static_cast<long>(m.points.size());
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    if (!m.groups.empty() && m.groups[t] != group) {
      group = m.groups[t];
      s += "g group_" + std::to_string(group) + "\n";
    }
    s += "f";
    for (const Index i : m.triangles[t]) {
      const long one = i + 1;
      switch (style) {
        case 1: s += " " + std::to_string(one) + "/1/1"; break;
        case 2: s += " " + std::to_string(one) + "//1"; break;
        case 3: s += " " + std::to_string(one - nv - 1); break;
        default: s += " " + std::to_string(one); break;
      }
    }
    s += "\n";
  }
  return s;
}

inline std::string off_text(const TestMesh& m) {
  std::string s = "OFF\n# a comment\n" + std::to_string(m.points.size()) + " " + std::to_string(m.triangles.size()) + " 0\n";
  for (const Vec3& p : m.points) s += fmt_double(p.x()) + " " + fmt_double(p.y()) + " " + fmt_double(p.z()) + "\n";
  for (const Triangle& t : m.triangles)
    s += "3 " + std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) + "\n";
  return s;
}

/// PLY. `encoding`: "ascii", "binary_little_endian", "binary_big_endian". Vertices carry x y z
/// (float or double) plus a float normal and a uchar colour; faces a list (uchar or int counts, int
/// or uint indices) and a trailing int; an "edge" element with 0 records is declared too.
inline std::string ply_text(const TestMesh& m, const std::string& encoding, bool doubles = false, bool int_counts = false,
                            bool uint_indices = false) {
  std::string s = "ply\nformat " + encoding + " 1.0\ncomment written by the tests\n";
  s += "element vertex " + std::to_string(m.points.size()) + "\n";
  const char* ct = doubles ? "double" : "float";
  s += std::string("property ") + ct + " x\nproperty " + ct + " y\nproperty " + ct + " z\n";
  s += "property float nx\nproperty float ny\nproperty float nz\nproperty uchar red\n";
  s += "element face " + std::to_string(m.triangles.size()) + "\n";
  s += std::string("property list ") + (int_counts ? "int" : "uchar") + " " + (uint_indices ? "uint" : "int") +
       " vertex_indices\nproperty int flags\n";
  s += "element edge 0\nproperty int vertex1\nproperty int vertex2\nend_header\n";
  const bool ascii = encoding == "ascii", be = encoding == "binary_big_endian";
  auto put = [&](auto v) {
    if (be) {
      put_be(s, v);
    } else {
      put_le(s, v);
    }
  };
  for (const Vec3& p : m.points) {
    if (ascii) {
      s += fmt_double(p.x()) + " " + fmt_double(p.y()) + " " + fmt_double(p.z()) + " 0 0 1 255\n";
      continue;
    }
    for (int k = 0; k < 3; ++k) {
      if (doubles) {
        put(p[k]);
      } else {
        put(static_cast<float>(p[k]));
      }
    }
    for (int k = 0; k < 3; ++k) put(0.5f);
    put(static_cast<std::uint8_t>(255));
  }
  for (const Triangle& t : m.triangles) {
    if (ascii) {
      s += "3 " + std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) + " 7\n";
      continue;
    }
    if (int_counts) {
      put(static_cast<std::int32_t>(3));
    } else {
      put(static_cast<std::uint8_t>(3));
    }
    for (const Index i : t) {
      if (uint_indices) {
        put(static_cast<std::uint32_t>(i));
      } else {
        put(static_cast<std::int32_t>(i));
      }
    }
    put(static_cast<std::int32_t>(7));
  }
  return s;
}

/// Every format/encoding the readers accept, as (file name suffix, content).
inline std::vector<std::pair<std::string, std::string>> all_encodings(const TestMesh& m) {
  return {{"ascii.stl", stl_ascii(m)},
          {"binary.stl", stl_binary(m)},
          {"binary_solid.stl", stl_binary(m, "solid but binary")},
          {"plain.obj", obj_text(m, 0)},
          {"slashes.obj", obj_text(m, 1)},
          {"negative.obj", obj_text(m, 3)},
          {"mesh.off", off_text(m)},
          {"ascii.ply", ply_text(m, "ascii")},
          {"le.ply", ply_text(m, "binary_little_endian")},
          {"be_double.ply", ply_text(m, "binary_big_endian", true, true, true)}};
}

}  // namespace hexembed::test
