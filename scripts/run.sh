#!/usr/bin/env bash
# Builds roadloop (release) and runs it on the example scenes: validity, fill, preview and
# comparison of each, and an SVG picture of each in build/scenes-svg/.
# Installs missing Debian packages first.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)" >/dev/null
bin=build/release/cli/roadloop
out=build/scenes-svg
mkdir -p "$out"
for scene in scenes/*.json scenes/*.geojson; do
  name=$(basename "$scene")
  echo "== $scene"
  if "$bin" validate "$scene"; then
    "$bin" triangulate "$scene"
    "$bin" compare "$scene"
  fi
  "$bin" export "$scene" --svg "$out/${name%.*}.svg" || true
done
echo "SVG pictures: $out/"
