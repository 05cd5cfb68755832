#include "hexembed/io/vtu.hpp"

#include "hexembed/core/atomic_file.hpp"
#include "hexembed/core/errors.hpp"

#include <fmt/format.h>

#include <cstdint>
#include <iterator>
#include <stdexcept>

namespace hexembed {

namespace fs = std::filesystem;

namespace {

constexpr int kVtkVertex = 1, kVtkLine = 3, kVtkQuad = 9, kVtkHex = 12;

/// Buffered text output to the atomic file.
class Text {
 public:
  explicit Text(std::ofstream& out) : out_(out) {}
  template <class... Args>
  void put(fmt::format_string<Args...> f, Args&&... args) {
    fmt::format_to(std::back_inserter(buf_), f, std::forward<Args>(args)...);
    if (buf_.size() >= (std::size_t{1} << 20)) flush();
  }
  void flush() {
    out_.write(buf_.data(), static_cast<std::streamsize>(buf_.size()));
    buf_.clear();
  }

 private:
  std::ofstream& out_;
  fmt::memory_buffer buf_;
};

/// An XML attribute value: the characters XML reserves replaced by entities.
std::string xml_attribute(const std::string& s) {
  std::string out;
  for (char ch : s) {
    switch (ch) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += static_cast<unsigned char>(ch) < 0x20 ? ' ' : ch;
    }
  }
  return out;
}

/// The cells in output order: hexes, then (optionally) quads, lines and vertex points.
struct CellList {
  std::size_t hexes = 0, quads = 0, lines = 0, points = 0;
  std::vector<Index> vertex_of_point;  // per point cell: its B-Rep vertex
  [[nodiscard]] std::size_t total() const { return hexes + quads + lines + points; }
};

}  // namespace

void write_vtu(const HexMesh& mesh, const fs::path& path, const VtuOptions& options) {
  // Step 1: checks before anything is written.
  validate_arrays(mesh);
  for (const auto& [name, values] : options.hex_arrays) {
    if (values.size() != mesh.hexes.size()) {
      throw std::logic_error(fmt::format("{}: hex array '{}' has {} values for {} hexes", path.string(), name,
                                         values.size(), mesh.hexes.size()));
    }
  }
  CellList cells;
  cells.hexes = mesh.hexes.size();
  if (options.include_boundary_cells) {
    cells.quads = mesh.quads.size();
    cells.lines = mesh.lines.size();
    for (Index v = 0; v < static_cast<Index>(mesh.vertex_node.size()); ++v) {
      if (mesh.vertex_node[static_cast<std::size_t>(v)] != kNone) cells.vertex_of_point.push_back(v);
    }
    cells.points = cells.vertex_of_point.size();
  }

  AtomicFile file(path);
  Text t(file.stream());
  // Step 2: header and points.
  t.put("<?xml version=\"1.0\"?>\n");
  t.put("<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n");
  t.put("  <UnstructuredGrid>\n");
  t.put("    <Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n", mesh.nodes.size(), cells.total());
  t.put("      <Points>\n        <DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n");
  for (const Vec3& p : mesh.nodes) t.put("          {} {} {}\n", p.x(), p.y(), p.z());
  t.put("        </DataArray>\n      </Points>\n");

  // Step 3: cells (connectivity, offsets, types).
  t.put("      <Cells>\n        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n");
  for (const auto& h : mesh.hexes) t.put("          {} {} {} {} {} {} {} {}\n", h[0], h[1], h[2], h[3], h[4], h[5], h[6], h[7]);
  if (options.include_boundary_cells) {
    for (const auto& q : mesh.quads) t.put("          {} {} {} {}\n", q[0], q[1], q[2], q[3]);
    for (const auto& l : mesh.lines) t.put("          {} {}\n", l[0], l[1]);
    for (Index v : cells.vertex_of_point) t.put("          {}\n", mesh.vertex_node[static_cast<std::size_t>(v)]);
  }
  t.put("        </DataArray>\n        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n");
  std::int64_t offset = 0;
  auto offsets = [&](std::size_t n, int per) {
    for (std::size_t i = 0; i < n; ++i) {
      offset += per;
      t.put("          {}\n", offset);
    }
  };
  offsets(cells.hexes, 8);
  offsets(cells.quads, 4);
  offsets(cells.lines, 2);
  offsets(cells.points, 1);
  t.put("        </DataArray>\n        <DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n");
  auto types = [&](std::size_t n, int type) {
    for (std::size_t i = 0; i < n; ++i) t.put("          {}\n", type);
  };
  types(cells.hexes, kVtkHex);
  types(cells.quads, kVtkQuad);
  types(cells.lines, kVtkLine);
  types(cells.points, kVtkVertex);
  t.put("        </DataArray>\n      </Cells>\n");

  // Step 4: cell data: the owning entity of each cell, then the extra per-hex arrays.
  t.put("      <CellData Scalars=\"owner_dim\">\n");
  t.put("        <DataArray type=\"Int32\" Name=\"owner_dim\" format=\"ascii\">\n");
  types(cells.hexes, 3);
  types(cells.quads, 2);
  types(cells.lines, 1);
  types(cells.points, 0);
  t.put("        </DataArray>\n        <DataArray type=\"Int32\" Name=\"owner_id\" format=\"ascii\">\n");
  for (Index v : mesh.hex_volume) t.put("          {}\n", v);
  if (options.include_boundary_cells) {
    for (Index s : mesh.quad_surface) t.put("          {}\n", s);
    for (Index c : mesh.line_curve) t.put("          {}\n", c);
    for (Index v : cells.vertex_of_point) t.put("          {}\n", v);
  }
  t.put("        </DataArray>\n");
  for (const auto& [name, values] : options.hex_arrays) {
    t.put("        <DataArray type=\"Float64\" Name=\"{}\" format=\"ascii\">\n", xml_attribute(name));
    for (double x : values) t.put("          {}\n", x);
    for (std::size_t i = cells.hexes; i < cells.total(); ++i) t.put("          0\n");
    t.put("        </DataArray>\n");
  }
  t.put("      </CellData>\n");

  // Step 5: point data: each node's owner.
  t.put("      <PointData Scalars=\"owner_dim\">\n");
  t.put("        <DataArray type=\"Int32\" Name=\"owner_dim\" format=\"ascii\">\n");
  for (const EntityRef& o : mesh.node_owner) t.put("          {}\n", static_cast<int>(o.dim));
  t.put("        </DataArray>\n        <DataArray type=\"Int32\" Name=\"owner_id\" format=\"ascii\">\n");
  for (const EntityRef& o : mesh.node_owner) t.put("          {}\n", o.id);
  t.put("        </DataArray>\n      </PointData>\n");
  t.put("    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n");
  t.flush();
  file.commit();
}

}  // namespace hexembed
