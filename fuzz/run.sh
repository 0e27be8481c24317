#!/usr/bin/env bash
# Builds the libFuzzer harnesses (clang++-14, -fsanitize=fuzzer,address,undefined; CMake build
# dir build/fuzz from fuzz/CMakeLists.txt as its own project) and runs each for RUNS
# executions, one after another at nice 10. New inputs go to build/fuzz/corpus-NAME first; at
# the end only those adding coverage are merged into the committed fuzz/corpus/NAME
# (-merge=1), inputs capped at 4096 bytes. Crashes land in build/fuzz/artifacts/.
# Usage: fuzz/run.sh [RUNS [HARNESS...]]   RUNS default 1000000; HARNESS: scene_reader,
#        geometry, anim (default all). Exit 1 when any harness found a crash.
# Environment: MAX_TIME=S also stops each harness after S seconds; KEEP_GOING=1 fuzzes on
# past crashes (libFuzzer -fork=1 -ignore_crashes=1; every crash is kept in artifacts/).
set -euo pipefail
cd "$(dirname "$0")/.."

runs=${1:-1000000}
shift || true
harnesses=("$@")
[ ${#harnesses[@]} -gt 0 ] || harnesses=(scene_reader geometry anim)
build=build/fuzz

cmake -S fuzz -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DROADLOOP_FUZZ=ON \
  -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 >/dev/null
targets=()
for h in "${harnesses[@]}"; do targets+=("${h}_fuzz"); done
nice -n 10 cmake --build "$build" -j 2 --target "${targets[@]}"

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
  echo "   $(($(date +%s) - start)) s; $(grep -E 'stat::number_of_executed_units' "$build/$h.log" || true)"
  nice -n 10 "$build/${h}_fuzz" -merge=1 -max_len=4096 "${dict[@]}" "fuzz/corpus/$h" "$work" \
    2>"$build/$h.merge.log" || true
  echo "   corpus fuzz/corpus/$h: $(ls "fuzz/corpus/$h" | wc -l) files"
done
exit $failed
