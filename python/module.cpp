// The Python module `hexembed._hexembed` (imported by the package hexembed/__init__.py): `mesh`, the result
// class (result.cpp), the keywords of MeshOptions (keywords.cpp) and hexembed's exceptions as Python ones:
//   InvalidInput -> ValueError, IOError -> OSError, TopologyError -> hexembed.TopologyError (RuntimeError),
//   ResourceError -> hexembed.ResourceError (RuntimeError), Cancelled -> hexembed.Cancelled (RuntimeError),
// each with the library's one-line message (the one the CLI prints after "hexembed: error: ").
#include "hooks.hpp"
#include "keywords.hpp"
#include "result.hpp"

#include "hexembed/core/errors.hpp"
#include "hexembed/pipeline/mesh_model.hpp"

#include <pybind11/pybind11.h>
#include <pybind11/stl/filesystem.h>
#include <tbb/global_control.h>

#include <memory>
#include <optional>

namespace py = pybind11;

namespace hexembed::python {

namespace {

/// `hexembed.mesh(path, progress=None, threads=None, **keywords)`.
std::unique_ptr<MeshResult> mesh(const std::filesystem::path& path, const py::object& progress,
                                 const py::object& threads, const py::kwargs& keywords) {
  MeshOptions options = mesh_options(keywords);
  std::optional<tbb::global_control> limit;
  if (!threads.is_none()) {
    const int n = threads.cast<int>();
    if (n < 0) throw py::value_error("hexembed.mesh: threads must be at least 0 (0 or None: all cores)");
    if (n > 0) limit.emplace(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(n));
  }
  PythonHooks hooks(progress);
  hooks.install(options);
  std::unique_ptr<MeshResult> result;
  try {
    const py::gil_scoped_release release;
    result = std::make_unique<MeshResult>(mesh_model(path, options));
  } catch (const Cancelled&) {
    hooks.raise_pending();  // the callback's own exception, or KeyboardInterrupt
    throw;
  }
  hooks.raise_pending();  // raised after the run's last safe point
  return result;
}

std::string mesh_doc() {
  return "mesh(path, *, progress=None, threads=None, **options) -> MeshResult\n\n"
         "Meshes the model in `path` (STEP, IGES, BREP, STL, OBJ, OFF, PLY) as `hexembed mesh` does: resolution, "
         "grid placements, feature embedding, completion, verification, diagnostics. The GIL is released while it "
         "runs. A model that cannot be meshed entity by entity gives a result with ok False and its diagnostics.\n\n"
         "progress: None or progress(stage: str, fraction: float), called (with the GIL, possibly from worker "
         "threads, one call at a time) as stages advance; returning False cancels (hexembed.Cancelled); an "
         "exception it raises stops the run and is raised. Ctrl-C stops a run with KeyboardInterrupt.\n"
         "threads: most worker threads (None or 0: all cores); the mesh does not depend on it.\n\n"
         "options (MeshOptions):\n" +
         keyword_docs() +
         "\nRaises ValueError (bad input or options), OSError (unreadable file), hexembed.TopologyError, "
         "hexembed.ResourceError (the grid does not fit in memory), hexembed.Cancelled.";
}

void register_exceptions(py::module_& m) {
  py::register_exception<TopologyError>(m, "TopologyError", PyExc_RuntimeError);
  py::register_exception<ResourceError>(m, "ResourceError", PyExc_RuntimeError);
  py::register_exception<Cancelled>(m, "Cancelled", PyExc_RuntimeError);
  // InvalidInput is a std::invalid_argument, which pybind11 raises as ValueError with its message.
  // By value: pybind11 takes a void (*)(std::exception_ptr).
  py::register_exception_translator([](std::exception_ptr p) {  // NOLINT(performance-unnecessary-value-param)
    try {
      if (p) std::rethrow_exception(p);
    } catch (const IOError& e) {
      PyErr_SetString(PyExc_OSError, e.what());
    }
  });
}

}  // namespace

}  // namespace hexembed::python

PYBIND11_MODULE(_hexembed, m) {
  using namespace hexembed::python;
  m.doc() = "hexembed: all-hexahedral meshes of CAD models, topologically equivalent to the B-Rep";
  m.attr("__version__") = HEXEMBED_VERSION;
  register_exceptions(m);
  const auto failed = py::reinterpret_steal<py::object>(
      PyErr_NewException("hexembed._hexembed.MeshingFailed", PyExc_RuntimeError, nullptr));
  m.attr("MeshingFailed") = failed;  // the module keeps it alive for the handle bind_result keeps
  bind_result(m, failed);
  m.def("mesh", &mesh, py::arg("path"), py::kw_only(), py::arg("progress") = py::none(),
        py::arg("threads") = py::none(), mesh_doc().c_str());
  m.def("option_defaults", &keyword_defaults, "The keyword options of mesh() and their defaults, in order.");
}
