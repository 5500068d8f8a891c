#!/usr/bin/env bash
# Fuzzes one of gestureflow's input parsers with libFuzzer (Debian's clang), under AddressSanitizer and
# UndefinedBehaviorSanitizer, in the clang build it shares with tools/sanitize.sh (FUZZ_BUILD_DIR, default build-fuzz/).
#   bash tools/fuzz.sh TARGET SECONDS     TARGET: pipeline_yaml manifest model label_track image_decode tflite, or all
#   bash tools/fuzz.sh --build            configure and build the targets only
# Seeds: the repository's pipelines and golden invalid files (pipeline_yaml) and valid inputs each target writes
# itself (GF_FUZZ_WRITE_SEEDS); the corpus grows in FUZZ_BUILD_DIR/corpus/TARGET across runs. A crash, a leak or a
# hang over 10 s fails the run and leaves the input in FUZZ_BUILD_DIR/crashes/TARGET/ (re-run it: the target's
# binary takes the file as its argument). Prints executions, coverage and corpus size per target.
set -euo pipefail
cd "$(dirname "$0")/.."
SRC=$PWD
BUILD=${FUZZ_BUILD_DIR:-build-fuzz}
TARGETS=(pipeline_yaml manifest model label_track image_decode tflite)
usage() { echo "usage: $0 TARGET SECONDS | all SECONDS | --build   (TARGET: ${TARGETS[*]})" >&2; exit 2; }
[ $# -ge 1 ] || usage
if ! command -v clang++ >/dev/null || ! ls /usr/lib/llvm-*/lib/clang/*/lib/linux/libclang_rt.fuzzer-x86_64.a >/dev/null 2>&1; then
  echo "fuzz: needs clang with libFuzzer (apt-get install clang)" >&2
  exit 1
fi

build() {
  bash tools/san_configure.sh "$BUILD"  # shared with tools/sanitize.sh (its ASan + UBSan suites)
  echo "fuzz: building the targets in $BUILD"
  cmake --build "$BUILD" --target fuzzers -- -j "${JOBS:-$(nproc)}" | tail -1
}

run() {  # TARGET SECONDS
  local t=$1 secs=$2 bin="$BUILD/bin/fuzz_$1"
  local seeds="$BUILD/seeds/$t" corpus="$BUILD/corpus/$t" crashes="$BUILD/crashes/$t"
  mkdir -p "$seeds" "$corpus" "$crashes"
  rm -f "$seeds"/*
  GF_FUZZ_WRITE_SEEDS="$seeds" "$bin" -runs=0 >/dev/null 2>&1 || true
  if [ "$t" = pipeline_yaml ]; then
    for f in pipelines/*.yaml tests/data/invalid/*.yaml docs/examples/*.yaml; do
      [ -f "$f" ] && cp "$f" "$seeds/$(echo "$f" | tr / _)"
    done
  fi
  local log="$BUILD/fuzz_$t.log"
  echo "fuzz: $t for $secs s ($(ls "$seeds" | wc -l) seeds, $(ls "$corpus" | wc -l) in the corpus)"
  # GStreamer's probing leaks are not ours; OpenCV's decoders run single-threaded here.
  export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=1}
  export LSAN_OPTIONS=suppressions=$SRC/tools/lsan.supp OPENCV_VIDEOIO_PRIORITY_GSTREAMER=0
  export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
  local rc=0
  "$bin" -max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 \
    -artifact_prefix="$crashes/" "$corpus" "$seeds" >"$log" 2>&1 || rc=$?
  local execs cov
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | grep -o '[0-9]*' || echo "?")
  echo "fuzz: $t: $execs executions, coverage $cov edges, corpus $(ls "$corpus" | wc -l) inputs, exit $rc"
  if [ $rc -ne 0 ]; then
    echo "fuzz: $t FAILED; the input is in $crashes/ and the report in $log:" >&2
    grep -E "ERROR|SUMMARY|==[0-9]+==|#[0-9]+ 0x" "$log" | head -30 >&2
    return 1
  fi
}

if [ "$1" = --build ]; then build; exit 0; fi
[ $# -eq 2 ] || usage
[[ "$2" =~ ^[0-9]+$ ]] || usage
build
if [ "$1" = all ]; then
  rc=0
  for t in "${TARGETS[@]}"; do run "$t" "$2" || rc=1; done
  exit $rc
fi
printf '%s\n' "${TARGETS[@]}" | grep -qx "$1" || usage
run "$1" "$2"
