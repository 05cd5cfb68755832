#pragma once
/// @file result.hpp
/// `hexembed.MeshResult`: what `hexembed.mesh` returns, a MeshResult (pipeline/mesh_model.hpp) seen from
/// Python. The mesh's arrays are read-only numpy views of the result's own storage (they keep it alive);
/// the figures are Python numbers, lists and dicts; `write` and `write_report` release the GIL.

#include <pybind11/pybind11.h>

namespace hexembed::python {

/// Adds the class `MeshResult` to `module`; `failed` is the exception `write` raises for a mesh that is
/// not valid (hexembed.MeshingFailed).
void bind_result(pybind11::module_& module, pybind11::handle failed);

}  // namespace hexembed::python
