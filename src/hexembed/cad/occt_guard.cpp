/// @file occt_guard.cpp
/// Signal-to-exception conversion around OpenCASCADE calls (see occt_brep.hpp: SignalGuard,
/// catch_signals). OCC_CONVERT_SIGNALS must be defined before Standard_ErrorHandler.hxx is first
/// included so that OCC_CATCH_SIGNALS registers a jump target (the Linux build of OpenCASCADE
/// converts signals by longjmp to the innermost registered handler).
#define OCC_CONVERT_SIGNALS 1  // NOLINT: must precede every OpenCASCADE include in this file
#include <OSD.hxx>
#include <Standard_ErrorHandler.hxx>
#include <Standard_Failure.hxx>

#include "hexembed/cad/occt_brep.hpp"

#include <array>
#include <csignal>
#include <mutex>

namespace hexembed::occt {

namespace {

/// The signals OSD::SetSignal installs handlers for on Linux (plus the usual suspects): saved and
/// restored around the guarded region.
constexpr std::array<int, 10> kGuardedSignals = {SIGFPE, SIGSEGV, SIGBUS, SIGILL,  SIGHUP,
                                                 SIGINT, SIGQUIT, SIGSYS, SIGTERM, SIGABRT};

/// Signals that ask the process to stop (a terminal, a job scheduler), not faults of the code.
bool is_stop_signal(int sig) { return sig == SIGINT || sig == SIGTERM || sig == SIGHUP || sig == SIGQUIT; }

struct SignalState {
  std::mutex mutex;
  int users = 0;
  std::array<struct sigaction, kGuardedSignals.size()> saved{};
  OSD_SignalMode saved_mode = OSD_SignalMode_AsIs;
};

SignalState& signal_state() {
  static SignalState s;
  return s;
}

}  // namespace

SignalGuard::SignalGuard() {
  SignalState& st = signal_state();
  std::lock_guard<std::mutex> lock(st.mutex);
  if (st.users++ > 0) return;
  for (std::size_t i = 0; i < kGuardedSignals.size(); ++i) sigaction(kGuardedSignals[i], nullptr, &st.saved[i]);
  st.saved_mode = OSD::SignalMode();
  OSD::SetSignal(OSD_SignalMode_Set, Standard_False);
  // The signals that ask the process to stop stay the process's: OpenCASCADE's handler would take a
  // SIGINT as a Ctrl-Break flag that nobody reads (the run went on to the end, output written), so
  // the caller's handler (the CLI's run limits) or the default action is put back for them.
  for (std::size_t i = 0; i < kGuardedSignals.size(); ++i)
    if (is_stop_signal(kGuardedSignals[i])) sigaction(kGuardedSignals[i], &st.saved[i], nullptr);
}

SignalGuard::~SignalGuard() {
  SignalState& st = signal_state();
  std::lock_guard<std::mutex> lock(st.mutex);
  if (--st.users > 0) return;
  for (std::size_t i = 0; i < kGuardedSignals.size(); ++i) sigaction(kGuardedSignals[i], &st.saved[i], nullptr);
  if (st.saved_mode == OSD_SignalMode_AsIs) OSD::SetSignal(OSD_SignalMode_AsIs, Standard_False);
}

void catch_signals(const std::function<void()>& body) {
  try {
    OCC_CATCH_SIGNALS
    body();
  } catch (const Standard_Failure&) {
    throw;
  }
}

}  // namespace hexembed::occt
