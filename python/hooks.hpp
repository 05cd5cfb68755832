#pragma once
/// @file hooks.hpp
/// The progress and cancel hooks of a run started from Python, safe on any thread. `hexembed.mesh`
/// releases the GIL while meshing; the pipeline calls its hooks on the calling thread and on worker
/// threads of its stages (pipeline/options.hpp), each of which takes the GIL for the Python callback.
/// Calls are serialised (one at a time, in the order they take the lock), throttled (a stage's fraction
/// reaches the callback when it has grown by 1 % or the stage changed) and never go backwards within a
/// stage. On the calling thread the hooks also let Python handle signals, so Ctrl-C stops a run.

#include "hexembed/pipeline/options.hpp"

#include <pybind11/pybind11.h>

#include <chrono>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

namespace hexembed::python {

/// Made and destroyed with the GIL held, on the thread that runs the pipeline; outlives the run.
class PythonHooks {
 public:
  /// `callback`: None or a callable `callback(stage: str, fraction: float)`; a return value of False
  /// cancels the run (hexembed.Cancelled), any other value (None) goes on.
  explicit PythonHooks(pybind11::object callback);
  ~PythonHooks();
  PythonHooks(const PythonHooks&) = delete;
  PythonHooks& operator=(const PythonHooks&) = delete;

  /// Installs the hooks in `options` (they refer to this object, which must outlive the run).
  void install(MeshOptions& options);

  /// With the GIL held, after the run: raises the Python exception the callback raised, or the one a
  /// signal handler raised (KeyboardInterrupt for Ctrl-C), if any (pybind11::error_already_set).
  void raise_pending();

 private:
  bool progress(std::string_view stage, double fraction);
  bool cancel();
  /// With the lock held: calls Python (taking the GIL); false when the run is to stop.
  bool call_python(std::string_view stage, double fraction);
  bool check_signals();

  pybind11::object callback_;
  std::thread::id caller_ = std::this_thread::get_id();
  std::mutex mutex_;
  bool stop_ = false;                                      ///< cancel from now on
  std::unique_ptr<pybind11::error_already_set> error_;     ///< raised in Python during the run
  std::string stage_;                                      ///< the last stage the callback saw
  double fraction_ = -1.0;                                 ///< and its fraction
  std::chrono::steady_clock::time_point signals_checked_;  ///< caller thread: last signal check
};

}  // namespace hexembed::python
