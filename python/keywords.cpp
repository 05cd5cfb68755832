#include "keywords.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <optional>
#include <string_view>
#include <type_traits>

namespace hexembed::python {

namespace py = pybind11;

namespace {

/// `value` as a T, or a TypeError naming the keyword.
template <class T>
T cast_to(py::handle value, const std::string& name, const char* what) {
  try {
    return value.cast<T>();
  } catch (const py::cast_error&) {
    throw py::type_error(fmt::format("hexembed.mesh: {} must be {}, not {}", name, what,
                                     py::str(py::type::handle_of(value).attr("__name__")).cast<std::string>()));
  }
}

template <class T>
constexpr const char* kind_of() {
  if constexpr (std::is_same_v<T, bool>)
    return "True or False";
  else if constexpr (std::is_floating_point_v<T>)
    return "a number";
  else
    return "an integer";
}

/// A plain field; `unset` (when given) is the value None stands for.
template <class T>
Keyword field(std::string name, T MeshOptions::*member, std::string doc, std::optional<T> unset = std::nullopt) {
  Keyword k{name, std::move(doc), {}, {}};
  k.set = [member, unset, name](MeshOptions& o, py::handle v) {
    if (v.is_none() && unset) {
      o.*member = *unset;
      return;
    }
    o.*member = cast_to<T>(v, name, kind_of<T>());
  };
  k.get = [member, unset](const MeshOptions& o) -> py::object {
    if (unset && o.*member == *unset) return py::none();
    return py::cast(o.*member);
  };
  return k;
}

/// A field holding one of a few names (method, stage, pillow).
template <class E>
Keyword named(const std::string& name, E MeshOptions::*member, E (*parse)(std::string_view),
              std::string_view (*name_of)(E), std::string doc) {
  Keyword k{name, std::move(doc), {}, {}};
  k.set = [member, parse, name](MeshOptions& o, py::handle v) {
    o.*member = parse(cast_to<std::string>(v, name, "a string"));
  };
  k.get = [member, name_of](const MeshOptions& o) -> py::object { return py::str(std::string(name_of(o.*member))); };
  return k;
}

}  // namespace

const std::vector<Keyword>& mesh_keywords() {
  static const std::vector<Keyword> keywords = {
      field<double>("cell_size", &MeshOptions::cell_size,
                    "cell edge in model units; None: from `cells` or chosen from the model's features", 0.0),
      field<std::int64_t>("cells", &MeshOptions::cells, "cells along the longest side of the model's box", 0),
      named<MeshMethod>("method", &MeshOptions::method, parse_method, method_name,
                        "'embed' (the paper's feature embedding), 'inout-inside' or 'inout-intersect' (baselines)"),
      named<MeshStage>("stage", &MeshOptions::stage, parse_stage, stage_name,
                       "'final' (completed: sheets, projection, smoothing) or 'base' (the embedded grid)"),
      named<PillowMode>("pillow", &MeshOptions::pillow, parse_pillow, pillow_name,
                        "final stage: boundary sheets 'curves', 'surfaces' or 'none'"),
      field<double>("min_quality", &MeshOptions::min_quality,
                    "final stage: smoothing stops when every hex has this scaled Jacobian"),
      field<int>("max_iterations", &MeshOptions::max_iterations, "final stage: most smoothing sweeps"),
      field<bool>("align", &MeshOptions::align, "rotate the model to its tightest bounding box first"),
      field<bool>("centre_grid", &MeshOptions::centre_grid, "centre the grid on the model's box"),
      field<int>("placement", &MeshOptions::placement, "try only this grid placement (0-3); None: each in turn", -1),
      field<double>("feature_angle", &MeshOptions::feature_angle_deg,
                    "triangle meshes: dihedral angle (degrees) of a feature edge"),
      field<double>("deflection", &MeshOptions::deflection,
                    "CAD tessellation chordal deflection (model units); None: a tenth of a cell", 0.0),
      field<std::int64_t>("cell_budget", &MeshOptions::cell_budget, "most cells the automatic resolution may choose"),
      field<double>("min_cell_size", &MeshOptions::min_cell_size,
                    "adaptive grid: smallest cell (model units); None: what the features want within hex_budget", 0.0),
      field<double>("max_cell_size", &MeshOptions::max_cell_size,
                    "adaptive grid: largest (base) cell (model units); None: from hex_budget", 0.0),
      field<std::int64_t>("hex_budget", &MeshOptions::hex_budget, "adaptive grid: most hexes in the base mesh"),
  };
  return keywords;
}

MeshOptions mesh_options(const py::dict& kwargs) {
  MeshOptions o;
  const auto& keywords = mesh_keywords();
  for (const auto& [key, value] : kwargs) {
    const auto name = key.cast<std::string>();
    const auto it = std::find_if(keywords.begin(), keywords.end(), [&](const Keyword& k) { return k.name == name; });
    if (it == keywords.end())
      throw py::type_error(fmt::format("hexembed.mesh() got an unexpected keyword argument '{}'", name));
    it->set(o, value);
  }
  return o;
}

py::dict keyword_defaults() {
  const MeshOptions defaults;
  py::dict d;
  for (const Keyword& k : mesh_keywords()) d[py::str(k.name)] = k.get(defaults);
  return d;
}

std::string keyword_docs() {
  const MeshOptions defaults;
  std::string out;
  for (const Keyword& k : mesh_keywords())
    out += fmt::format("    {}={}: {}\n", k.name, py::repr(k.get(defaults)).cast<std::string>(), k.doc);
  return out;
}

}  // namespace hexembed::python
