#!/usr/bin/env bash
# Fetches the model files gestureflow uses but does not commit, into third_party/ (git-ignored). Idempotent: a file
# already there with the right checksum is kept. Needs curl (tools/install_deps.sh installs it) and the npm registry.
#   third_party/mediapipe-hands/   the npm package @mediapipe/hands 0.4.1675469240 (Apache-2.0, Google): the
#                                  hand-landmark models of the robust plugin (hand_landmark_lite.tflite, _full), and
#                                  the palm detectors taken out of its packed assets (palm_detection_lite.tflite, _full)
# GF_NPM_REGISTRY (default https://registry.npmjs.org) may point at a mirror.
set -euo pipefail
cd "$(dirname "$0")/.."
registry=${GF_NPM_REGISTRY:-https://registry.npmjs.org}
dir=third_party/mediapipe-hands
version=0.4.1675469240
sha=bdd5be939c60cbd72a49f4b6141407683cf2a67263598e1a44757d70b3dfcb8a
stamp="$dir/.fetched-$version-$sha"
[ -f "$stamp" ] && [ -f "$dir/hand_landmark_lite.tflite" ] && exit 0
command -v curl >/dev/null || { echo "fetch_models: curl is missing (bash tools/install_deps.sh installs it)" >&2; exit 1; }
mkdir -p "$dir"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
url="$registry/@mediapipe/hands/-/hands-$version.tgz"
echo "fetch_models: $url"
if ! curl -sSfL --retry 3 -o "$tmp/hands.tgz" "$url"; then
  echo "fetch_models: could not download $url (the landmark pipeline and its tests need it; set GF_NPM_REGISTRY for a mirror)" >&2
  exit 1
fi
got=$(sha256sum "$tmp/hands.tgz" | cut -d' ' -f1)
if [ "$got" != "$sha" ]; then
  echo "fetch_models: $url has sha256 $got, expected $sha: not kept" >&2
  exit 1
fi
tar -xzf "$tmp/hands.tgz" -C "$tmp"
for f in hand_landmark_lite.tflite hand_landmark_full.tflite package.json README.md; do install -m 644 "$tmp/package/$f" "$dir/$f"; done
# The palm detectors are inside hands_solution_packed_assets.data at the offsets its loader script lists.
assets="$tmp/package/hands_solution_packed_assets.data"
loader="$tmp/package/hands_solution_packed_assets_loader.js"
for name in palm_detection_lite palm_detection_full; do
  range=$(grep -o "\"filename\": *\"[^\"]*/$name.tflite\", *\"start\": *[0-9]*, *\"end\": *[0-9]*" "$loader" | grep -o '[0-9]*, *"end": *[0-9]*' | tr -dc '0-9 ,' | tr ',' ' ')
  read -r start end <<<"$range"
  [ -n "${start:-}" ] && [ -n "${end:-}" ] || { echo "fetch_models: $name not found in the package's asset list" >&2; exit 1; }
  dd if="$assets" of="$dir/$name.tflite" bs=65536 iflag=skip_bytes,count_bytes skip="$start" count=$((end - start)) status=none
done
rm -f "$dir"/.fetched-*
touch "$stamp"
echo "fetch_models: $dir ($(ls "$dir" | tr '\n' ' '))"
