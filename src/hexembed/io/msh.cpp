#include "hexembed/io/msh.hpp"

#include "hexembed/core/atomic_file.hpp"
#include "hexembed/core/errors.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace hexembed {

namespace fs = std::filesystem;

namespace {

static_assert(std::endian::native == std::endian::little, "the binary MSH code assumes a little-endian host");

constexpr int kPointType = 15;  // 1-node point
constexpr int kLineType = 1;    // 2-node line
constexpr int kQuadType = 3;    // 4-node quadrangle
constexpr int kHexType = 5;     // 8-node hexahedron

/// Number of nodes of the element types we read and write (0 for any other type).
int nodes_per_element(int type) {
  switch (type) {
    case kPointType: return 1;
    case kLineType: return 2;
    case kQuadType: return 4;
    case kHexType: return 8;
    default: return 0;
  }
}

/// Dimension of an element type we read (-1 for any other type).
int element_dim(int type) {
  switch (type) {
    case kPointType: return 0;
    case kLineType: return 1;
    case kQuadType: return 2;
    case kHexType: return 3;
    default: return -1;
  }
}

/// The physical name written for an entity without a name: "vertex_3" style, numbered by MSH tag.
std::string default_name(int dim, int tag) { return fmt::format("{}_{}", dim_name(static_cast<Dim>(dim)), tag); }

/// A name as it can stand between the double quotes of $PhysicalNames: no quotes or control
/// characters, at most 127 bytes (the format's limit), not cut inside a UTF-8 character.
std::string quoted_name(const std::string& name) {
  std::string s = name;
  if (s.size() > 127) {
    std::size_t n = 127;
    while (n > 0 && (static_cast<unsigned char>(s[n]) & 0xC0) == 0x80) --n;
    s.resize(n);
  }
  for (char& ch : s) {
    if (ch == '"') ch = '\'';
    if (static_cast<unsigned char>(ch) < 0x20) ch = ' ';
  }
  return s;
}

// =================================================================================================
// Writer
// =================================================================================================

/// Buffers the file's bytes and writes them in chunks. ASCII: values separated by spaces, records
/// by newlines. Binary: the MSH 4.1 field sizes (int 4 bytes, size_t 8 bytes, double 8 bytes).
class Emitter {
 public:
  Emitter(std::ofstream& out, bool binary) : out_(out), binary_(binary) {}

  /// A size_t field.
  void size(std::uint64_t v) {
    if (binary_) return raw(v);
    separate();
    fmt::format_to(std::back_inserter(buf_), "{}", v);
  }
  /// An int field.
  void integer(std::int64_t v) {
    if (binary_) {
      if (v < std::numeric_limits<std::int32_t>::min() || v > std::numeric_limits<std::int32_t>::max()) {
        throw std::logic_error(fmt::format("write_msh: int field {} out of range", v));
      }
      return raw(static_cast<std::int32_t>(v));
    }
    separate();
    fmt::format_to(std::back_inserter(buf_), "{}", v);
  }
  /// A double field (ASCII: shortest text that reads back to the same double).
  void real(double v) {
    if (binary_) return raw(v);
    separate();
    fmt::format_to(std::back_inserter(buf_), "{}", v);
  }
  /// End of an ASCII record (nothing in binary).
  void end_record() {
    if (binary_) return;
    buf_.push_back('\n');
    line_start_ = true;
    maybe_flush();
  }
  /// Text written as is in both modes (section markers, $PhysicalNames).
  void text(std::string_view s) {
    buf_.append(s.data(), s.data() + s.size());
    line_start_ = s.empty() ? line_start_ : s.back() == '\n';
    maybe_flush();
  }
  /// `$name` on its own line; the data follows.
  void begin_section(std::string_view name) { text(fmt::format("${}\n", name)); }
  /// Binary data ends with a newline before the end marker.
  void end_section(std::string_view name) {
    if (binary_) text("\n");
    text(fmt::format("$End{}\n", name));
  }
  /// Writes what is left in the buffer.
  void flush() {
    out_.write(buf_.data(), static_cast<std::streamsize>(buf_.size()));
    buf_.clear();
  }

 private:
  template <class T>
  void raw(T v) {
    char bytes[sizeof(T)];
    std::memcpy(bytes, &v, sizeof(T));
    buf_.append(bytes, bytes + sizeof(T));
    maybe_flush();
  }
  void separate() {
    if (!line_start_) buf_.push_back(' ');
    line_start_ = false;
  }
  void maybe_flush() {
    if (buf_.size() >= (std::size_t{1} << 20)) flush();
  }

  std::ofstream& out_;
  bool binary_;
  bool line_start_ = true;
  fmt::memory_buffer buf_;
};

/// Axis-aligned bounds of an entity in $Entities (model units).
struct Bounds {
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 hi = Vec3::Constant(-std::numeric_limits<double>::infinity());
  void add(const Vec3& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  [[nodiscard]] bool empty() const { return !(lo.x() <= hi.x()); }
};

/// Per dimension, per entity id: a list of indices (nodes or elements).
using Buckets = std::array<std::vector<std::vector<Index>>, 4>;

/// The writer's view of the mesh: entity counts, node blocks, element blocks, bounds.
struct MshLayout {
  std::array<Index, 4> count{};
  Buckets node_blocks;     // nodes owned by each entity, increasing
  Buckets element_blocks;  // elements of each entity in mesh order (vertex: its node)
  std::array<std::vector<Bounds>, 4> bounds;
};

/// Step 1 of the writer: who owns what, and each entity's bounding box.
MshLayout layout_of(const HexMesh& mesh, const fs::path& path) {
  const MeshTopology& t = mesh.topology;
  MshLayout l;
  l.count = {t.num_vertices, t.num_curves(), t.num_surfaces(), t.num_volumes()};
  for (int d = 0; d < 4; ++d) {
    l.node_blocks[d].resize(static_cast<std::size_t>(l.count[d]));
    l.element_blocks[d].resize(static_cast<std::size_t>(l.count[d]));
    l.bounds[d].resize(static_cast<std::size_t>(l.count[d]));
  }
  for (Index n = 0; n < mesh.num_nodes(); ++n) {
    const EntityRef o = mesh.node_owner[static_cast<std::size_t>(n)];
    const int d = static_cast<int>(o.dim);
    if (!o.valid() || d < 0 || d > 3 || o.id < 0 || o.id >= l.count[d]) {
      throw std::logic_error(fmt::format("{}: node {} has no owner entity in the topology", path.string(), n));
    }
    l.node_blocks[d][static_cast<std::size_t>(o.id)].push_back(n);
    l.bounds[d][static_cast<std::size_t>(o.id)].add(mesh.nodes[static_cast<std::size_t>(n)]);
  }
  auto add_element = [&](int d, Index entity, Index element, const Index* nodes, int k) {
    if (entity < 0 || entity >= l.count[d]) {
      throw std::logic_error(fmt::format("{}: element {} of dimension {} has no entity", path.string(), element, d));
    }
    l.element_blocks[d][static_cast<std::size_t>(entity)].push_back(element);
    for (int i = 0; i < k; ++i) l.bounds[d][static_cast<std::size_t>(entity)].add(mesh.nodes[static_cast<std::size_t>(nodes[i])]);
  };
  for (Index v = 0; v < static_cast<Index>(mesh.vertex_node.size()) && v < l.count[0]; ++v) {
    const Index node = mesh.vertex_node[static_cast<std::size_t>(v)];
    if (node != kNone) add_element(0, v, node, &node, 1);
  }
  for (Index e = 0; e < static_cast<Index>(mesh.lines.size()); ++e)
    add_element(1, mesh.line_curve[static_cast<std::size_t>(e)], e, mesh.lines[static_cast<std::size_t>(e)].data(), 2);
  for (Index e = 0; e < static_cast<Index>(mesh.quads.size()); ++e)
    add_element(2, mesh.quad_surface[static_cast<std::size_t>(e)], e, mesh.quads[static_cast<std::size_t>(e)].data(), 4);
  for (Index e = 0; e < mesh.num_hexes(); ++e)
    add_element(3, mesh.hex_volume[static_cast<std::size_t>(e)], e, mesh.hexes[static_cast<std::size_t>(e)].data(), 8);
  // A curve's box includes its end vertices (an element-less curve still gets a sensible box).
  for (Index c = 0; c < l.count[1]; ++c) {
    for (Index v : t.curve_vertices[static_cast<std::size_t>(c)]) {
      if (v >= 0 && v < static_cast<Index>(t.vertex_points.size())) l.bounds[1][static_cast<std::size_t>(c)].add(t.vertex_points[static_cast<std::size_t>(v)]);
    }
  }
  return l;
}

/// The name of entity (d, id): the topology's, else "vertex_3" style.
std::string entity_name(const MeshTopology& t, int d, Index id) {
  const std::vector<std::string>* names[4] = {&t.vertex_names, &t.curve_names, &t.surface_names, &t.volume_names};
  const auto& v = *names[d];
  if (id < static_cast<Index>(v.size()) && !v[static_cast<std::size_t>(id)].empty()) return quoted_name(v[static_cast<std::size_t>(id)]);
  return default_name(d, id + 1);
}

/// The position written for point entity v: the topology's, else its node's, else the origin.
Vec3 point_position(const HexMesh& mesh, Index v) {
  const auto& t = mesh.topology;
  if (v < static_cast<Index>(t.vertex_points.size())) return t.vertex_points[static_cast<std::size_t>(v)];
  if (v < static_cast<Index>(mesh.vertex_node.size()) && mesh.vertex_node[static_cast<std::size_t>(v)] != kNone) {
    return mesh.nodes[static_cast<std::size_t>(mesh.vertex_node[static_cast<std::size_t>(v)])];
  }
  return Vec3::Zero();
}

void write_physical_names(Emitter& e, const HexMesh& mesh, const MshLayout& l) {
  e.begin_section("PhysicalNames");
  e.text(fmt::format("{}\n", static_cast<std::int64_t>(l.count[0]) + l.count[1] + l.count[2] + l.count[3]));
  for (int d = 0; d < 4; ++d) {
    for (Index id = 0; id < l.count[d]; ++id) e.text(fmt::format("{} {} \"{}\"\n", d, id + 1, entity_name(mesh.topology, d, id)));
  }
  e.text("$EndPhysicalNames\n");
}

void write_entities(Emitter& e, const HexMesh& mesh, const MshLayout& l) {
  const MeshTopology& t = mesh.topology;
  e.begin_section("Entities");
  for (int d = 0; d < 4; ++d) e.size(static_cast<std::uint64_t>(l.count[d]));
  e.end_record();
  // Points: tag x y z, one physical tag (= the entity tag).
  for (Index v = 0; v < l.count[0]; ++v) {
    const Vec3 p = point_position(mesh, v);
    e.integer(v + 1);
    e.real(p.x());
    e.real(p.y());
    e.real(p.z());
    e.size(1);
    e.integer(v + 1);
    e.end_record();
  }
  // Curves, surfaces, volumes: tag, box, one physical tag, signed bounding entities.
  auto header = [&](int d, Index id) {
    const Bounds& b = l.bounds[d][static_cast<std::size_t>(id)];
    const Vec3 lo = b.empty() ? Vec3::Zero() : b.lo, hi = b.empty() ? Vec3::Zero() : b.hi;
    e.integer(id + 1);
    for (int a = 0; a < 3; ++a) e.real(lo[a]);
    for (int a = 0; a < 3; ++a) e.real(hi[a]);
    e.size(1);
    e.integer(id + 1);
  };
  for (Index c = 0; c < l.count[1]; ++c) {
    header(1, c);
    // Start vertex positive, end vertex negative (gmsh's convention); a closed curve through one
    // vertex lists it at both ends, as gmsh does.
    std::vector<Index> vs = t.curve_vertices[static_cast<std::size_t>(c)];
    if (vs.size() == 1) vs.push_back(vs[0]);
    e.size(vs.size());
    for (std::size_t i = 0; i < vs.size(); ++i) e.integer(i == 0 ? vs[i] + 1 : -(vs[i] + 1));
    e.end_record();
  }
  for (Index s = 0; s < l.count[2]; ++s) {
    header(2, s);
    const auto& cs = t.surface_curves[static_cast<std::size_t>(s)];
    e.size(cs.size());
    for (Index c : cs) e.integer(c + 1);  // curve orientation in the loops is not part of MeshTopology
    e.end_record();
  }
  for (Index v = 0; v < l.count[3]; ++v) {
    header(3, v);
    const auto& ss = t.volume_surfaces[static_cast<std::size_t>(v)];
    e.size(ss.size());
    for (Index s : ss) {
      // Negative when the surface's normal points into this volume (the volume is its `outer`).
      bool reversed = false;
      if (s >= 0 && s < static_cast<Index>(t.surface_volumes.size())) {
        const auto& io = t.surface_volumes[static_cast<std::size_t>(s)];
        reversed = io[1] == v && io[0] != v;
      }
      e.integer(reversed ? -(s + 1) : s + 1);
    }
    e.end_record();
  }
  e.end_section("Entities");
}

void write_nodes(Emitter& e, const HexMesh& mesh, const MshLayout& l) {
  std::uint64_t blocks = 0;
  for (int d = 0; d < 4; ++d) {
    for (const auto& b : l.node_blocks[d]) blocks += b.empty() ? 0 : 1;
  }
  const auto n = static_cast<std::uint64_t>(mesh.num_nodes());
  e.begin_section("Nodes");
  e.size(blocks);
  e.size(n);
  e.size(n ? 1 : 0);
  e.size(n);
  e.end_record();
  for (int d = 0; d < 4; ++d) {
    for (Index id = 0; id < l.count[d]; ++id) {
      const auto& block = l.node_blocks[d][static_cast<std::size_t>(id)];
      if (block.empty()) continue;
      e.integer(d);
      e.integer(id + 1);
      e.integer(0);  // no parametric coordinates
      e.size(block.size());
      e.end_record();
      for (Index node : block) {
        e.size(static_cast<std::uint64_t>(node) + 1);
        e.end_record();
      }
      for (Index node : block) {
        const Vec3& p = mesh.nodes[static_cast<std::size_t>(node)];
        e.real(p.x());
        e.real(p.y());
        e.real(p.z());
        e.end_record();
      }
    }
  }
  e.end_section("Nodes");
}

void write_elements(Emitter& e, const HexMesh& mesh, const MshLayout& l) {
  static constexpr int kTypes[4] = {kPointType, kLineType, kQuadType, kHexType};
  std::uint64_t blocks = 0, total = 0;
  for (int d = 0; d < 4; ++d) {
    for (const auto& b : l.element_blocks[d]) {
      blocks += b.empty() ? 0 : 1;
      total += b.size();
    }
  }
  e.begin_section("Elements");
  e.size(blocks);
  e.size(total);
  e.size(total ? 1 : 0);
  e.size(total);
  e.end_record();
  std::uint64_t tag = 0;
  // Corner nodes of element `element` of dimension d >= 1.
  auto nodes_of = [&](int d, Index element) -> std::pair<const Index*, int> {
    const auto i = static_cast<std::size_t>(element);
    if (d == 1) return {mesh.lines[i].data(), 2};
    if (d == 2) return {mesh.quads[i].data(), 4};
    return {mesh.hexes[i].data(), 8};
  };
  for (int d = 0; d < 4; ++d) {
    for (Index id = 0; id < l.count[d]; ++id) {
      const auto& block = l.element_blocks[d][static_cast<std::size_t>(id)];
      if (block.empty()) continue;
      e.integer(d);
      e.integer(id + 1);
      e.integer(kTypes[d]);
      e.size(block.size());
      e.end_record();
      for (Index element : block) {
        e.size(++tag);
        if (d == 0) {
          e.size(static_cast<std::uint64_t>(element) + 1);  // a vertex's block holds its node
        } else {
          const auto [nodes, k] = nodes_of(d, element);
          for (int i = 0; i < k; ++i) e.size(static_cast<std::uint64_t>(nodes[i]) + 1);
        }
        e.end_record();
      }
    }
  }
  e.end_section("Elements");
}

// =================================================================================================
// Reader
// =================================================================================================

/// Parses an MSH 4.1 file held in memory. Every read is bounds-checked; every count is checked
/// against what the remaining bytes can hold before anything is allocated for it.
class MshReader {
 public:
  MshReader(std::string data, std::string file) : data_(std::move(data)), file_(std::move(file)) {
    p_ = data_.data();
    end_ = p_ + data_.size();
  }

  HexMesh read() {
    // Step 1: the format header must come first.
    section_ = "$MeshFormat";
    if (next_section() != "MeshFormat") fail("not an MSH file: it does not start with $MeshFormat");
    parse_format();
    // Step 2: sections in any order; unknown ones are skipped.
    for (;;) {
      const std::string name = next_section();
      if (name.empty()) break;
      section_ = "$" + name;
      if (name == "PhysicalNames") {
        parse_physical_names();
      } else if (name == "Entities") {
        parse_entities();
      } else if (name == "Nodes") {
        parse_nodes();
      } else if (name == "Elements") {
        parse_elements();
      } else if (name == "MeshFormat") {
        fail("a second $MeshFormat section");
      } else {
        skip_section(name);
        continue;
      }
      expect_end(name);
    }
    section_ = "end of file";
    if (!have_entities_) fail("no $Entities section: the file carries no ownership (write it with gmsh's MSH 4.1 and $Entities)");
    if (!have_nodes_) fail("no $Nodes section");
    if (!have_elements_) fail("no $Elements section");
    finish_topology();
    return std::move(mesh_);
  }

 private:
  // ----- errors ---------------------------------------------------------------------------------
  [[noreturn]] void fail(const std::string& what) const {
    const auto offset = static_cast<std::size_t>(p_ - data_.data());
    if (binary_ && in_data_) {
      throw InvalidInput(fmt::format("{}: byte {} ({}): {}", file_, offset, section_, what));
    }
    const auto line = 1 + std::count(data_.data(), p_, '\n');
    throw InvalidInput(fmt::format("{}: line {} ({}): {}", file_, line, section_, what));
  }

  [[nodiscard]] std::size_t remaining() const { return static_cast<std::size_t>(end_ - p_); }

  // ----- text -----------------------------------------------------------------------------------
  void skip_space() {
    while (p_ < end_ && (*p_ == ' ' || *p_ == '\t' || *p_ == '\n' || *p_ == '\r')) ++p_;
  }
  /// The next whitespace-delimited token (empty at the end of the data).
  std::string_view token() {
    skip_space();
    const char* b = p_;
    while (p_ < end_ && !(*p_ == ' ' || *p_ == '\t' || *p_ == '\n' || *p_ == '\r')) ++p_;
    return {b, static_cast<std::size_t>(p_ - b)};
  }
  /// The rest of the current line (without the line break), moving past the break.
  std::string_view rest_of_line() {
    const char* b = p_;
    while (p_ < end_ && *p_ != '\n') ++p_;
    std::string_view s(b, static_cast<std::size_t>(p_ - b));
    if (p_ < end_) ++p_;
    if (!s.empty() && s.back() == '\r') s.remove_suffix(1);
    return s;
  }
  /// Moves to the next line that starts with '$' and returns its name ("" at the end of the file).
  std::string next_section() {
    in_data_ = false;
    skip_space();
    if (p_ >= end_) return {};
    if (*p_ != '$') fail("expected a section marker ($Name), found other text");
    ++p_;
    const std::string_view name = rest_of_line();
    if (name.empty() || name.size() > 64) fail("garbled section marker");
    for (char ch : name) {
      if (ch == ' ' || ch == '\t') fail(fmt::format("garbled section marker '${}'", name));
    }
    return std::string(name);
  }
  void expect_end(const std::string& name) {
    in_data_ = false;
    skip_space();
    const std::string marker = "$End" + name;
    if (remaining() < marker.size() || std::string_view(p_, marker.size()) != marker) {
      fail(fmt::format("expected {} (the section holds more or less data than its counts say, or is truncated)", marker));
    }
    p_ += marker.size();
    const std::string_view rest = rest_of_line();
    if (!rest.empty() && rest.find_first_not_of(" \t") != std::string_view::npos) fail(fmt::format("text after {}", marker));
  }
  /// Moves past the end marker of a section we do not read.
  void skip_section(const std::string& name) {
    const std::string marker = "$End" + name;
    const std::string_view rest(p_, remaining());
    std::size_t at = rest.find(marker);
    while (at != std::string_view::npos && at > 0 && rest[at - 1] != '\n') at = rest.find(marker, at + 1);
    if (at == std::string_view::npos) fail(fmt::format("truncated: no {}", marker));
    p_ += at + marker.size();
    (void)rest_of_line();
  }

  // ----- numbers --------------------------------------------------------------------------------
  template <class T>
  T raw() {
    if (remaining() < sizeof(T)) fail(fmt::format("truncated: needed {} more bytes", sizeof(T)));
    T v;
    std::memcpy(&v, p_, sizeof(T));
    p_ += sizeof(T);
    return v;
  }
  std::int64_t ascii_integer(const char* what) {
    std::string_view t = token();
    if (t.empty()) fail(fmt::format("truncated: expected {}", what));
    if (t.front() == '+') t.remove_prefix(1);
    std::int64_t v = 0;
    const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if (ec != std::errc() || ptr != t.data() + t.size()) fail(fmt::format("expected {}, found '{}'", what, shorten(t)));
    return v;
  }
  static std::string shorten(std::string_view t) {
    std::string s(t.substr(0, 32));
    for (char& ch : s) {
      if (static_cast<unsigned char>(ch) < 0x20 || static_cast<unsigned char>(ch) > 0x7e) ch = '?';
    }
    return s;
  }
  /// An int field.
  std::int32_t read_int(const char* what) {
    if (binary_) return raw<std::int32_t>();
    const std::int64_t v = ascii_integer(what);
    if (v < std::numeric_limits<std::int32_t>::min() || v > std::numeric_limits<std::int32_t>::max()) {
      fail(fmt::format("{} {} out of range", what, v));
    }
    return static_cast<std::int32_t>(v);
  }
  /// A size_t field.
  std::uint64_t read_size(const char* what) {
    if (binary_) {
      if (size_bytes_ == 4) return raw<std::uint32_t>();
      return raw<std::uint64_t>();
    }
    const std::int64_t v = ascii_integer(what);
    if (v < 0) fail(fmt::format("{} {} is negative", what, v));
    return static_cast<std::uint64_t>(v);
  }
  /// A double field.
  double read_real(const char* what) {
    double v = 0.0;
    if (binary_) {
      v = raw<double>();
    } else {
      std::string_view t = token();
      if (t.empty()) fail(fmt::format("truncated: expected {}", what));
      if (t.front() == '+') t.remove_prefix(1);
      const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
      if (ec != std::errc() || ptr != t.data() + t.size()) fail(fmt::format("expected {}, found '{}'", what, shorten(t)));
    }
    if (!std::isfinite(v)) fail(fmt::format("{} is not a finite number", what));
    return v;
  }
  /// A count of items, each taking at least `ascii_bytes` (ASCII) or `binary_bytes` (binary) bytes
  /// of what is left in the file: a garbage count is refused before anything is allocated.
  std::size_t read_count(const char* what, std::size_t ascii_bytes, std::size_t binary_bytes) {
    const std::uint64_t v = read_size(what);
    const std::size_t per = binary_ ? binary_bytes : ascii_bytes;
    if (v > static_cast<std::uint64_t>(std::numeric_limits<Index>::max()) || (per > 0 && v > remaining() / per)) {
      fail(fmt::format("{} {} is more than the remaining {} bytes of the file can hold", what, v, remaining()));
    }
    return static_cast<std::size_t>(v);
  }

  // ----- sections -------------------------------------------------------------------------------
  void parse_format() {
    const std::string_view line = rest_of_line();
    const char* saved_p = p_;
    const char* saved_end = end_;
    // Tokenise the header line on its own.
    p_ = line.data();
    end_ = line.data() + line.size();
    const std::string version(token());
    const std::string file_type(token());
    const std::string data_size(token());
    p_ = saved_p;
    end_ = saved_end;
    if (version.empty()) fail("truncated: no version");
    if (version != "4.1") fail(fmt::format("MSH version {} is not supported: only 4.1 is read (gmsh: Mesh.MshFileVersion = 4.1)", shorten(version)));
    if (file_type == "0") {
      binary_ = false;
    } else if (file_type == "1") {
      binary_ = true;
    } else {
      fail(fmt::format("file type '{}' is neither 0 (ASCII) nor 1 (binary)", shorten(file_type)));
    }
    if (data_size == "8") {
      size_bytes_ = 8;
    } else if (data_size == "4") {
      size_bytes_ = 4;
    } else {
      fail(fmt::format("data size '{}' is neither 4 nor 8", shorten(data_size)));
    }
    if (binary_) {
      in_data_ = true;
      const auto one = raw<std::int32_t>();
      if (one != 1) fail("the binary endianness check is not the integer 1 (a big-endian or garbled file)");
    }
    expect_end("MeshFormat");
  }

  void parse_physical_names() {
    // Always ASCII, also in binary files.
    const bool was_binary = binary_;
    binary_ = false;
    const std::size_t n = read_count("number of physical names", 6, 6);
    for (std::size_t i = 0; i < n; ++i) {
      const int dim = read_int("physical dimension");
      const int tag = read_int("physical tag");
      skip_space();
      if (p_ >= end_ || *p_ != '"') fail("expected a quoted physical name");
      ++p_;
      const char* b = p_;
      while (p_ < end_ && *p_ != '"' && *p_ != '\n') ++p_;
      if (p_ >= end_ || *p_ != '"') fail("unterminated physical name");
      physical_names_[{dim, tag}] = std::string(b, static_cast<std::size_t>(p_ - b));
      ++p_;
    }
    binary_ = was_binary;
  }

  void parse_entities() {
    if (have_entities_) fail("a second $Entities section");
    in_data_ = true;
    std::array<std::size_t, 4> count{};
    const char* what[4] = {"number of points", "number of curves", "number of surfaces", "number of volumes"};
    // A point takes at least 5 fields; curves, surfaces and volumes at least 9.
    for (int d = 0; d < 4; ++d) count[d] = read_count(what[d], d == 0 ? 10 : 18, d == 0 ? 28 + size_bytes_ : 52 + 2 * size_bytes_);
    std::size_t total = 0;
    for (int d = 0; d < 4; ++d) total += count[d];
    if (total > remaining() / (binary_ ? 28 : 10)) fail("entity counts exceed the file size");
    MeshTopology& t = mesh_.topology;
    for (int d = 0; d < 4; ++d) {
      entity_physical_[d].assign(count[d], 0);
      entity_tag_[d].reserve(count[d]);
      for (std::size_t i = 0; i < count[d]; ++i) {
        const int tag = read_int("entity tag");
        if (tag <= 0) fail(fmt::format("{} tag {}: entity tags must be positive", dim_name(static_cast<Dim>(d)), tag));
        const auto id = static_cast<Index>(i);
        if (!entity_id_[d].emplace(tag, id).second) fail(fmt::format("{} tag {} appears twice", dim_name(static_cast<Dim>(d)), tag));
        entity_tag_[d].push_back(tag);
        Vec3 p = Vec3::Zero();
        if (d == 0) {
          for (int a = 0; a < 3; ++a) p[a] = read_real("point coordinate");
        } else {
          for (int a = 0; a < 6; ++a) (void)read_real("bounding box coordinate");
        }
        const std::size_t nphys = read_count("number of physical tags", 2, 4);
        for (std::size_t k = 0; k < nphys; ++k) {
          const int phys = read_int("physical tag");
          if (k == 0) entity_physical_[d][i] = phys;
        }
        if (d == 0) {
          t.vertex_points.push_back(p);
          continue;
        }
        const std::size_t nb = read_count("number of bounding entities", 2, 4);
        std::vector<Index> bounding;
        std::vector<int> signs;
        for (std::size_t k = 0; k < nb; ++k) {
          const int b = read_int("bounding entity tag");
          if (b == 0 || b == std::numeric_limits<int>::min()) fail("bounding entity tag 0");
          const auto it = entity_id_[d - 1].find(b < 0 ? -b : b);
          if (it == entity_id_[d - 1].end()) {
            fail(fmt::format("{} {}: bounding {} {} is not listed before it", dim_name(static_cast<Dim>(d)), tag,
                             dim_name(static_cast<Dim>(d - 1)), b < 0 ? -b : b));
          }
          if (std::find(bounding.begin(), bounding.end(), it->second) != bounding.end()) continue;
          bounding.push_back(it->second);
          signs.push_back(b < 0 ? -1 : 1);
        }
        if (d == 1) {
          if (bounding.size() > 2) fail(fmt::format("curve {} has {} bounding points", tag, bounding.size()));
          t.curve_vertices.push_back(std::move(bounding));
        } else if (d == 2) {
          t.surface_curves.push_back(std::move(bounding));
        } else {
          volume_signs_.push_back(std::move(signs));
          t.volume_surfaces.push_back(std::move(bounding));
        }
      }
    }
    t.num_vertices = static_cast<Index>(count[0]);
    have_entities_ = true;
  }

  void parse_nodes() {
    if (!have_entities_) fail("$Nodes before $Entities: the node owners are unknown");
    if (have_nodes_) fail("a second $Nodes section");
    in_data_ = true;
    const std::size_t blocks = read_count("number of node blocks", 8, 12 + size_bytes_);
    const std::size_t total = read_count("number of nodes", 8, size_bytes_ + 24);
    (void)read_size("minimum node tag");
    (void)read_size("maximum node tag");
    std::vector<std::pair<std::uint64_t, Index>> tags;  // (tag, position in file order)
    tags.reserve(total);
    mesh_.nodes.reserve(total);
    mesh_.node_owner.reserve(total);
    for (std::size_t b = 0; b < blocks; ++b) {
      const int dim = read_int("entity dimension");
      const int tag = read_int("entity tag");
      const int parametric = read_int("parametric flag");
      const std::size_t n = read_count("number of nodes in the block", 8, size_bytes_ + 24);
      if (dim < 0 || dim > 3) fail(fmt::format("node block of dimension {}", dim));
      const auto it = entity_id_[dim].find(tag);
      if (it == entity_id_[dim].end()) fail(fmt::format("node block of {} {}, which $Entities does not list", dim_name(static_cast<Dim>(dim)), tag));
      if (parametric != 0 && parametric != 1) fail(fmt::format("parametric flag {}", parametric));
      if (tags.size() + n > total) fail(fmt::format("the node blocks hold more than the {} nodes the header says", total));
      const std::size_t first = tags.size();
      for (std::size_t i = 0; i < n; ++i) {
        const std::uint64_t node_tag = read_size("node tag");
        if (node_tag == 0) fail("node tag 0");
        tags.emplace_back(node_tag, static_cast<Index>(first + i));
      }
      const int extra = parametric ? dim : 0;  // u (dim >= 1), v (dim >= 2), w (dim 3)
      for (std::size_t i = 0; i < n; ++i) {
        Vec3 p;
        for (int a = 0; a < 3; ++a) p[a] = read_real("node coordinate");
        for (int a = 0; a < extra; ++a) (void)read_real("parametric coordinate");
        mesh_.nodes.push_back(p);
        mesh_.node_owner.push_back({static_cast<Dim>(dim), it->second});
      }
    }
    if (tags.size() != total) fail(fmt::format("the node blocks hold {} nodes, the header says {}", tags.size(), total));
    // Nodes are numbered by increasing tag (so a file we wrote reads back in the same order).
    std::vector<std::pair<std::uint64_t, Index>> sorted = std::move(tags);
    if (!std::is_sorted(sorted.begin(), sorted.end())) std::sort(sorted.begin(), sorted.end());
    for (std::size_t i = 1; i < sorted.size(); ++i) {
      if (sorted[i].first == sorted[i - 1].first) fail(fmt::format("node tag {} appears twice", sorted[i].first));
    }
    std::vector<Vec3> nodes(total);
    std::vector<EntityRef> owners(total);
    for (std::size_t i = 0; i < total; ++i) {
      nodes[i] = mesh_.nodes[static_cast<std::size_t>(sorted[i].second)];
      owners[i] = mesh_.node_owner[static_cast<std::size_t>(sorted[i].second)];
    }
    mesh_.nodes = std::move(nodes);
    mesh_.node_owner = std::move(owners);
    node_tags_.resize(total);
    for (std::size_t i = 0; i < total; ++i) node_tags_[i] = sorted[i].first;
    // A dense lookup when the tags are compact, else binary search over node_tags_.
    const std::uint64_t max_tag = total ? node_tags_.back() : 0;
    if (max_tag <= 4 * static_cast<std::uint64_t>(total) + 1024) {
      dense_lookup_.assign(static_cast<std::size_t>(max_tag) + 1, kNone);
      for (std::size_t i = 0; i < total; ++i) dense_lookup_[static_cast<std::size_t>(node_tags_[i])] = static_cast<Index>(i);
    }
    have_nodes_ = true;
  }

  /// The node index of a node tag; fails for a tag no node block defines.
  Index node_of_tag(std::uint64_t tag) {
    if (!dense_lookup_.empty() || node_tags_.empty()) {
      if (tag < dense_lookup_.size() && dense_lookup_[static_cast<std::size_t>(tag)] != kNone) return dense_lookup_[static_cast<std::size_t>(tag)];
    } else {
      const auto it = std::lower_bound(node_tags_.begin(), node_tags_.end(), tag);
      if (it != node_tags_.end() && *it == tag) return static_cast<Index>(it - node_tags_.begin());
    }
    fail(fmt::format("element node tag {} is not a node of $Nodes", tag));
  }

  void parse_elements() {
    if (!have_nodes_) fail("$Elements before $Nodes");
    if (have_elements_) fail("a second $Elements section");
    in_data_ = true;
    const std::size_t blocks = read_count("number of element blocks", 8, 12 + size_bytes_);
    const std::size_t total = read_count("number of elements", 4, 2 * size_bytes_);
    (void)read_size("minimum element tag");
    (void)read_size("maximum element tag");
    mesh_.vertex_node.assign(static_cast<std::size_t>(mesh_.topology.num_vertices), kNone);
    std::size_t seen = 0;
    for (std::size_t b = 0; b < blocks; ++b) {
      const int dim = read_int("entity dimension");
      const int tag = read_int("entity tag");
      const int type = read_int("element type");
      if (dim < 0 || dim > 3) fail(fmt::format("element block of dimension {}", dim));
      const int k = nodes_per_element(type);
      if (k == 0) {
        fail(fmt::format("element type {} in {} {} is not supported: only points (15), lines (1), quads (3) and hexes (5)",
                         type, dim_name(static_cast<Dim>(dim)), tag));
      }
      if (element_dim(type) != dim) fail(fmt::format("element type {} in an entity of dimension {}", type, dim));
      const auto it = entity_id_[dim].find(tag);
      if (it == entity_id_[dim].end()) fail(fmt::format("element block of {} {}, which $Entities does not list", dim_name(static_cast<Dim>(dim)), tag));
      const Index entity = it->second;
      const auto per = static_cast<std::size_t>(1 + k);
      const std::size_t n = read_count("number of elements in the block", 2 * per, per * size_bytes_);
      seen += n;
      if (seen > total) fail(fmt::format("the element blocks hold more than the {} elements the header says", total));
      for (std::size_t e = 0; e < n; ++e) {
        (void)read_size("element tag");
        std::array<Index, 8> nodes{};
        for (int i = 0; i < k; ++i) nodes[static_cast<std::size_t>(i)] = node_of_tag(read_size("element node tag"));
        switch (type) {
          case kPointType: {
            Index& v = mesh_.vertex_node[static_cast<std::size_t>(entity)];
            if (v == kNone) v = nodes[0];  // a second point element of one vertex is ignored
            break;
          }
          case kLineType:
            mesh_.lines.push_back({nodes[0], nodes[1]});
            mesh_.line_curve.push_back(entity);
            break;
          case kQuadType:
            mesh_.quads.push_back({nodes[0], nodes[1], nodes[2], nodes[3]});
            mesh_.quad_surface.push_back(entity);
            break;
          default:
            mesh_.hexes.push_back(nodes);
            mesh_.hex_volume.push_back(entity);
            break;
        }
      }
    }
    if (seen != total) fail(fmt::format("the element blocks hold {} elements, the header says {}", seen, total));
    have_elements_ = true;
  }

  /// Surface sides from the volumes' signed bounding surfaces; names from $PhysicalNames.
  void finish_topology() {
    MeshTopology& t = mesh_.topology;
    t.surface_volumes.assign(t.surface_curves.size(), {kNone, kNone});
    // Pass 1: a positive sign makes the volume `inner`, a negative one `outer`.
    for (std::size_t v = 0; v < t.volume_surfaces.size(); ++v) {
      for (std::size_t k = 0; k < t.volume_surfaces[v].size(); ++k) {
        auto& io = t.surface_volumes[static_cast<std::size_t>(t.volume_surfaces[v][k])];
        const int side = volume_signs_[v][k] > 0 ? 0 : 1;
        if (io[static_cast<std::size_t>(side)] == kNone) {
          io[static_cast<std::size_t>(side)] = static_cast<Index>(v);
        } else if (io[static_cast<std::size_t>(1 - side)] == kNone) {
          io[static_cast<std::size_t>(1 - side)] = static_cast<Index>(v);  // two volumes of one sign: the second is the other side
        }
      }
    }
    std::vector<std::string>* names[4] = {&t.vertex_names, &t.curve_names, &t.surface_names, &t.volume_names};
    for (int d = 0; d < 4; ++d) {
      names[d]->assign(entity_tag_[d].size(), std::string());
      for (std::size_t i = 0; i < entity_tag_[d].size(); ++i) {
        const int phys = entity_physical_[d][i];
        if (phys == 0) continue;
        const auto it = physical_names_.find({d, phys});
        // The names write_msh makes up for unnamed entities are not names.
        if (it != physical_names_.end() && it->second != default_name(d, entity_tag_[d][i])) (*names[d])[i] = it->second;
      }
    }
  }

  std::string data_;
  std::string file_;
  const char* p_ = nullptr;
  const char* end_ = nullptr;
  std::string section_;
  bool binary_ = false;
  bool in_data_ = false;  ///< inside binary data (errors then give a byte offset, not a line)
  std::size_t size_bytes_ = 8;

  bool have_entities_ = false, have_nodes_ = false, have_elements_ = false;
  std::map<std::pair<int, int>, std::string> physical_names_;
  std::array<std::map<int, Index>, 4> entity_id_;        // MSH tag -> dense id, per dimension
  std::array<std::vector<int>, 4> entity_tag_;           // dense id -> MSH tag
  std::array<std::vector<int>, 4> entity_physical_;      // dense id -> first physical tag (0: none)
  std::vector<std::vector<int>> volume_signs_;           // per volume, per bounding surface: +1 / -1
  std::vector<std::uint64_t> node_tags_;                 // node index -> tag (increasing)
  std::vector<Index> dense_lookup_;                      // tag -> node index, when tags are compact
  HexMesh mesh_;
};

}  // namespace

void write_msh(const HexMesh& mesh, const fs::path& path, const MshOptions& options) {
  validate_arrays(mesh);
  const MshLayout layout = layout_of(mesh, path);
  AtomicFile file(path);
  Emitter e(file.stream(), options.binary);
  e.text(options.binary ? "$MeshFormat\n4.1 1 8\n" : "$MeshFormat\n4.1 0 8\n");
  if (options.binary) {
    const std::int32_t one = 1;
    char bytes[4];
    std::memcpy(bytes, &one, 4);
    e.text(std::string_view(bytes, 4));
    e.text("\n");
  }
  e.text("$EndMeshFormat\n");
  write_physical_names(e, mesh, layout);
  write_entities(e, mesh, layout);
  write_nodes(e, mesh, layout);
  write_elements(e, mesh, layout);
  e.flush();
  file.commit();
}

HexMesh read_msh(const fs::path& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw IOError(fmt::format("{}: no such file", path.string()));
  const auto size = fs::file_size(path, ec);
  if (ec) throw IOError(fmt::format("{}: cannot read the file size: {}", path.string(), ec.message()));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IOError(fmt::format("{}: cannot open the file", path.string()));
  std::string data(static_cast<std::size_t>(size), '\0');
  in.read(data.data(), static_cast<std::streamsize>(size));
  if (static_cast<std::uintmax_t>(in.gcount()) != size) throw IOError(fmt::format("{}: read error", path.string()));
  return MshReader(std::move(data), path.string()).read();
}

HexMesh read_msh_data(std::string_view data, const std::string& name) {
  return MshReader(std::string(data), name).read();
}

}  // namespace hexembed
