#!/usr/bin/env bash
# Builds the libFuzzer harnesses (clang++-14, -fsanitize=fuzzer,address,undefined; CMake build
# dir build/fuzz from fuzz/CMakeLists.txt as its own project) and runs each for RUNS
# executions, one after another at nice 10. New inputs go to build/fuzz/corpus-NAME first; at
# the end the committed fuzz/corpus/NAME is minimised: -merge=1 of it and the new inputs into
# a fresh folder, which replaces it (only inputs adding coverage stay, so it does not grow
# with each run), inputs capped at 4096 bytes. Inputs with a name of their own (not a 40-digit
# hash: seeds, regression inputs of past findings) are always kept. Crashes land in
# build/fuzz/artifacts/.
# Usage: fuzz/run.sh [RUNS [HARNESS...]]   RUNS default 1000000; HARNESS: scene_reader,
#        geometry, anim, batch_reader, check (default all). Exit 1 when any harness found a crash.
# Environment: MAX_TIME=S also stops each harness after S seconds; KEEP_GOING=1 fuzzes on
# past crashes (libFuzzer -fork=1 -ignore_crashes=1; every crash is kept in artifacts/);
# BUILD_ONLY=1 builds the harnesses and stops (scripts/fuzz-smoke.sh builds this way);
# FUZZ_BUILD=DIR builds and works in DIR instead of build/fuzz (a session's own build).
set -euo pipefail
cd "$(dirname "$0")/.."

runs=${1:-1000000}
shift || true
harnesses=("$@")
[ ${#harnesses[@]} -gt 0 ] || harnesses=(scene_reader geometry anim batch_reader check)
build=${FUZZ_BUILD:-build/fuzz}

cmake -S fuzz -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DROADLOOP_FUZZ=ON \
  -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 >/dev/null
targets=()
for h in "${harnesses[@]}"; do targets+=("${h}_fuzz"); done
nice -n 10 cmake --build "$build" -j 2 --target "${targets[@]}"
[ "${BUILD_ONLY:-0}" = 1 ] && exit 0

# minimise NAME DIR...: merges fuzz/corpus/NAME and DIRs into a fresh folder that replaces
# fuzz/corpus/NAME, named inputs put back (merge names what it keeps by content hash).
minimise() {
  local h=$1
  shift
  local fresh=$build/merge-$h
  rm -rf "$fresh"
  mkdir -p "$fresh"
  if ! nice -n 10 "$build/${h}_fuzz" -merge=1 -max_len=4096 -timeout=20 -rss_limit_mb=2048 \
      "${dict[@]}" "$fresh" "fuzz/corpus/$h" "$@" 2>"$build/$h.merge.log"; then
    echo "!! $h: merge failed, fuzz/corpus/$h unchanged; see $build/$h.merge.log"
    return 0
  fi
  local f name
  for f in "fuzz/corpus/$h"/*; do
    name=${f##*/}
    [[ $name =~ ^[0-9a-f]{40}$ ]] && continue
    rm -f "$fresh/$(sha1sum <"$f" | cut -d' ' -f1)"
    cp "$f" "$fresh/$name"
  done
  local before
  before=$(ls "fuzz/corpus/$h" | wc -l)
  rm -rf "fuzz/corpus/$h"
  mv "$fresh" "fuzz/corpus/$h"
  echo "   corpus fuzz/corpus/$h: $before -> $(ls "fuzz/corpus/$h" | wc -l) files"
}

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
mkdir -p "$build/artifacts"
failed=0
for h in "${harnesses[@]}"; do
  work=$build/corpus-$h
  mkdir -p "$work"
  dict=()
  [ -f "fuzz/$h.dict" ] && dict=(-dict="fuzz/$h.dict")
  extra=()
  [ -n "${MAX_TIME:-}" ] && extra+=(-max_total_time="$MAX_TIME")
  [ "${KEEP_GOING:-0}" = 1 ] && extra+=(-fork=1 -ignore_crashes=1)
  echo "== fuzz $h: $runs runs =="
  start=$(date +%s)
  if ! nice -n 10 "$build/${h}_fuzz" -runs="$runs" -max_len=4096 -timeout=20 -rss_limit_mb=2048 \
      -print_final_stats=1 -artifact_prefix="$build/artifacts/$h-" "${dict[@]}" "${extra[@]}" \
      "$work" "fuzz/corpus/$h" 2>"$build/$h.log"; then
    failed=1
    echo "!! $h: crash, see $build/$h.log and $build/artifacts/"
  fi
  # Fork mode prints no final stats: its last "#N: cov: ..." line has the count.
  echo "   $(($(date +%s) - start)) s; $(grep -E 'stat::number_of_executed_units' "$build/$h.log" ||
    grep -E '^#[0-9]+: cov:' "$build/$h.log" | tail -n 1 || true)"
  minimise "$h" "$work"
done
exit $failed
