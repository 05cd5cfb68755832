#include "hexembed/cad/mesh_readers.hpp"

#include "hexembed/core/errors.hpp"

#include <algorithm>
#include <bit>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <system_error>

namespace hexembed {

namespace {

constexpr std::int64_t kMaxCount = std::numeric_limits<Index>::max() - 1;

[[noreturn]] void fail(const std::string& source, const std::string& where, const std::string& what) {
  throw InvalidInput(source + ": " + (where.empty() ? std::string() : where + ": ") + what);
}

std::string line_at(std::int64_t line) { return "line " + std::to_string(line); }
std::string offset_at(std::size_t offset) { return "byte offset " + std::to_string(offset); }

/// A token shortened for a message (garbage can be long or binary).
std::string shown(std::string_view t) {
  std::string s;
  for (char c : t.substr(0, 40)) s += (static_cast<unsigned char>(c) < 32 || static_cast<unsigned char>(c) > 126) ? '?' : c;
  if (t.size() > 40) s += "...";
  return "'" + s + "'";
}

/// A number for a message: integers without decimals.
std::string num_str(double v) {
  if (std::isfinite(v) && v == std::floor(v) && std::fabs(v) < 1e15) return std::to_string(static_cast<long long>(v));
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%g", v);
  return buf;
}

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const auto x = static_cast<unsigned char>(a[i]), y = static_cast<unsigned char>(b[i]);
    if (std::tolower(x) != std::tolower(y)) return false;
  }
  return true;
}

/// Parses a whole token as a double (a leading '+' allowed; "nan"/"inf" parse and are checked later).
bool parse_double(std::string_view t, double& out) {
  const char* b = t.data();
  const char* e = b + t.size();
  if (b != e && *b == '+') {
    ++b;
    if (b != e && (*b == '-' || *b == '+')) return false;
  }
  if (b == e) return false;
  const auto r = std::from_chars(b, e, out);
  if (r.ptr != e) return false;
  if (r.ec == std::errc()) return true;
  if (r.ec == std::errc::result_out_of_range) {  // under- or overflow: strtod gives 0 or HUGE_VAL
    char buf[128];
    if (t.size() >= sizeof(buf)) return false;
    std::memcpy(buf, t.data(), t.size());
    buf[t.size()] = '\0';
    out = std::strtod(buf, nullptr);
    return true;
  }
  return false;
}

/// Parses a whole token as a signed integer.
bool parse_int(std::string_view t, std::int64_t& out) {
  const char* b = t.data();
  const char* e = b + t.size();
  if (b != e && *b == '+') ++b;
  if (b == e) return false;
  const auto r = std::from_chars(b, e, out);
  return r.ec == std::errc() && r.ptr == e;
}

bool finite3(const Vec3& p) { return std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z()); }

/// Splits a buffer into lines (without the '\n' and a trailing '\r'), counting them from 1.
class LineReader {
 public:
  explicit LineReader(std::string_view data, std::size_t start = 0, std::int64_t first_line = 1)
      : data_(data), pos_(start), line_(first_line - 1) {}
  /// Next line into `line`; false at the end of the data.
  bool next(std::string_view& line) {
    if (pos_ >= data_.size()) return false;
    const char* b = data_.data() + pos_;
    const void* nl = std::memchr(b, '\n', data_.size() - pos_);
    const std::size_t len = nl ? static_cast<std::size_t>(static_cast<const char*>(nl) - b) : data_.size() - pos_;
    line = std::string_view(b, len);
    pos_ += len + (nl ? 1 : 0);
    ++line_;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    return true;
  }
  [[nodiscard]] std::int64_t line_number() const { return line_; }
  [[nodiscard]] std::size_t position() const { return pos_; }

 private:
  std::string_view data_;
  std::size_t pos_;
  std::int64_t line_;
};

/// Next whitespace-delimited token of `s` (consumed from the front); empty at the end.
std::string_view next_word(std::string_view& s) {
  std::size_t i = 0;
  while (i < s.size() && is_space(s[i])) ++i;
  std::size_t j = i;
  while (j < s.size() && !is_space(s[j])) ++j;
  const std::string_view w = s.substr(i, j - i);
  s.remove_prefix(j);
  return w;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

/// Whitespace-delimited tokens across lines, with the line number of the last token.
class TokenStream {
 public:
  explicit TokenStream(std::string_view data, std::size_t start = 0, std::int64_t first_line = 1)
      : data_(data), pos_(start), line_(first_line), token_line_(first_line) {}
  /// Next token; empty at the end of the data.
  std::string_view next() {
    const std::size_t n = data_.size();
    while (pos_ < n) {
      const char c = data_[pos_];
      if (c == '\n') {
        ++line_;
      } else if (!is_space(c)) {
        break;
      }
      ++pos_;
    }
    const std::size_t b = pos_;
    while (pos_ < n && data_[pos_] != '\n' && !is_space(data_[pos_])) ++pos_;
    if (pos_ > b) token_line_ = line_;
    return data_.substr(b, pos_ - b);
  }
  /// Skips to the start of the next line.
  void skip_line() {
    while (pos_ < data_.size() && data_[pos_] != '\n') ++pos_;
  }
  /// The line of the last token returned (the last line with a token at the end of the data).
  [[nodiscard]] std::int64_t line() const { return token_line_; }

 private:
  std::string_view data_;
  std::size_t pos_;
  std::int64_t line_;
  std::int64_t token_line_ = 1;
};

/// Appends the fan triangulation of polygon `corners` (already 0-based and checked).
void add_fan(RawMesh& mesh, const Index* corners, std::size_t n, Index group, std::vector<Index>* groups,
             const std::string& source, const std::string& where) {
  if (mesh.triangles.size() + n > static_cast<std::size_t>(kMaxCount)) fail(source, where, "too many triangles");
  for (std::size_t k = 1; k + 1 < n; ++k) {
    mesh.triangles.push_back({corners[0], corners[k], corners[k + 1]});
    if (groups) groups->push_back(group);
  }
}

// ---------------------------------------------------------------------------------------------
// STL

std::uint32_t load_u32_le(const char* p) {
  std::uint32_t v = 0;
  std::memcpy(&v, p, 4);
  if constexpr (std::endian::native == std::endian::big) v = __builtin_bswap32(v);
  return v;
}

float load_f32_le(const char* p) { return std::bit_cast<float>(load_u32_le(p)); }

/// ASCII STL: starts with "solid" and has no NUL byte in its first kilobyte (binary headers that start
/// with "solid" are padded with NULs, and float data has NULs almost surely).
bool starts_with_solid(std::string_view data) {
  if (data.substr(0, 1024).find('\0') != std::string_view::npos) return false;
  std::size_t i = 0;
  while (i < data.size() && (is_space(data[i]) || data[i] == '\n')) ++i;
  return data.size() - i >= 5 && iequals(data.substr(i, 5), "solid");
}

RawMesh read_stl_binary(std::string_view data, const std::string& source) {
  RawMesh mesh;
  mesh.format = "STL";
  mesh.encoding = "binary";
  if (data.size() < 84)
    fail(source, "", "not an STL file: " + std::to_string(data.size()) +
                         " bytes is too short for a binary STL (84-byte header) and it does not start with 'solid'");
  const std::uint64_t n = load_u32_le(data.data() + 80);
  const std::uint64_t need = 84 + 50 * n;
  if (data.size() < need)
    fail(source, "", "truncated binary STL: the header announces " + std::to_string(n) + " triangles (" +
                         std::to_string(need) + " bytes) but the file has " + std::to_string(data.size()) + " bytes");
  if (n > static_cast<std::uint64_t>(kMaxCount) / 3) fail(source, "", "too many triangles");
  if (data.size() > need)
    mesh.warnings.push_back(std::to_string(data.size() - need) + " bytes after the last triangle were ignored");
  mesh.points.resize(3 * n);
  mesh.triangles.resize(n);
  for (std::uint64_t t = 0; t < n; ++t) {
    const char* rec = data.data() + 84 + 50 * t;
    for (int k = 0; k < 3; ++k) {
      const char* p = rec + 12 + 12 * k;
      const Vec3 q(load_f32_le(p), load_f32_le(p + 4), load_f32_le(p + 8));
      if (!finite3(q))
        fail(source, offset_at(static_cast<std::size_t>(p - data.data())),
             "triangle " + std::to_string(t) + " has a non-finite coordinate");
      mesh.points[3 * t + k] = q;
    }
    const auto i = static_cast<Index>(3 * t);
    mesh.triangles[t] = {i, i + 1, i + 2};
  }
  return mesh;
}

RawMesh read_stl_ascii(std::string_view data, const std::string& source) {
  RawMesh mesh;
  mesh.format = "STL";
  mesh.encoding = "ascii";
  TokenStream ts(data);
  auto where = [&] { return line_at(ts.line()); };
  auto expect = [&](std::string_view word) {
    const std::string_view t = ts.next();
    if (t.empty()) fail(source, where(), "the file ends where '" + std::string(word) + "' was expected");
    if (!iequals(t, word)) fail(source, where(), "expected '" + std::string(word) + "', found " + shown(t));
  };
  auto number = [&](const char* what) {
    const std::string_view t = ts.next();
    double v = 0.0;
    if (t.empty()) fail(source, where(), std::string("the file ends inside a ") + what);
    if (!parse_double(t, v)) fail(source, where(), std::string("expected a number in a ") + what + ", found " + shown(t));
    return v;
  };
  std::vector<Index> corners;
  bool in_solid = false;
  for (;;) {
    const std::string_view t = ts.next();
    if (t.empty()) break;
    if (iequals(t, "solid")) {
      in_solid = true;
      ts.skip_line();  // the solid's name
    } else if (iequals(t, "endsolid")) {
      if (!in_solid) fail(source, where(), "'endsolid' without 'solid'");
      in_solid = false;
      ts.skip_line();
    } else if (iequals(t, "facet")) {
      if (!in_solid) fail(source, where(), "'facet' outside of a 'solid'");
      expect("normal");
      for (int k = 0; k < 3; ++k) number("facet normal");  // ignored: the orientation comes from the corners
      expect("outer");
      expect("loop");
      corners.clear();
      for (;;) {
        const std::string_view w = ts.next();
        if (w.empty()) fail(source, where(), "the file ends inside a facet");
        if (iequals(w, "endloop")) break;
        if (!iequals(w, "vertex")) fail(source, where(), "expected 'vertex' or 'endloop', found " + shown(w));
        Vec3 p;
        for (int k = 0; k < 3; ++k) p[k] = number("vertex");
        if (!finite3(p)) fail(source, where(), "non-finite vertex coordinate");
        if (mesh.points.size() >= static_cast<std::size_t>(kMaxCount)) fail(source, where(), "too many vertices");
        corners.push_back(static_cast<Index>(mesh.points.size()));
        mesh.points.push_back(p);
      }
      if (corners.size() < 3)
        fail(source, where(), "a facet with " + std::to_string(corners.size()) + " vertices (at least 3 needed)");
      expect("endfacet");
      add_fan(mesh, corners.data(), corners.size(), 0, nullptr, source, where());
    } else {
      fail(source, where(), "expected 'facet', 'solid' or 'endsolid', found " + shown(t));
    }
  }
  if (in_solid) fail(source, where(), "the file ends before 'endsolid'");
  return mesh;
}

// ---------------------------------------------------------------------------------------------
// PLY

enum class PlyType : std::uint8_t { I8, U8, I16, U16, I32, U32, F32, F64 };

bool ply_type(std::string_view name, PlyType& t) {
  static const std::pair<const char*, PlyType> table[] = {
      {"char", PlyType::I8},     {"int8", PlyType::I8},    {"uchar", PlyType::U8},   {"uint8", PlyType::U8},
      {"short", PlyType::I16},   {"int16", PlyType::I16},  {"ushort", PlyType::U16}, {"uint16", PlyType::U16},
      {"int", PlyType::I32},     {"int32", PlyType::I32},  {"uint", PlyType::U32},   {"uint32", PlyType::U32},
      {"float", PlyType::F32},   {"float32", PlyType::F32}, {"double", PlyType::F64}, {"float64", PlyType::F64}};
  for (const auto& [n, v] : table)
    if (name == n) {
      t = v;
      return true;
    }
  return false;
}

std::size_t ply_size(PlyType t) {
  switch (t) {
    case PlyType::I8:
    case PlyType::U8: return 1;
    case PlyType::I16:
    case PlyType::U16: return 2;
    case PlyType::I32:
    case PlyType::U32:
    case PlyType::F32: return 4;
    case PlyType::F64: return 8;
  }
  return 1;
}

bool ply_is_float(PlyType t) { return t == PlyType::F32 || t == PlyType::F64; }

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::F32;
  bool list = false;
  PlyType count_type = PlyType::U8;
};

struct PlyElement {
  std::string name;
  std::int64_t count = 0;
  std::vector<PlyProperty> properties;
  std::int64_t header_line = 0;
};

/// Reads binary PLY scalars with bounds checks and the file's byte order.
class BinaryReader {
 public:
  BinaryReader(std::string_view data, std::size_t pos, bool big_endian, const std::string& source)
      : data_(data), pos_(pos), swap_(big_endian != (std::endian::native == std::endian::big)), source_(source) {}

  [[nodiscard]] std::size_t position() const { return pos_; }
  [[nodiscard]] std::size_t remaining() const { return data_.size() - pos_; }

  /// Reads one scalar as a double (integers exactly up to 2^53).
  double read(PlyType t, const char* what) {
    const std::size_t n = ply_size(t);
    if (remaining() < n)
      fail(source_, offset_at(pos_), std::string("the file ends inside ") + what);
    unsigned char b[8];
    std::memcpy(b, data_.data() + pos_, n);
    if (swap_) std::reverse(b, b + n);
    pos_ += n;
    switch (t) {
      case PlyType::I8: return static_cast<std::int8_t>(b[0]);
      case PlyType::U8: return b[0];
      case PlyType::I16: {
        std::int16_t v;
        std::memcpy(&v, b, 2);
        return v;
      }
      case PlyType::U16: {
        std::uint16_t v;
        std::memcpy(&v, b, 2);
        return v;
      }
      case PlyType::I32: {
        std::int32_t v;
        std::memcpy(&v, b, 4);
        return v;
      }
      case PlyType::U32: {
        std::uint32_t v;
        std::memcpy(&v, b, 4);
        return v;
      }
      case PlyType::F32: {
        float v;
        std::memcpy(&v, b, 4);
        return v;
      }
      case PlyType::F64: {
        double v;
        std::memcpy(&v, b, 8);
        return v;
      }
    }
    return 0.0;
  }

  void skip(std::size_t n, const char* what) {
    if (remaining() < n) fail(source_, offset_at(pos_), std::string("the file ends inside ") + what);
    pos_ += n;
  }

 private:
  std::string_view data_;
  std::size_t pos_;
  bool swap_;
  const std::string& source_;
};

/// A list count or index read as a double: must be a non-negative integer below `limit`.
bool valid_index(double v, std::int64_t limit) { return v >= 0.0 && v < static_cast<double>(limit) && v == std::floor(v); }

}  // namespace

// -------------------------------------------------------------------------------------------------
// Files

std::string read_file_bytes(const std::filesystem::path& path) {
  const std::string name = path.string();
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw IOError(name + ": is a directory, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IOError(name + ": cannot open the file (" + std::strerror(errno) + ")");
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) throw IOError(name + ": cannot read the file size");
  in.seekg(0, std::ios::beg);
  std::string bytes(static_cast<std::size_t>(size), '\0');
  if (size > 0 && !in.read(bytes.data(), size)) throw IOError(name + ": read error");
  return bytes;
}

std::vector<std::string> triangle_mesh_extensions() { return {".stl", ".obj", ".off", ".ply"}; }

RawMesh read_triangle_mesh_file(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".stl") return read_stl(path);
  if (ext == ".obj") return read_obj(path);
  if (ext == ".off") return read_off(path);
  if (ext == ".ply") return read_ply(path);
  throw InvalidInput(path.string() + ": not a triangle-mesh extension '" + ext + "' (known: .stl, .obj, .off, .ply)");
}

RawMesh read_stl(const std::filesystem::path& path) { return read_stl(read_file_bytes(path), path.string()); }
RawMesh read_obj(const std::filesystem::path& path) { return read_obj(read_file_bytes(path), path.string()); }
RawMesh read_off(const std::filesystem::path& path) { return read_off(read_file_bytes(path), path.string()); }
RawMesh read_ply(const std::filesystem::path& path) { return read_ply(read_file_bytes(path), path.string()); }

// -------------------------------------------------------------------------------------------------
// STL

RawMesh read_stl(std::string_view data, const std::string& source) {
  // Binary when the size matches the header's count exactly (binary files may start with "solid").
  if (data.size() >= 84) {
    const std::uint64_t n = load_u32_le(data.data() + 80);
    if (84 + 50 * n == data.size()) return read_stl_binary(data, source);
  }
  if (starts_with_solid(data)) return read_stl_ascii(data, source);
  return read_stl_binary(data, source);
}

// -------------------------------------------------------------------------------------------------
// OBJ

RawMesh read_obj(std::string_view data, const std::string& source) {
  RawMesh mesh;
  mesh.format = "OBJ";
  mesh.encoding = "ascii";
  LineReader lines(data);
  std::string_view line;
  std::string object, group, material;  // current o, g, usemtl
  std::map<std::string, Index> group_ids;
  Index current_group = kNone;
  bool group_dirty = true;
  std::vector<Index> corners;
  std::vector<Index> groups;
  while (lines.next(line)) {
    if (const auto hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
    std::string_view rest = line;
    const std::string_view key = next_word(rest);
    if (key.empty()) continue;
    if (key == "v") {
      Vec3 p;
      for (int k = 0; k < 3; ++k) {
        const std::string_view t = next_word(rest);
        if (t.empty()) fail(source, line_at(lines.line_number()), "a vertex needs 3 coordinates");
        if (!parse_double(t, p[k]))
          fail(source, line_at(lines.line_number()), "expected a coordinate, found " + shown(t));
      }
      if (!finite3(p)) fail(source, line_at(lines.line_number()), "non-finite vertex coordinate");
      if (mesh.points.size() >= static_cast<std::size_t>(kMaxCount))
        fail(source, line_at(lines.line_number()), "too many vertices");
      mesh.points.push_back(p);
    } else if (key == "f") {
      corners.clear();
      const auto count = static_cast<std::int64_t>(mesh.points.size());
      for (std::string_view t = next_word(rest); !t.empty(); t = next_word(rest)) {
        const std::string_view num = t.substr(0, t.find('/'));
        std::int64_t i = 0;
        if (!parse_int(num, i)) fail(source, line_at(lines.line_number()), "expected a vertex index, found " + shown(t));
        const std::int64_t j = i < 0 ? count + i : i - 1;
        if (i == 0 || j < 0 || j >= count)
          fail(source, line_at(lines.line_number()),
               "vertex index " + std::to_string(i) + " is out of range (" + std::to_string(count) +
                   " vertices defined so far)");
        corners.push_back(static_cast<Index>(j));
      }
      if (corners.size() < 3)
        fail(source, line_at(lines.line_number()),
             "a face with " + std::to_string(corners.size()) + " vertices (at least 3 needed)");
      if (group_dirty) {
        const std::string k = object + '\x1f' + group + '\x1f' + material;
        const auto [it, inserted] = group_ids.emplace(k, static_cast<Index>(group_ids.size()));
        if (inserted) {
          std::string name;
          for (const std::string* part : {&object, &group, &material})
            if (!part->empty()) name += (name.empty() ? "" : "/") + *part;
          mesh.group_names.push_back(name);
        }
        current_group = it->second;
        group_dirty = false;
      }
      add_fan(mesh, corners.data(), corners.size(), current_group, &groups, source, line_at(lines.line_number()));
    } else if (key == "o" || key == "g" || key == "usemtl") {
      std::string name(trim(rest));
      std::string& slot = key == "o" ? object : key == "g" ? group : material;
      if (slot != name) {
        slot = std::move(name);
        group_dirty = true;
      }
    }
    // Anything else (vt, vn, vp, s, l, p, mtllib, ...) carries nothing the B-Rep needs.
  }
  if (mesh.group_names.size() >= 2) {
    mesh.groups = std::move(groups);
  } else {
    mesh.group_names.clear();
  }
  return mesh;
}

// -------------------------------------------------------------------------------------------------
// OFF

RawMesh read_off(std::string_view data, const std::string& source) {
  RawMesh mesh;
  mesh.format = "OFF";
  mesh.encoding = "ascii";
  LineReader lines(data);
  // Next line with content (comments removed), false at the end.
  auto content_line = [&](std::string_view& out) {
    std::string_view l;
    while (lines.next(l)) {
      if (const auto hash = l.find('#'); hash != std::string_view::npos) l = l.substr(0, hash);
      l = trim(l);
      if (!l.empty()) {
        out = l;
        return true;
      }
    }
    return false;
  };
  auto where = [&] { return line_at(lines.line_number()); };

  // 1. Header keyword ([ST][C][N]OFF; optional in the format) and the counts (maybe on the same line).
  std::string_view line;
  if (!content_line(line)) fail(source, "", "no OFF header");
  std::string_view rest = line;
  std::string_view first = next_word(rest);
  std::int64_t dummy = 0;
  if (!parse_int(first, dummy)) {
    if (first.size() < 3 || first.substr(first.size() - 3) != "OFF" || first.find_first_of("4n") != std::string_view::npos)
      fail(source, where(), "not an OFF file: the header is " + shown(first));
    std::string_view peek = rest;
    if (next_word(peek) == "BINARY") fail(source, where(), "binary OFF is not supported");
    if (trim(rest).empty() && !content_line(rest)) fail(source, where(), "the file ends before the counts");
  } else {
    rest = line;
  }
  std::int64_t counts[3] = {0, 0, 0};
  for (int k = 0; k < 2; ++k) {
    const std::string_view t = next_word(rest);
    if (!parse_int(t, counts[k]) || counts[k] < 0 || counts[k] > kMaxCount)
      fail(source, where(), "expected the vertex and face counts, found " + shown(t));
  }
  const std::int64_t nv = counts[0], nf = counts[1];
  // A vertex line has at least 6 bytes ("0 0 0\n"), a face line 8: bound reservations by the data size.
  mesh.points.reserve(static_cast<std::size_t>(std::min<std::int64_t>(nv, static_cast<std::int64_t>(data.size() / 6))));
  mesh.triangles.reserve(static_cast<std::size_t>(std::min<std::int64_t>(nf, static_cast<std::int64_t>(data.size() / 8))));

  // 2. Vertices: the first three numbers of each line.
  for (std::int64_t v = 0; v < nv; ++v) {
    if (!content_line(line))
      fail(source, where(), "the file ends after " + std::to_string(v) + " of " + std::to_string(nv) + " vertices");
    rest = line;
    Vec3 p;
    for (int k = 0; k < 3; ++k) {
      const std::string_view t = next_word(rest);
      if (!parse_double(t, p[k]))
        fail(source, where(), "expected a coordinate of vertex " + std::to_string(v) + ", found " + shown(t));
    }
    if (!finite3(p)) fail(source, where(), "vertex " + std::to_string(v) + " has a non-finite coordinate");
    mesh.points.push_back(p);
  }

  // 3. Faces: count, indices, anything after (a colour) ignored.
  std::vector<Index> corners;
  for (std::int64_t f = 0; f < nf; ++f) {
    if (!content_line(line))
      fail(source, where(), "the file ends after " + std::to_string(f) + " of " + std::to_string(nf) + " faces");
    rest = line;
    std::int64_t n = 0;
    const std::string_view t = next_word(rest);
    if (!parse_int(t, n)) fail(source, where(), "expected the corner count of face " + std::to_string(f) + ", found " + shown(t));
    if (n < 3 || n > static_cast<std::int64_t>(line.size()))
      fail(source, where(), "face " + std::to_string(f) + " has " + std::to_string(n) + " corners (at least 3 needed)");
    corners.clear();
    for (std::int64_t k = 0; k < n; ++k) {
      const std::string_view w = next_word(rest);
      std::int64_t i = 0;
      if (!parse_int(w, i)) fail(source, where(), "expected a vertex index of face " + std::to_string(f) + ", found " + shown(w));
      if (i < 0 || i >= nv)
        fail(source, where(), "vertex index " + std::to_string(i) + " is out of range (" + std::to_string(nv) + " vertices)");
      corners.push_back(static_cast<Index>(i));
    }
    add_fan(mesh, corners.data(), corners.size(), 0, nullptr, source, where());
  }
  return mesh;
}

// -------------------------------------------------------------------------------------------------
// PLY

RawMesh read_ply(std::string_view data, const std::string& source) {
  RawMesh mesh;
  mesh.format = "PLY";

  // 1. Header: magic, format, elements with their properties, end_header.
  LineReader lines(data);
  std::string_view line;
  if (!lines.next(line) || trim(line) != "ply") fail(source, line_at(1), "not a PLY file (no 'ply' magic line)");
  std::string format;
  std::vector<PlyElement> elements;
  bool ended = false;
  while (lines.next(line)) {
    const std::string where = line_at(lines.line_number());
    std::string_view rest = line;
    const std::string_view key = next_word(rest);
    if (key.empty() || key == "comment" || key == "obj_info") continue;
    if (key == "end_header") {
      ended = true;
      break;
    }
    if (key == "format") {
      format = std::string(next_word(rest));
      if (format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian")
        fail(source, where, "unknown PLY format " + shown(format));
    } else if (key == "element") {
      PlyElement e;
      e.name = std::string(next_word(rest));
      const std::string_view c = next_word(rest);
      if (e.name.empty() || !parse_int(c, e.count) || e.count < 0 || e.count > kMaxCount)
        fail(source, where, "bad element line " + shown(line));
      e.header_line = lines.line_number();
      elements.push_back(std::move(e));
    } else if (key == "property") {
      if (elements.empty()) fail(source, where, "a property before any element");
      PlyProperty p;
      std::string_view t = next_word(rest);
      if (t == "list") {
        p.list = true;
        if (!ply_type(next_word(rest), p.count_type) || ply_is_float(p.count_type))
          fail(source, where, "bad list count type in " + shown(line));
        t = next_word(rest);
      }
      if (!ply_type(t, p.type)) fail(source, where, "unknown property type " + shown(t));
      p.name = std::string(next_word(rest));
      if (p.name.empty()) fail(source, where, "a property without a name");
      elements.back().properties.push_back(std::move(p));
    } else {
      fail(source, where, "unexpected header line " + shown(line));
    }
  }
  if (!ended) fail(source, line_at(lines.line_number()), "the header has no 'end_header'");
  if (format.empty()) fail(source, "", "the header has no 'format' line");
  mesh.encoding = format;
  const std::size_t body = lines.position();
  const std::int64_t body_line = lines.line_number() + 1;

  // 2. The vertex and face elements and their properties of interest.
  const PlyElement* vertex_el = nullptr;
  const PlyElement* face_el = nullptr;
  int xyz[3] = {-1, -1, -1};
  int face_prop = -1;
  for (const PlyElement& e : elements) {
    if (e.name == "vertex") {
      if (vertex_el) fail(source, line_at(e.header_line), "a second 'vertex' element");
      vertex_el = &e;
      for (std::size_t i = 0; i < e.properties.size(); ++i)
        for (int k = 0; k < 3; ++k)
          if (e.properties[i].name == std::string(1, static_cast<char>('x' + k)) && !e.properties[i].list)
            xyz[k] = static_cast<int>(i);
      for (int k = 0; k < 3; ++k)
        if (xyz[k] < 0)
          fail(source, line_at(e.header_line), std::string("the vertex element has no scalar property '") +
                                                    static_cast<char>('x' + k) + "'");
    } else if (e.name == "face") {
      if (face_el) fail(source, line_at(e.header_line), "a second 'face' element");
      face_el = &e;
      for (std::size_t i = 0; i < e.properties.size(); ++i)
        if (e.properties[i].list && (e.properties[i].name == "vertex_indices" || e.properties[i].name == "vertex_index"))
          face_prop = static_cast<int>(i);
      if (face_prop < 0) fail(source, line_at(e.header_line), "the face element has no list 'vertex_indices'");
      if (ply_is_float(e.properties[face_prop].type))
        fail(source, line_at(e.header_line), "vertex indices of a floating-point type");
    } else if (e.count > 0) {
      mesh.warnings.push_back("PLY element '" + e.name + "' ignored");
    }
  }
  if (!vertex_el) fail(source, "", "the header has no 'vertex' element");
  if (!face_el) fail(source, "", "the header has no 'face' element");
  const std::int64_t nv = vertex_el->count;

  // 3. The body, element by element in header order.
  std::vector<Index> corners;
  auto add_face = [&](const std::string& where) {
    if (corners.size() < 3)
      fail(source, where, "a face with " + std::to_string(corners.size()) + " corners (at least 3 needed)");
    add_fan(mesh, corners.data(), corners.size(), 0, nullptr, source, where);
  };
  if (format == "ascii") {
    TokenStream ts(data, body, body_line);
    auto value = [&](const char* what) {
      const std::string_view t = ts.next();
      double v = 0.0;
      if (t.empty()) fail(source, line_at(ts.line()), std::string("the file ends inside ") + what);
      if (!parse_double(t, v)) fail(source, line_at(ts.line()), std::string("expected a number in ") + what + ", found " + shown(t));
      return v;
    };
    const auto budget = static_cast<std::int64_t>(data.size() - body);  // a value takes 2 bytes at least
    for (const PlyElement& e : elements) {
      const bool is_vertex = &e == vertex_el, is_face = &e == face_el;
      if (is_vertex) mesh.points.reserve(static_cast<std::size_t>(std::min<std::int64_t>(e.count, budget / 6)));
      if (is_face) mesh.triangles.reserve(static_cast<std::size_t>(std::min<std::int64_t>(e.count, budget / 8)));
      for (std::int64_t r = 0; r < e.count; ++r) {
        Vec3 p = Vec3::Zero();
        for (std::size_t i = 0; i < e.properties.size(); ++i) {
          const PlyProperty& prop = e.properties[i];
          if (!prop.list) {
            const double v = value(is_vertex ? "a vertex" : "an element");
            for (int k = 0; k < 3; ++k)
              if (is_vertex && static_cast<int>(i) == xyz[k]) p[k] = v;
            continue;
          }
          const double n = value("a list count");
          if (!valid_index(n, budget)) fail(source, line_at(ts.line()), "bad list count " + num_str(n));
          const bool indices = is_face && static_cast<int>(i) == face_prop;
          if (indices) corners.clear();
          for (std::int64_t k = 0; k < static_cast<std::int64_t>(n); ++k) {
            const double v = value("a list");
            if (!indices) continue;
            if (!valid_index(v, nv))
              fail(source, line_at(ts.line()), "vertex index " + num_str(v) + " is out of range (" +
                                                    std::to_string(nv) + " vertices)");
            corners.push_back(static_cast<Index>(v));
          }
          if (indices) add_face(line_at(ts.line()));
        }
        if (is_vertex) {
          if (!finite3(p)) fail(source, line_at(ts.line()), "vertex " + std::to_string(r) + " has a non-finite coordinate");
          mesh.points.push_back(p);
        }
      }
    }
  } else {
    BinaryReader br(data, body, format == "binary_big_endian", source);
    for (const PlyElement& e : elements) {
      const bool is_vertex = &e == vertex_el, is_face = &e == face_el;
      // Records of scalars only have a fixed size: check the whole element fits before reserving.
      std::size_t fixed = 0;
      bool all_scalar = true;
      for (const PlyProperty& prop : e.properties) {
        all_scalar = all_scalar && !prop.list;
        fixed += prop.list ? ply_size(prop.count_type) : ply_size(prop.type);
      }
      if (e.count > 0 && static_cast<std::uint64_t>(e.count) * fixed > br.remaining())
        fail(source, offset_at(br.position()),
             "truncated: element '" + e.name + "' needs " + (all_scalar ? "" : "at least ") +
                 std::to_string(static_cast<std::uint64_t>(e.count) * fixed) + " bytes, " +
                 std::to_string(br.remaining()) + " remain");
      if (is_vertex) mesh.points.reserve(static_cast<std::size_t>(e.count));
      if (is_face && face_prop >= 0) {  // a face takes its fixed part and 3 indices at least
        const std::size_t min_face = fixed + 3 * ply_size(e.properties[face_prop].type);
        mesh.triangles.reserve(std::min<std::size_t>(static_cast<std::size_t>(e.count), br.remaining() / min_face));
      }
      if (!is_vertex && !is_face && all_scalar) {
        br.skip(static_cast<std::size_t>(e.count) * fixed, "an element");
        continue;
      }
      for (std::int64_t r = 0; r < e.count; ++r) {
        Vec3 p = Vec3::Zero();
        const std::size_t record = br.position();
        for (std::size_t i = 0; i < e.properties.size(); ++i) {
          const PlyProperty& prop = e.properties[i];
          if (!prop.list) {
            const double v = br.read(prop.type, is_vertex ? "a vertex" : "an element");
            for (int k = 0; k < 3; ++k)
              if (is_vertex && static_cast<int>(i) == xyz[k]) p[k] = v;
            continue;
          }
          const std::size_t at = br.position();
          const double n = br.read(prop.count_type, "a list count");
          if (!valid_index(n, kMaxCount)) fail(source, offset_at(at), "bad list count " + num_str(n));
          if (static_cast<std::size_t>(n) * ply_size(prop.type) > br.remaining())
            fail(source, offset_at(at), "the file ends inside a list of " + num_str(n) + " items");
          const bool indices = is_face && static_cast<int>(i) == face_prop;
          if (!indices) {
            br.skip(static_cast<std::size_t>(n) * ply_size(prop.type), "a list");
            continue;
          }
          corners.clear();
          for (std::int64_t k = 0; k < static_cast<std::int64_t>(n); ++k) {
            const std::size_t iat = br.position();
            const double v = br.read(prop.type, "a face");
            if (!valid_index(v, nv))
              fail(source, offset_at(iat), "vertex index " + num_str(v) + " is out of range (" +
                                               std::to_string(nv) + " vertices)");
            corners.push_back(static_cast<Index>(v));
          }
          add_face(offset_at(at));
        }
        if (is_vertex) {
          if (!finite3(p)) fail(source, offset_at(record), "vertex " + std::to_string(r) + " has a non-finite coordinate");
          mesh.points.push_back(p);
        }
      }
    }
    if (br.remaining() > 0) mesh.warnings.push_back(std::to_string(br.remaining()) + " bytes after the last element were ignored");
  }
  return mesh;
}

}  // namespace hexembed
