#!/usr/bin/env bash
# The README's quick start, on a fresh Debian 12 machine:
#   bash tools/quickstart.sh demo   installs the packages, builds, runs the main job (pipelines/side_by_side.yaml)
#                                   and a compare of P1 and P2 on a labeled synthetic dataset
#   bash tools/quickstart.sh test   installs the packages, builds, runs every test (what CI runs)
#   bash tools/quickstart.sh build  installs and builds only
# BUILD_DIR (default: build) and JOBS (default: all cores) may be set.
set -euo pipefail
cd "$(dirname "$0")/.."
what=${1:-demo}
BUILD_DIR=${BUILD_DIR:-build}
JOBS=${JOBS:-$(nproc)}
case "$what" in demo|test|build) ;; *) echo "usage: $0 demo|test|build" >&2; exit 2;; esac

bash tools/install_deps.sh
# MediaPipe's hand-landmark model (npm @mediapipe/hands) for the landmark pipeline, into third_party/ (git-ignored). Without
# a network the build and the rest go on, and its tests skip, saying so; CI must have it.
if ! bash tools/fetch_models.sh; then
  [ "${CI:-}" = true ] && exit 1
  echo "quickstart: the landmark model was not fetched; the landmark pipeline and its tests need it (bash tools/fetch_models.sh)" >&2
fi
# CI (CI=true) builds with line tables only (-g1: file:line in backtraces and sanitizer reports, no variable info):
# a quarter less compile time than RelWithDebInfo's -g, and the same code (GCC's output does not depend on -g).
debug_info=()
[ "${CI:-}" = true ] && debug_info=(-DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG")
cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DGF_WERROR=ON "${debug_info[@]}" >/dev/null
cmake --build "$BUILD_DIR" -j "$JOBS"

case "$what" in
  demo)
    # Both papers side by side on one stream, each driving its robot: out/side_by_side/ (video.mp4, plots, results,
    # summary.md); the end of the log says where each file is.
    "$BUILD_DIR/bin/gestureflow" run pipelines/side_by_side.yaml
    # P1 (its SVM trained here on the train persons) and P2 side by side on a labeled synthetic dataset.
    "$BUILD_DIR/bin/gestureflow" synth --out out/demo/data --per-class 30 --persons 10 --seed 1 --force
    "$BUILD_DIR/bin/gestureflow" compare --dataset out/demo/data/manifest.csv --train-split person --retrain \
        --models out/demo/models pipelines/p1_svm.yaml pipelines/p2_rules_digits.yaml \
        --json out/demo/compare.json --html out/demo/compare.html
    ;;
  test)
    ctest --test-dir "$BUILD_DIR" --output-on-failure -j "$JOBS" --timeout 600
    ;;
esac
