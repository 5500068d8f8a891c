#pragma once
/// @file crash.hpp
/// Naming the node a crash happened in. The runtime marks, per thread, the node whose open(), process() or
/// close() is running (CrashScope); install_crash_report() (the command does it at start) turns SIGSEGV, SIGBUS,
/// SIGFPE, SIGILL and SIGABRT into one line on stderr — `gestureflow: crashed (SIGSEGV) in node 'x' (Type) during
/// process()` — and exit code 1 (a runtime failure). Results written so far stay valid JSON Lines up to their last line; the
/// robots get no stop (see docs/reliability.md). GESTUREFLOW_CRASH=core re-raises the signal for a core dump.
#include "gf/types.hpp"

namespace gf {

class GF_API CrashScope {
 public:
  /// `who` and `phase` must outlive the scope (the runtime passes its node's label and a literal).
  CrashScope(const char* who, const char* phase) noexcept;
  ~CrashScope();
  CrashScope(const CrashScope&) = delete;
  CrashScope& operator=(const CrashScope&) = delete;

 private:
  const char *prev_who_, *prev_phase_;
};

/// The node (and phase) the calling thread is inside, or nullptr.
GF_API const char* node_in_progress(const char** phase = nullptr) noexcept;

/// Installs the crash report for the process (idempotent).
GF_API void install_crash_report();

}  // namespace gf
