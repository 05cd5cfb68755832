#include "hooks.hpp"

namespace hexembed::python {

namespace py = pybind11;

namespace {

/// How often the calling thread lets Python handle signals (each check takes the GIL).
constexpr std::chrono::milliseconds kSignalPeriod{50};

/// A stage's fraction reaches the callback when it has grown by this much.
constexpr double kFractionStep = 0.01;

}  // namespace

PythonHooks::PythonHooks(py::object callback) : callback_(std::move(callback)) {
  if (!callback_.is_none() && !PyCallable_Check(callback_.ptr()))
    throw py::type_error("hexembed.mesh: progress must be callable as progress(stage, fraction)");
}

// The GIL is held (see the class comment): the callback and a pending error are released with it.
PythonHooks::~PythonHooks() = default;

void PythonHooks::install(MeshOptions& options) {
  // Plain pointers: copying these functions (the pipeline copies its options) must not touch Python objects.
  options.progress = [this](std::string_view stage, double fraction) { return progress(stage, fraction); };
  options.cancel = [this] { return cancel(); };
}

bool PythonHooks::progress(std::string_view stage, double fraction) {
  const std::lock_guard lock(mutex_);
  if (stop_) return false;
  if (callback_.is_none()) return true;
  const bool same_stage = stage == stage_;
  if (same_stage && (fraction <= fraction_ || (fraction - fraction_ < kFractionStep && fraction < 1.0))) return true;
  return call_python(stage, fraction);
}

bool PythonHooks::cancel() {
  const std::lock_guard lock(mutex_);
  if (stop_) return true;
  if (std::this_thread::get_id() != caller_) return false;  // Python handles signals on its main thread only
  const auto now = std::chrono::steady_clock::now();
  if (now - signals_checked_ < kSignalPeriod) return false;
  signals_checked_ = now;
  return !check_signals();
}

bool PythonHooks::call_python(std::string_view stage, double fraction) {
  stage_ = std::string(stage);
  fraction_ = fraction;
  const py::gil_scoped_acquire gil;
  try {
    const py::object answer = callback_(py::str(stage_), fraction);
    if (!answer.is_none()) {
      const int yes = PyObject_IsTrue(answer.ptr());
      if (yes < 0) throw py::error_already_set();
      stop_ = yes == 0;
    }
  } catch (py::error_already_set& e) {
    error_ = std::make_unique<py::error_already_set>(std::move(e));
    stop_ = true;
  }
  return !stop_;
}

bool PythonHooks::check_signals() {
  const py::gil_scoped_acquire gil;
  if (PyErr_CheckSignals() != 0) {
    error_ = std::make_unique<py::error_already_set>();
    stop_ = true;
  }
  return !stop_;
}

void PythonHooks::raise_pending() {
  if (!error_) return;
  py::error_already_set e = std::move(*error_);
  error_.reset();
  throw e;
}

}  // namespace hexembed::python
