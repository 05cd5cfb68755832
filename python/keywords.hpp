#pragma once
/// @file keywords.hpp
/// The keyword arguments of `hexembed.mesh` that set MeshOptions (pipeline/options.hpp): one table, so
/// that a new option is one line in keywords.cpp. Each keyword has the field's name (as MeshOptions
/// spells it, the CLI's option without `--` and with `_`), a one-line doc, a setter from a Python value
/// and the default as Python shows it (None where MeshOptions' default means "not set").

#include "hexembed/pipeline/options.hpp"

#include <pybind11/pybind11.h>

#include <functional>
#include <string>
#include <vector>

namespace hexembed::python {

/// One keyword argument of `hexembed.mesh`.
struct Keyword {
  std::string name;
  std::string doc;
  /// Sets the field from `value`. Throws pybind11::type_error naming the keyword when `value` has the
  /// wrong type; the values themselves are checked by `validate_mesh_options` (ValueError).
  std::function<void(MeshOptions&, pybind11::handle value)> set;
  /// The field's value in `options` as Python shows it.
  std::function<pybind11::object(const MeshOptions& options)> get;
};

/// Every keyword, in the order `help(hexembed.mesh)` lists them.
const std::vector<Keyword>& mesh_keywords();

/// MeshOptions from keyword arguments (defaults for those not given). Throws pybind11::type_error for an
/// unknown keyword or a value of the wrong type.
MeshOptions mesh_options(const pybind11::dict& kwargs);

/// The keywords' defaults, in order: {name: default}.
pybind11::dict keyword_defaults();

/// "name=default: doc" per keyword, one a line (for the docstring of `hexembed.mesh`).
std::string keyword_docs();

}  // namespace hexembed::python
