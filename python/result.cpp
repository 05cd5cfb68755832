#include "result.hpp"

#include "hexembed/io/ownership_sets.hpp"
#include "hexembed/io/write_mesh.hpp"
#include "hexembed/pipeline/html_report.hpp"
#include "hexembed/pipeline/mesh_model.hpp"

#include <fmt/format.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <array>
#include <string>
#include <vector>

namespace hexembed::python {

namespace py = pybind11;

namespace {

py::array read_only(py::array a) {
  a.attr("flags").attr("writeable") = false;
  return a;
}

/// A (size, K) view of an array of K-arrays (or vectors of K doubles) owned by `base`.
template <class T, std::size_t K, class Row>
py::array rows_view(const std::vector<Row>& rows, const py::object& base) {
  static_assert(sizeof(Row) == K * sizeof(T));
  const auto n = static_cast<py::ssize_t>(rows.size());
  const T* data = rows.empty() ? nullptr : reinterpret_cast<const T*>(rows.data());
  return read_only(py::array_t<T>({n, static_cast<py::ssize_t>(K)},
                                  {static_cast<py::ssize_t>(sizeof(Row)), static_cast<py::ssize_t>(sizeof(T))}, data,
                                  base));
}

/// A 1-D view of `values` owned by `base`.
template <class T>
py::array vector_view(const std::vector<T>& values, const py::object& base) {
  return read_only(py::array_t<T>({static_cast<py::ssize_t>(values.size())}, {static_cast<py::ssize_t>(sizeof(T))},
                                  values.empty() ? nullptr : values.data(), base));
}

const MeshResult& of(const py::object& self) { return self.cast<const MeshResult&>(); }

/// `json` (nlohmann) as Python objects, through Python's json module.
py::object to_python(const nlohmann::json& json) { return py::module_::import("json").attr("loads")(json.dump()); }

/// Per kind of entity ("vertex", "curve", "surface", "volume"), one value per entity.
template <class F>
py::dict per_kind(const MeshTopology& t, F value) {
  py::dict d;
  d["vertex"] = value(Dim::Vertex, t.num_vertices);
  d["curve"] = value(Dim::Curve, t.num_curves());
  d["surface"] = value(Dim::Surface, t.num_surfaces());
  d["volume"] = value(Dim::Volume, t.num_volumes());
  return d;
}

py::dict cad_names(const MeshTopology& t) {
  return per_kind(t, [&](Dim dim, Index count) {
    const std::vector<std::string>& names = dim == Dim::Vertex    ? t.vertex_names
                                            : dim == Dim::Curve   ? t.curve_names
                                            : dim == Dim::Surface ? t.surface_names
                                                                  : t.volume_names;
    py::list out;
    for (Index i = 0; i < count; ++i)
      out.append(static_cast<std::size_t>(i) < names.size() ? names[static_cast<std::size_t>(i)] : std::string());
    return out;
  });
}

py::dict set_names(const HexMesh& mesh) {
  const OwnershipSets sets = ownership_sets(mesh);
  py::dict d;
  d["vertex"] = sets.vertex_names;
  d["curve"] = sets.curve_names;
  d["surface"] = sets.surface_names;
  d["volume"] = sets.volume_names;
  return d;
}

/// (node count, 2): the owner's dimension (-1: none) and id of every node.
py::array node_owner(const HexMesh& mesh) {
  py::array_t<Index> a({static_cast<py::ssize_t>(mesh.nodes.size()), py::ssize_t{2}});
  auto w = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < mesh.node_owner.size(); ++i) {
    w(static_cast<py::ssize_t>(i), 0) = static_cast<Index>(mesh.node_owner[i].dim);
    w(static_cast<py::ssize_t>(i), 1) = mesh.node_owner[i].id;
  }
  return read_only(a);
}

/// The write options: the result's VTU quality arrays, binary MSH, the INP element type and node sets.
WriteOptions write_options(const MeshResult& r, bool binary, const std::string& inp_element, bool inp_surface_nodes) {
  WriteOptions wo = result_write_options(r, binary);
  wo.inp.element = parse_inp_element(inp_element);
  wo.inp.surface_node_sets = inp_surface_nodes;
  return wo;
}

std::string repr(const MeshResult& r) {
  return fmt::format("<hexembed.MeshResult: {} hexes, {} nodes, {}>", r.mesh.num_hexes(), r.mesh.num_nodes(),
                     r.ok ? "valid" : "not valid");
}

}  // namespace

void bind_result(py::module_& m, py::handle failed) {
  py::class_<MeshResult> c(m, "MeshResult",
                           "What hexembed.mesh made and found: the mesh with ownership (every B-Rep vertex, curve, "
                           "surface and volume owns its nodes, lines, quads and hexes), its quality, the verifier's "
                           "verdict and the diagnostics. Arrays are read-only numpy views; ids are 0-based.");
  // The mesh.
  c.def_property_readonly(
      "nodes", [](const py::object& s) { return rows_view<double, 3>(of(s).mesh.nodes, s); },
      "(N, 3) float64: coordinates");
  c.def_property_readonly(
      "node_owner", [](const py::object& s) { return node_owner(of(s).mesh); },
      "(N, 2) int32: per node the dimension (0-3, -1 none) and id of the lowest-dimensional entity it lies on");
  c.def_property_readonly(
      "hexes", [](const py::object& s) { return rows_view<Index, 8>(of(s).mesh.hexes, s); },
      "(H, 8) int32: node ids per hex (VTK and Gmsh corner order)");
  c.def_property_readonly(
      "hex_volume", [](const py::object& s) { return vector_view(of(s).mesh.hex_volume, s); },
      "(H,) int32: the volume of each hex");
  c.def_property_readonly(
      "quads", [](const py::object& s) { return rows_view<Index, 4>(of(s).mesh.quads, s); },
      "(Q, 4) int32: boundary and interface quads, normals out of their surface's inner volume");
  c.def_property_readonly(
      "quad_surface", [](const py::object& s) { return vector_view(of(s).mesh.quad_surface, s); },
      "(Q,) int32: the surface of each quad");
  c.def_property_readonly(
      "lines", [](const py::object& s) { return rows_view<Index, 2>(of(s).mesh.lines, s); },
      "(L, 2) int32: mesh edges on curves");
  c.def_property_readonly(
      "line_curve", [](const py::object& s) { return vector_view(of(s).mesh.line_curve, s); },
      "(L,) int32: the curve of each line");
  c.def_property_readonly(
      "vertex_nodes", [](const py::object& s) { return vector_view(of(s).mesh.vertex_node, s); },
      "(V,) int32: per B-Rep vertex its node (-1: not captured)");
  c.def_property_readonly(
      "names", [](const MeshResult& r) { return cad_names(r.mesh.topology); },
      "{'vertex'|'curve'|'surface'|'volume': [CAD name or '' per entity]}");
  c.def_property_readonly(
      "set_names", [](const MeshResult& r) { return set_names(r.mesh); },
      "the group names the files use per entity (CAD names made safe for solver decks, else 'surface_3' style)");
  c.def_property_readonly(
      "entity_counts", [](const MeshResult& r) { return per_kind(r.mesh.topology, [](Dim, Index n) { return n; }); },
      "{'vertex': ..., 'curve': ..., 'surface': ..., 'volume': ...}: the B-Rep entities the mesh refers to");
  // The verdict and figures.
  c.def_property_readonly(
      "ok", [](const MeshResult& r) { return r.ok; },
      "the mesh is valid: verified topologically equivalent to the B-Rep and, completed, no "
      "inverted hex");
  c.def_property_readonly(
      "verified", [](const MeshResult& r) { return r.verify.ok(); },
      "the independent verifier found the mesh topologically equivalent to the B-Rep");
  c.def_property_readonly("inverted", &MeshResult::inverted, "completed, and some hexes stayed inverted");
  c.def_property_readonly("verify_failures", [](const MeshResult& r) { return r.verify.failures; });
  c.def_property_readonly(
      "cell_size", [](const MeshResult& r) { return r.grid.spacing(); }, "the grid's cell edge");
  c.def_property_readonly("grid_cells", [](const MeshResult& r) { return r.grid.cells(); });
  c.def_property_readonly(
      "placement", [](const MeshResult& r) { return r.placement; }, "the grid placement that gave the mesh (0-3)");
  c.def_property_readonly(
      "scaled_jacobian", [](const py::object& s) { return vector_view(of(s).quality.scaled_jacobian, s); },
      "(H,) float64: Verdict's scaled Jacobian per hex");
  c.def_property_readonly(
      "condition", [](const py::object& s) { return vector_view(of(s).quality.condition, s); },
      "(H,) float64: condition number per hex (inf when inverted)");
  c.def_property_readonly(
      "edge_ratio", [](const py::object& s) { return vector_view(of(s).quality.edge_ratio, s); }, "(H,) float64");
  c.def_property_readonly(
      "quality", [](const MeshResult& r) { return to_python(r.report.data().at("quality")); },
      "the quality summary: min/mean scaled Jacobian, max condition, max edge ratio, inverted, sj_histogram");
  c.def_property_readonly(
      "diagnostics", [](const MeshResult& r) { return to_python(r.report.data().at("diagnostics")); },
      "per entity that could not be embedded: entity ('vertex 3'), kind, where, reason, suggested_cell_size");
  c.def_property_readonly(
      "warnings",
      [](const MeshResult& r) {
        py::dict d;
        for (const char* k : {"features_below_cell", "far_from_geometry", "overhanging_geometry", "inverted_regions"})
          d[k] = to_python(r.report.data().at(k));
        return d;
      },
      "features below the cell, entities far from or overhanging their geometry, inverted regions (as in the report)");
  c.def_property_readonly(
      "notes",
      [](const MeshResult& r) {
        std::vector<std::string> out;
        for (const MeshNote& n : r.notes) out.push_back(n.text);
        return out;
      },
      "the run's notes (resolution chosen, placements given up), in order");
  c.def_property_readonly(
      "report", [](const MeshResult& r) { return to_python(r.report.data()); },
      "the report's data (what `hexembed mesh --report R.json` writes, without the total time and peak memory)");
  // Output.
  c.def(
      "write",
      [failed](const MeshResult& r, const std::filesystem::path& path, bool binary, bool write_failed,
               const std::string& inp_element, bool inp_surface_nodes) {
        if (!r.ok && !write_failed) {
          PyErr_SetString(failed.ptr(),
                          fmt::format("{}: not written: the mesh is not valid (see .diagnostics and .warnings); "
                                      "write_failed=True writes it to look at",
                                      path.string())
                              .c_str());
          throw py::error_already_set();
        }
        const WriteOptions wo = write_options(r, binary, inp_element, inp_surface_nodes);
        const py::gil_scoped_release release;
        write_mesh(r.mesh, path, wo);
      },
      py::arg("path"), py::kw_only(), py::arg("binary") = false, py::arg("write_failed") = false,
      py::arg("inp_element") = "C3D8", py::arg("inp_surface_nodes") = false,
      "Writes the mesh (atomically) in the format of path's extension: .msh (MSH 4.1; binary=True for binary), "
      ".exo/.e (Exodus II), .inp (Abaqus/CalculiX: inp_element 'C3D8', 'C3D8I' or 'C3D8R'; inp_surface_nodes=True "
      "adds a node set per surface), .vtu (with the quality arrays). Raises hexembed.MeshingFailed for a mesh "
      "that is not valid unless write_failed=True, ValueError for an unknown extension, OSError when the file "
      "cannot be written.");
  c.def(
      "write_report",
      [](MeshResult& r, const std::filesystem::path& path) {
        const py::gil_scoped_release release;
        if (is_html_report(path))
          write_html_report(r, path);
        else
          r.report.write(path);
      },
      py::arg("path"),
      "Writes the report as `hexembed mesh --report` does: path.html a self-contained page (3D view coloured by "
      "surface or scaled Jacobian, histogram, entity table, diagnostics marked; Debian's libjs-three and "
      "libjs-chart.js inlined), any other extension the JSON report.");
  c.def("__repr__", [](const MeshResult& r) { return repr(r); });
}

}  // namespace hexembed::python
