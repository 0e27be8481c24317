#!/usr/bin/env bash
# CI's bounded fuzz run: builds the libFuzzer harnesses as fuzz/run.sh does (clang++-14, build
# dir build/fuzz, or FUZZ_BUILD) and fuzzes each for FUZZ_SMOKE_SECONDS (default 45: five
# harnesses in about the 4 min four took at 60) from a copy of its committed corpus in
# build/fuzz/smoke/NAME/, so fuzz/corpus/ never changes. Prints one line
# per harness (executions, time, result); fails when any harness found a crash, timeout, leak
# or out-of-memory, printing the input's path and the end of the log.
# Usage: scripts/fuzz-smoke.sh [HARNESS...]   (default: scene_reader anim geometry batch_reader
#        check)
set -euo pipefail
cd "$(dirname "$0")/.."

harnesses=("$@")
[ ${#harnesses[@]} -gt 0 ] || harnesses=(scene_reader anim geometry batch_reader check)
seconds=${FUZZ_SMOKE_SECONDS:-45}
build=${FUZZ_BUILD:-build/fuzz}
export FUZZ_BUILD=$build

echo "== roadloop: fuzz smoke build =="
BUILD_ONLY=1 fuzz/run.sh 0 "${harnesses[@]}"

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
echo "== roadloop: fuzz smoke run, ${seconds} s per harness =="
failed=0
for h in "${harnesses[@]}"; do
  dir=$build/smoke/$h
  rm -rf "$dir"
  mkdir -p "$dir/artifacts"
  cp -r "fuzz/corpus/$h" "$dir/corpus"
  dict=()
  [ -f "fuzz/$h.dict" ] && dict=(-dict="fuzz/$h.dict")
  start=$(date +%s)
  status=0
  "$build/${h}_fuzz" -max_total_time="$seconds" -max_len=4096 -timeout=20 -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="$dir/artifacts/" "${dict[@]}" "$dir/corpus" \
    >"$dir/log" 2>&1 || status=$?
  secs=$(($(date +%s) - start))
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$dir/log")
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$dir/log")
  found=$(find "$dir/artifacts" -type f \( -name 'crash-*' -o -name 'timeout-*' -o -name 'leak-*' \
    -o -name 'oom-*' \) | head -n 1)
  if [ "$status" -eq 0 ] && [ -z "$found" ]; then
    result=ok
  else
    failed=1
    result="FAILED (exit $status${found:+, ${found##*/}})"
  fi
  printf 'fuzz smoke %-12s %10s executions %4d s %6s exec/s  %s\n' \
    "$h" "${execs:-?}" "$secs" "${rate:-?}" "$result"
  if [ "$result" != ok ]; then
    echo "   input: ${found:-none written}"
    echo "   log:   $dir/log (last 40 lines:)"
    tail -n 40 "$dir/log" | sed 's/^/   | /'
  fi
done
exit $failed
