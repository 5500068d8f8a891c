#!/usr/bin/env bash
# Installs the Debian 12 packages gestureflow needs to build and test. Idempotent and quiet when all are present.
#   --with-ros    also ROS 1 (the ROS bag source and its tests; the TurtleBot bridge)
#   --with-xvfb   also Xvfb (the overlay window test under a virtual display)
#   --with-chromium  also Chromium (the test that renders `gestureflow compare --html` headless)
set -euo pipefail
EXTRA=()
for a in "$@"; do
  case "$a" in
    --with-ros) EXTRA+=(ros-core libroscpp-dev libgeometry-msgs-dev libsensor-msgs-dev librosbag-dev python3-geometry-msgs) ;;
    --with-xvfb) EXTRA+=(xvfb xauth) ;;
    --with-chromium) EXTRA+=(chromium fonts-dejavu-core) ;;
    *) echo "install_deps: unknown option $a (use --with-ros, --with-xvfb, --with-chromium)" >&2; exit 2 ;;
  esac
done
PKGS=(
  build-essential cmake ninja-build pkg-config clang dpkg-dev curl ca-certificates
  libopencv-dev opencv-data libyaml-cpp-dev libspdlog-dev libcli11-dev nlohmann-json3-dev
  libsvm-dev libsvm-tools libbullet-dev libdeflate-dev cyclonedds-dev cyclonedds-tools
  libgtest-dev libgmock-dev libbenchmark-dev
)
missing=()
PKGS+=("${EXTRA[@]}")
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "install_deps: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
  SUDO=sudo
fi
echo "install_deps: installing ${missing[*]}"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "install_deps: done"
