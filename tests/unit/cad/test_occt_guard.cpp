// cad/occt_guard.cpp: while a SignalGuard is alive, OpenCASCADE's handlers take the fault signals,
// but SIGINT, SIGTERM, SIGHUP and SIGQUIT stay with the handler the process had (a Ctrl-C during a
// STEP read used to be swallowed by OpenCASCADE as a Ctrl-Break flag, and the run went on to write
// its output); everything is as before once the guard ends.
#include "hexembed/cad/occt_brep.hpp"

#include <gtest/gtest.h>

#include <csignal>

namespace hexembed {
namespace {

extern "C" void test_handler(int /*sig*/) {}

using Handler = void (*)(int);

Handler handler_of(int sig) {
  struct sigaction sa {};
  sigaction(sig, nullptr, &sa);
  return sa.sa_handler;
}

TEST(SignalGuard, LeavesTheStopSignalsToTheProcessAndRestoresTheFaultSignals) {
  struct sigaction mine {
  }, old_int{}, old_term{};
  mine.sa_handler = test_handler;
  sigemptyset(&mine.sa_mask);
  sigaction(SIGINT, &mine, &old_int);
  sigaction(SIGTERM, &mine, &old_term);
  const Handler segv_before = handler_of(SIGSEGV);
  {
    const occt::SignalGuard guard;
    EXPECT_EQ(handler_of(SIGINT), &test_handler);
    EXPECT_EQ(handler_of(SIGTERM), &test_handler);
    EXPECT_NE(handler_of(SIGSEGV), segv_before) << "OpenCASCADE converts faults while the guard lives";
  }
  EXPECT_EQ(handler_of(SIGINT), &test_handler);
  EXPECT_EQ(handler_of(SIGSEGV), segv_before);
  sigaction(SIGINT, &old_int, nullptr);
  sigaction(SIGTERM, &old_term, nullptr);
}

}  // namespace
}  // namespace hexembed
