#!/usr/bin/env bash
# Builds gestureflow with AddressSanitizer + UndefinedBehaviorSanitizer in build-asan/ and runs the test suites
# there. Slower than the normal run (about 4 min to build and 3 to test on 2 cores); not part of CI.
#   bash tools/sanitize.sh            all suites
#   bash tools/sanitize.sh core_tests one suite
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install_deps.sh
FLAGS="-fsanitize=address,undefined -fno-omit-frame-pointer -O1"
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS="$FLAGS" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DCMAKE_MODULE_LINKER_FLAGS="-fsanitize=address,undefined" >/dev/null
suites=("${@:-core_tests io_tests pipeline_tests}")
# shellcheck disable=SC2068
cmake --build build-asan --target ${suites[@]} gestureflow
# Full unwinding on malloc: fast unwinding leaves frames of third-party libraries unnamed, so suppressions miss.
export ASAN_OPTIONS=detect_leaks=1:fast_unwind_on_malloc=0 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export LSAN_OPTIONS=suppressions=$PWD/tools/lsan.supp
# OpenCV probes GStreamer for cameras; its plugins leak and are unloaded (unnamed frames no suppression matches).
export OPENCV_VIDEOIO_PRIORITY_GSTREAMER=0
rc=0
# shellcheck disable=SC2068
for s in ${suites[@]}; do
  echo "== $s"
  build-asan/bin/"$s" --gtest_brief=1 || rc=1
done
exit $rc
