#include "gf/crash.hpp"

#include <signal.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>

namespace gf {

namespace {
thread_local const char* tl_who = nullptr;
thread_local const char* tl_phase = nullptr;
bool g_raise = false;

void put(const char* s) {
  if (!s) return;
  std::size_t n = std::strlen(s);
  while (n > 0) {
    const ssize_t w = ::write(2, s, n);
    if (w <= 0) return;
    s += w;
    n -= static_cast<std::size_t>(w);
  }
}

const char* signal_name(int sig) {
  switch (sig) {
    case SIGSEGV: return "SIGSEGV";
    case SIGBUS: return "SIGBUS";
    case SIGFPE: return "SIGFPE";
    case SIGILL: return "SIGILL";
    case SIGABRT: return "SIGABRT";
    default: return "a fatal signal";
  }
}

// Async-signal-safe: write(2), then _exit(1) (or the default action, for a core dump).
void on_crash(int sig) {
  put("\ngestureflow: crashed (");
  put(signal_name(sig));
  put(")");
  if (tl_who) {
    put(" in ");
    put(tl_who);
    put(" during ");
    put(tl_phase ? tl_phase : "a call");
    put(": a bug in that node's plugin; the results written so far are kept");
  } else {
    put(" outside any node");
  }
  put("\n");
  if (g_raise) {
    ::signal(sig, SIG_DFL);
    ::raise(sig);
  }
  ::_exit(1);  // a runtime failure (exit code 1), reported; not 128 + N, which means "stopped by a signal"
}
}  // namespace

CrashScope::CrashScope(const char* who, const char* phase) noexcept : prev_who_(tl_who), prev_phase_(tl_phase) {
  tl_who = who;
  tl_phase = phase;
}

CrashScope::~CrashScope() {
  tl_who = prev_who_;
  tl_phase = prev_phase_;
}

const char* node_in_progress(const char** phase) noexcept {
  if (phase) *phase = tl_phase;
  return tl_who;
}

void install_crash_report() {
  static bool done = false;
  if (done) return;
  done = true;
  const char* env = std::getenv("GESTUREFLOW_CRASH");
  g_raise = env && std::strcmp(env, "core") == 0;
  // The calling (main) thread gets a stack of its own for the handler, so a stack overflow there is reported too;
  // worker threads report every other crash on their own stacks.
  static char stack[64 * 1024];
  stack_t ss{};
  ss.ss_sp = stack;
  ss.ss_size = sizeof stack;
  ::sigaltstack(&ss, nullptr);
  struct sigaction sa {};
  sa.sa_handler = on_crash;
  sa.sa_flags = SA_ONSTACK | SA_RESETHAND;
  sigemptyset(&sa.sa_mask);
  for (int s : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT}) ::sigaction(s, &sa, nullptr);
}

}  // namespace gf
