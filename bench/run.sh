#!/usr/bin/env bash
# Builds the release benchmarks, runs them and the peers (GEOS, earcut) on the same polygons,
# and prints the Markdown table for bench/RESULTS.md (with cdt_floor_bench, CGAL's own
# triangulations of the same stars, beside it on stderr), then the animation, viewer frame-loop,
# road-check and render benchmarks (anim_bench, frame_bench, check_bench, render_bench) as
# Google Benchmark prints them and memory_bench's tables. Takes several minutes at 10^6
# vertices; run it on a quiet machine.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake --preset bench >/dev/null
cmake --build --preset bench -j "$(nproc)" >/dev/null
out=build/bench/results
mkdir -p "$out/polygons"
build/bench/bench/bench_polygons "$out/polygons"
build/bench/bench/geometry_bench --benchmark_out="$out/geometry.json" --benchmark_out_format=json \
  --benchmark_min_time=0.5 "$@" >&2
# CGAL alone on the same stars: the floor under triangulate's rows.
build/bench/bench/cdt_floor_bench >&2
/usr/bin/python3 bench/peers.py "$out/polygons" > "$out/peers.json"
echo "# $(date -u +%Y-%m-%d), $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
python3 bench/table.py "$out/geometry.json" "$out/peers.json"
build/bench/bench/anim_bench
build/bench/bench/frame_bench --benchmark_min_time=1
build/bench/bench/check_bench
build/bench/bench/render_bench
build/bench/bench/memory_bench
