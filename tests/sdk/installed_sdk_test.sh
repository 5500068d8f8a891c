#!/usr/bin/env bash
# The SDK as an outside developer meets it: install the build to a temporary prefix, then against that prefix only
#   - build and test docs/examples/my_plugin with g++ and with clang++, and load each build into the installed
#     gestureflow (the load check accepts a clang-built plugin: the ABI, not the compiler, decides);
#   - scaffold a plugin with `gestureflow new-plugin`, build and test it with both compilers;
#   - compile a program with `pkg-config gestureflow` alone;
#   - run the main job (pipelines/side_by_side.yaml) from the installed tree;
#   - build the .debs with cpack (gestureflow, and gestureflow-ros where the ROS bridges were built) and list their
#     contents and dependencies.
# Usage: installed_sdk_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
BUILD=$(cd "$1" && pwd)
SRC=$(cd "$2" && pwd)
WORK=$(mktemp -d /tmp/gf-sdk.XXXXXX)
trap 'rm -rf "$WORK"' EXIT
PREFIX=$WORK/prefix
step() { echo; echo "== $*"; }

step "install to $PREFIX"
cmake --install "$BUILD" --prefix "$PREFIX" >"$WORK/install.log"
test -f "$PREFIX/lib/cmake/gestureflow/gestureflowConfig.cmake"
test -f "$PREFIX/lib/pkgconfig/gestureflow.pc"
test -f "$PREFIX/include/gf/testing/node_runner.hpp"
test -f "$PREFIX/include/gf/testing/image_counter.hpp"
test -f "$PREFIX/lib/libgestureflow_testing.a"
test -x "$PREFIX/bin/gestureflow"
GF=$PREFIX/bin/gestureflow

build_and_test() {  # folder compiler build-dir
  cmake -S "$1" -B "$3" -G Ninja -DCMAKE_CXX_COMPILER="$2" -DCMAKE_PREFIX_PATH="$PREFIX" -DCMAKE_BUILD_TYPE=Release >"$3.log" 2>&1 ||
    { cat "$3.log"; return 1; }
  cmake --build "$3" >>"$3.log" 2>&1 || { cat "$3.log"; return 1; }
  ctest --test-dir "$3" --output-on-failure
}

for cxx in g++ clang++; do
  step "docs/examples/my_plugin with $cxx"
  build_and_test "$SRC/docs/examples/my_plugin" "$cxx" "$WORK/example-$cxx"
  GESTUREFLOW_PLUGIN_PATH="$WORK/example-$cxx" "$GF" inspect ConvexityFingerCount | head -3
done

step "gestureflow new-plugin my_scaffold"
"$GF" new-plugin my_scaffold --dir "$WORK"
for cxx in g++ clang++; do
  step "the scaffold with $cxx"
  build_and_test "$WORK/my_scaffold" "$cxx" "$WORK/scaffold-$cxx"
  GESTUREFLOW_PLUGIN_PATH="$WORK/scaffold-$cxx" "$GF" inspect MyScaffold | head -3
done
# A second scaffold into the same folder is refused, and says why.
if "$GF" new-plugin my_scaffold --dir "$WORK" 2>"$WORK/again.err"; then echo "new-plugin overwrote a folder"; exit 1; fi
grep -q "exists and is not empty" "$WORK/again.err"

step "pkg-config gestureflow"
export PKG_CONFIG_PATH=$PREFIX/lib/pkgconfig
pkg-config --modversion gestureflow
cat >"$WORK/pc.cpp" <<'CPP'
#include <cstdio>
#include "gf/version.hpp"
int main() { std::printf("core %s\n", gf::core_build_id()); }
CPP
# shellcheck disable=SC2046
g++ "$WORK/pc.cpp" -o "$WORK/pc" $(pkg-config --cflags --libs gestureflow)
LD_LIBRARY_PATH=$PREFIX/lib "$WORK/pc"

step "the main job from the installed tree"
(cd "$WORK" && "$GF" run "$PREFIX/share/gestureflow/pipelines/side_by_side.yaml" --set camera.sequence=1:2,5:2 2>&1 | tail -12)
test -s "$WORK/out/side_by_side/video.mp4"
test -s "$WORK/out/side_by_side/summary.md"

step "cpack -G DEB"
(cd "$WORK" && cpack -G DEB --config "$BUILD/CPackConfig.cmake" -B "$WORK/deb" >"$WORK/cpack.log" 2>&1) || { cat "$WORK/cpack.log"; exit 1; }
DEB=$(ls "$WORK"/deb/gestureflow_*.deb)
echo "$DEB"
dpkg-deb -I "$DEB"
dpkg-deb -c "$DEB" >"$WORK/contents.txt"
echo "contents: $(wc -l <"$WORK/contents.txt") entries, among them:"
awk '{print $6}' "$WORK/contents.txt" | grep -E 'bin/gestureflow$|libgestureflow_core|plugins/gf_.*\.so$|gestureflowConfig.cmake|gestureflow.pc|node_runner.hpp|side_by_side.yaml|LICENSE$'
for f in usr/bin/gestureflow usr/lib/pkgconfig/gestureflow.pc usr/lib/cmake/gestureflow/gestureflowConfig.cmake \
         usr/lib/gestureflow/plugins/gf_nao.so usr/share/gestureflow/pipelines/side_by_side.yaml; do
  grep -q " ./$f\$" "$WORK/contents.txt" || { echo "the .deb lacks $f"; exit 1; }
done
DEPENDS=$(dpkg-deb -f "$DEB" Depends)
echo "depends: $DEPENDS"
for d in libopencv-core libyaml-cpp libspdlog libbullet; do
  echo "$DEPENDS" | grep -q "$d" || { echo "the .deb does not depend on $d"; exit 1; }
done
if echo "$DEPENDS" | grep -Eq 'libros|librosbag|libddsc'; then echo "the main .deb depends on ROS or DDS libraries"; exit 1; fi
if grep -Eq 'plugins/gf_ros(2|bag)?\.so$' "$WORK/contents.txt"; then echo "the main .deb holds a ROS plugin"; exit 1; fi

# The ROS bridges, where they were built, are their own package that depends on this version of the main one.
ROS_PLUGINS=$(cd "$BUILD/lib/gestureflow/plugins" && ls gf_ros.so gf_rosbag.so gf_ros2.so 2>/dev/null || true)
if [ -n "$ROS_PLUGINS" ]; then
  ROSDEB=$(ls "$WORK"/deb/gestureflow-ros_*.deb)
  echo "$ROSDEB"
  dpkg-deb -c "$ROSDEB" >"$WORK/ros-contents.txt"
  for p in $ROS_PLUGINS; do
    grep -q " ./usr/lib/gestureflow/plugins/$p\$" "$WORK/ros-contents.txt" || { echo "gestureflow-ros lacks $p"; exit 1; }
  done
  ROSDEPS=$(dpkg-deb -f "$ROSDEB" Depends)
  echo "gestureflow-ros depends: $ROSDEPS"
  echo "$ROSDEPS" | grep -q "gestureflow (= " || { echo "gestureflow-ros does not depend on gestureflow"; exit 1; }
else
  echo "no ROS plugin was built: no gestureflow-ros package"
  if ls "$WORK"/deb/gestureflow-ros_*.deb >/dev/null 2>&1; then echo "a gestureflow-ros package with nothing in it"; exit 1; fi
fi
echo; echo "installed SDK: all checks passed"
