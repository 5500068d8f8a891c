#!/usr/bin/env bash
# Builds gestureflow with sanitizers and runs test suites there.
#   bash tools/sanitize.sh                        ASan + UBSan (build-asan/): core_tests io_tests pipeline_tests
#   bash tools/sanitize.sh SUITE[:FILTER] ...     ASan + UBSan on those suites (gtest filter after the colon)
#   bash tools/sanitize.sh --thread [SUITE[:FILTER] ...]
#                                                 ThreadSanitizer (build-tsan/); default: the scheduler's tests
#                                                 (core_tests:Scheduler.*:Reconfigure.*:Threads.*:Lossless.*:Latency.*)
# SANITIZE_BUILD_DIR overrides the build folder. ASan builds every plugin beside the suites (they load them).
# ASan takes about 4 min to build and 3 to test on 2 cores; CI runs the ThreadSanitizer default (ctest tsan_*).
set -euo pipefail
cd "$(dirname "$0")/.."
mode=address
if [ "${1:-}" = --thread ]; then mode=thread; shift; fi
if [ "${1:-}" = --build-only ]; then build_only=1; shift; else build_only=0; fi
if [ $mode = thread ]; then
  FLAGS="-fsanitize=thread -fno-omit-frame-pointer -O1 -g"
  LINK="-fsanitize=thread"
  BUILD=${SANITIZE_BUILD_DIR:-build-tsan}
  suites=("${@:-core_tests:Scheduler.*:Reconfigure.*:Threads.*:Lossless.*:Latency.*}")
else
  FLAGS="-fsanitize=address,undefined -fno-omit-frame-pointer -O1"
  LINK="-fsanitize=address,undefined"
  BUILD=${SANITIZE_BUILD_DIR:-build-asan}
  if [ $# -gt 0 ]; then suites=("$@"); else suites=(core_tests io_tests pipeline_tests); fi
fi
[ "${CI:-}" = true ] || bash tools/install_deps.sh
cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS="$FLAGS" \
  -DCMAKE_EXE_LINKER_FLAGS="$LINK" -DCMAKE_SHARED_LINKER_FLAGS="$LINK" -DCMAKE_MODULE_LINKER_FLAGS="$LINK" >/dev/null
targets=()
for s in "${suites[@]}"; do targets+=("${s%%:*}"); done
# ASan runs suites that load every plugin; the scheduler's tests need only what core_tests depends on.
[ $mode = address ] && targets+=(gestureflow gf_plugins_all)
cmake --build "$BUILD" --target "${targets[@]}" -- -j "${JOBS:-$(nproc)}" | tail -1
[ $build_only = 1 ] && exit 0
# Full unwinding on malloc: fast unwinding leaves frames of third-party libraries unnamed, so suppressions miss.
export ASAN_OPTIONS=detect_leaks=1:fast_unwind_on_malloc=0 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export LSAN_OPTIONS=suppressions=$PWD/tools/lsan.supp
# A data race or a lock-order inversion fails the suite (exit 66), with both stacks.
export TSAN_OPTIONS="halt_on_error=1 exitcode=66 second_deadlock_stack=1"
# OpenCV probes GStreamer for cameras; its plugins leak and are unloaded (unnamed frames no suppression matches).
export OPENCV_VIDEOIO_PRIORITY_GSTREAMER=0
rc=0
for s in "${suites[@]}"; do
  suite=${s%%:*}
  filter='*'
  [ "$suite" != "$s" ] && filter=${s#*:}
  echo "== $suite ($mode sanitizer, filter $filter)"
  "$BUILD/bin/$suite" --gtest_brief=1 --gtest_filter="$filter" || rc=1
done
[ $rc = 0 ] && echo "sanitize: $mode: clean" || echo "sanitize: $mode: FAILED"
exit $rc
