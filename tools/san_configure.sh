#!/usr/bin/env bash
# Configures DIR as the AddressSanitizer + UndefinedBehaviorSanitizer build that tools/fuzz.sh and
# tools/sanitize.sh share: Debian's clang, -O1 with line tables (file:line in every report, a sixth less compile
# time than full -g), coverage instrumentation for libFuzzer on every
# object (fuzzer-no-link: the test binaries link without libFuzzer and ignore it), UBSan fatal. Both scripts then
# build only the targets they run, so the core and the plugins are compiled once for both.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${1:?usage: san_configure.sh DIR}
if ! command -v clang++ >/dev/null; then
  echo "sanitize: needs clang (apt-get install clang)" >&2
  exit 1
fi
flags="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -O1"
link="-fsanitize=address,undefined"
[ -f "$BUILD/build.ninja" ] || echo "sanitize: configuring $BUILD (clang, ASan + UBSan, libFuzzer coverage)"
CC=clang CXX=clang++ cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Debug -DGF_BUILD_FUZZERS=ON -DGF_BUILD_TESTS=ON \
  -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_C_FLAGS="$flags" \
  -DCMAKE_CXX_FLAGS_DEBUG=-gline-tables-only -DCMAKE_C_FLAGS_DEBUG=-gline-tables-only -DCMAKE_EXE_LINKER_FLAGS="$link" \
  -DCMAKE_SHARED_LINKER_FLAGS="$link" -DCMAKE_MODULE_LINKER_FLAGS="$link" >/dev/null
