#!/usr/bin/env bash
# Builds gestureflow with sanitizers and runs test suites there.
#   bash tools/sanitize.sh                        ASan + UBSan over every test suite (the long end-to-end tests too)
#   bash tools/sanitize.sh --quick                the same without the long end-to-end tests (what CI runs)
#   bash tools/sanitize.sh --long                 only those long end-to-end tests (by hand: with them CI would
#                                                 take over an hour on 2 cores)
#   bash tools/sanitize.sh SUITE[:FILTER] ...     ASan + UBSan on those suites (gtest filter after the colon)
#   bash tools/sanitize.sh --thread [SUITE[:FILTER] ...]
#                                                 ThreadSanitizer (build-tsan/); default (what CI runs): the
#                                                 scheduler's, the robots' and compare's threaded tests
#                                                 (tests/tsan_suites.txt); a suite named without a filter gets its
#                                                 filter from there, SUITE:'*' the whole suite
#   --build-only (after the mode) configures and builds, runs nothing; --no-build runs what is built (ctest's
#   asan_* tests, one per suite, after asan_build).
# ASan + UBSan builds in the fuzzers' build (FUZZ_BUILD_DIR, default build-fuzz/: clang, one configure, written by
# tools/san_configure.sh for both), so tools/fuzz.sh and this script compile the core and the plugins once.
# SANITIZE_BUILD_DIR overrides the build folder. Every plugin and the command are built beside the suites (they load
# them). On 2 cores: about 12 min to build everything, --quick about 14 min to run (docs/reliability.md).
set -euo pipefail
cd "$(dirname "$0")/.."
mode=address
subset=all  # all, quick (without the long end-to-end tests) or long (only those)
if [ "${1:-}" = --thread ]; then mode=thread; shift; fi
if [ "${1:-}" = --quick ]; then subset=quick; shift; fi
if [ "${1:-}" = --long ]; then subset=long; shift; fi
build_only=0
no_build=0
if [ "${1:-}" = --build-only ]; then build_only=1; shift; fi
if [ "${1:-}" = --no-build ]; then no_build=1; shift; fi
[ "${CI:-}" = true ] || [ $no_build = 1 ] || bash tools/install_deps.sh

# The long end-to-end tests --quick leaves out (each over a minute without a sanitizer, 5-10x that under one). The
# code they drive is covered by shorter tests in the same suites, which run.
QUICK_SKIP_readme_tests='*'
QUICK_SKIP_robust_tests='RobustPipelines.SmoothedGesturesDriveTheRobotsThroughTheirScripts:RobustPipelines.DigitsPersonSplitBeatsP1AndP2'
QUICK_SKIP_compare_tests='CompareGallery.TwoThousandImagesFourPipelinesPageUnder3MB'
QUICK_SKIP_robot_tests='NaoMotion.ShortSweepOfRandomSequencesWithPreemptionNeverFalls:SideBySide.BothRobotsDoWhatTheScriptedGesturesSay:NaoPipeline.P1NaoRunsItsScriptExactlyAndNeverFalls'
ALL_SUITES=(core_tests io_tests pipeline_tests robot_tests compare_tests robust_tests expectations_tests bad_input_tests
            sdk_tests readme_tests ros_tests ros_twist_tests ros2_tests)

# ThreadSanitizer's default (what CI runs, one ctest per suite): the suites and filters of tests/tsan_suites.txt.
TSAN_LIST=tests/tsan_suites.txt
tsan_filter() { grep -v '^#' "$TSAN_LIST" | grep "^$1:" | head -1 | cut -d: -f2- || true; }

if [ $mode = thread ]; then
  BUILD=${SANITIZE_BUILD_DIR:-build-tsan}
  if [ $# -gt 0 ]; then
    suites=("$@")
  else
    mapfile -t suites < <(grep -v -e '^#' -e '^$' "$TSAN_LIST" | cut -d: -f1)
  fi
  for i in "${!suites[@]}"; do
    if [[ ${suites[$i]} != *:* ]]; then
      f=$(tsan_filter "${suites[$i]}")
      [ -n "$f" ] && suites[$i]="${suites[$i]}:$f"
    fi
  done
  # Line tables only (-g1: file:line in every report, no variable info): a quarter less compile time than -g.
  FLAGS="-fsanitize=thread -fno-omit-frame-pointer -O1"
  LINK="-fsanitize=thread"
  [ $no_build = 1 ] || cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS="$FLAGS" \
    -DCMAKE_CXX_FLAGS_DEBUG=-g1 -DCMAKE_C_FLAGS_DEBUG=-g1 \
    -DCMAKE_EXE_LINKER_FLAGS="$LINK" -DCMAKE_SHARED_LINKER_FLAGS="$LINK" -DCMAKE_MODULE_LINKER_FLAGS="$LINK" >/dev/null
else
  BUILD=${SANITIZE_BUILD_DIR:-${FUZZ_BUILD_DIR:-build-fuzz}}
  [ $no_build = 1 ] || bash tools/san_configure.sh "$BUILD"
  if [ $# -gt 0 ]; then
    suites=("$@")
  else
    suites=()
    for s in "${ALL_SUITES[@]}"; do  # the ROS suites exist where ROS does
      if ninja -C "$BUILD" -t query "$s" >/dev/null 2>&1; then suites+=("$s"); fi
    done
  fi
fi
if [ $subset = long ] && [ $# = 0 ]; then  # --long: the suites that have long tests
  suites=()
  for s in "${ALL_SUITES[@]}"; do
    skip_var=QUICK_SKIP_$s
    [ -n "${!skip_var:-}" ] && suites+=("$s")
  done
fi
targets=()
for s in "${suites[@]}"; do
  skip_var=QUICK_SKIP_${s%%:*}
  [ $subset = quick ] && [ "${!skip_var:-}" = '*' ] && continue  # not run: not built
  [ $subset = long ] && [ -z "${!skip_var:-}" ] && continue      # no long tests
  targets+=("${s%%:*}")
done
# ASan runs every suite: the command and every plugin are built beside them. A TSan run builds only its suites: each
# suite depends on the plugins it loads and on the command (add_dependencies in tests/CMakeLists.txt), so the robust,
# ROS and rosbag plugins, which the TSan filters do not reach, are not compiled a second time.
[ $mode = address ] && [ ${#targets[@]} -gt 0 ] && targets+=(gestureflow gf_plugins_all)
if [ $no_build = 0 ]; then
  echo "sanitize: building ${targets[*]} in $BUILD"
  cmake --build "$BUILD" --target "${targets[@]}" -- -j "${JOBS:-$(nproc)}" | tail -1
  if [ $mode = thread ]; then
    # A plugin this run did not build but an earlier one did is older than the core it would load into: after a
    # change to the core it has the old ABI, and the command refuses to start beside a rejected plugin. Drop it.
    core=$(ls "$BUILD"/lib/libgestureflow_core.so.*.* 2>/dev/null | head -1)
    if [ -n "$core" ]; then
      find "$BUILD/lib/gestureflow/plugins" -name '*.so' ! -newer "$core" -print -delete 2>/dev/null |
        sed 's/^/sanitize: dropped a plugin older than the core (not built by this run): /'
    fi
  fi
fi
[ $build_only = 1 ] && exit 0
# Full unwinding on malloc: fast unwinding leaves frames of third-party libraries unnamed, so suppressions miss.
# --long unwinds fast (1.5x faster: 140 s instead of 216 s for the 2,000-image gallery): its tests drive code the
# other tests check with full stacks, and none of them has needed a suppression that fast unwinding misses.
unwind=0
[ $subset = long ] && unwind=1
export ASAN_OPTIONS=detect_leaks=1:fast_unwind_on_malloc=$unwind UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export LSAN_OPTIONS=suppressions=$PWD/tools/lsan.supp
# A data race or a lock-order inversion fails the suite (exit 66), with both stacks.
export TSAN_OPTIONS="halt_on_error=1 exitcode=66 second_deadlock_stack=1 suppressions=$PWD/tools/tsan.supp"
# OpenCV probes GStreamer for cameras; its plugins leak and are unloaded (unnamed frames no suppression matches).
export OPENCV_VIDEOIO_PRIORITY_GSTREAMER=0
rc=0
failed=()
t_all=$SECONDS
# LeakSanitizer's stop-the-world tracer itself sometimes dies at exit ("Tracer caught signal 11", then "LeakSanitizer
# has encountered a fatal error") after every test has passed: a known intermittent fault of LSan's ptrace-based
# tracer (google/sanitizers#1353), not a leak or an error it found. Only then, and once, the suite runs again, as two
# gtest shards (each test once, under the same sanitizer and leak check): the crash follows the process's whole run
# (robust_tests at 48be584 hit it on every full run and on no subset tried), so a plain rerun would crash again. A
# finding (an ASan/UBSan/TSan report, a leak report, a failed test) never reruns.
tracer_crash_only() {
  grep -q 'Tracer caught signal' "$1" && grep -q 'LeakSanitizer has encountered a fatal error' "$1" &&
    grep -q '^\[  PASSED  \]' "$1" &&
    ! grep -qE 'ERROR: (AddressSanitizer|LeakSanitizer: detected)|runtime error:|WARNING: ThreadSanitizer|^\[  FAILED  \]' "$1"
}
run_log=$(mktemp)
trap 'rm -f "$run_log"' EXIT
run_suite() {
  local ok
  "$BUILD/bin/$suite" --gtest_brief=1 --gtest_filter="$filter" 2>&1 | tee "$run_log"
  ok=${PIPESTATUS[0]}
  if [ "$ok" != 0 ] && tracer_crash_only "$run_log"; then
    echo "== $suite: every test passed, then LeakSanitizer's own tracer crashed at exit (not a finding); running it once more, in two shards"
    ok=0
    for shard in 0 1; do
      GTEST_TOTAL_SHARDS=2 GTEST_SHARD_INDEX=$shard "$BUILD/bin/$suite" --gtest_brief=1 --gtest_filter="$filter" 2>&1 | tee "$run_log"
      [ "${PIPESTATUS[0]}" = 0 ] || ok=1
    done
  fi
  return "$ok"
}
for s in "${suites[@]}"; do
  suite=${s%%:*}
  filter='*'
  [ "$suite" != "$s" ] && filter=${s#*:}
  if [ $subset = quick ]; then
    skip_var=QUICK_SKIP_$suite
    skip=${!skip_var:-}
    if [ "$skip" = '*' ]; then
      echo "== $suite: left out by --quick (long end-to-end runs; bash tools/sanitize.sh $suite runs it)"
      continue
    fi
    [ -n "$skip" ] && filter="$filter-$skip"
  elif [ $subset = long ]; then
    skip_var=QUICK_SKIP_$suite
    filter=${!skip_var:-}
    if [ -z "$filter" ]; then
      echo "== $suite: no long end-to-end tests (--long runs only those)"
      continue
    fi
  fi
  echo "== $suite ($mode sanitizer, filter $filter)"
  t0=$SECONDS
  if run_suite; then
    echo "== $suite: clean in $((SECONDS - t0)) s"
  else
    rc=1
    failed+=("$suite")
    echo "== $suite: FAILED after $((SECONDS - t0)) s"
  fi
done
if [ $rc = 0 ]; then
  echo "sanitize: $mode: clean (${#suites[@]} suites, $((SECONDS - t_all)) s)"
else
  echo "sanitize: $mode: FAILED in ${failed[*]}"
fi
exit $rc
