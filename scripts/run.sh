#!/usr/bin/env bash
# Builds roadloop (release) and opens the viewer on the default scene (or the scene given).
# Without a display it runs the headless report instead: validity, fill, comparison and an SVG
# of every scene in scenes/. Installs missing Debian packages first.
# Usage: scripts/run.sh [SCENE]      scripts/run.sh --report
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)" >/dev/null
bin=build/release/cli/roadloop
view=build/release/viewer/roadloop-view

if [ "${1:-}" != "--report" ] && { [ -n "${DISPLAY:-}" ] || [ -n "${WAYLAND_DISPLAY:-}" ]; }; then
  exec "$view" "${1:-scenes/oval.json}"
fi
[ "${1:-}" = "--report" ] || echo "roadloop: no display; running the headless report (scripts/run.sh --report)" >&2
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
  "$bin" render "$scene" --out "$out/${name%.*}.png" || true
done
echo "pictures: $out/"
