#pragma once
// How the command asks glibc to keep large buffers. By default a block of 128 KiB or more (a 640x480 frame is
// 900 KiB; a 1920x1080 frame's labels are 8 MiB) comes from mmap and goes back to the system when freed (the
// threshold adapts upward only so far), and free memory at the top of the heap is trimmed: every frame then faults
// its buffers back in, thousands of minor page faults a frame at 1920x1080 with two threads (`gestureflow bench`
// shows them). With blocks up to 32 MiB from the heap and trimming only past 256 MiB free, the buffers are reused.
// One arena for all threads: glibc otherwise gives threads arenas of their own (up to 8 per core), and with
// trimming this lax each keeps its own free buffers; the main job (side_by_side.yaml, both robots) peaked 35 MB
// higher so (227-230 MB against 192-195 MB, 2026-12-21), with no difference in time (the nodes take their
// buffers from pools, so they rarely call malloc) nor in `gestureflow bench`'s side by side on 2 cores.
// A user's own GLIBC_TUNABLES malloc settings or MALLOC_*_ variables win; GESTUREFLOW_MALLOC=system turns this off.
#include <malloc.h>

#include <cstdlib>
#include <cstring>
#include <string>

namespace gf::cli {

inline std::string& malloc_tuning() {
  static std::string what = "glibc defaults";
  return what;
}

/// Applies the tuning (once, at start-up); malloc_tuning() says what was done.
inline void tune_malloc() {
  const char* own = std::getenv("GESTUREFLOW_MALLOC");
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  if (own && !std::strcmp(own, "system")) {
    malloc_tuning() = "glibc defaults (GESTUREFLOW_MALLOC=system)";
    return;
  }
  if ((tunables && std::strstr(tunables, "glibc.malloc.")) || std::getenv("MALLOC_MMAP_THRESHOLD_") ||
      std::getenv("MALLOC_TRIM_THRESHOLD_")) {
    malloc_tuning() = "the environment's malloc settings";
    return;
  }
#ifdef M_MMAP_THRESHOLD
  if (mallopt(M_MMAP_THRESHOLD, 32 << 20) == 1 && mallopt(M_TRIM_THRESHOLD, 256 << 20) == 1 &&
      mallopt(M_ARENA_MAX, 1) == 1)
    malloc_tuning() = "mmap threshold 32 MiB, trim threshold 256 MiB, one arena";
#endif
}

}  // namespace gf::cli
