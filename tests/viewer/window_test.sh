#!/bin/sh
# Runs window_test.py under a virtual X server: window_test.sh ROADLOOP_VIEW SOURCE_DIR [KEEP_DIR].
# Exits 77 (ctest: skipped) when xvfb-run, xdotool or python3 is missing.
set -eu
for tool in xvfb-run xdotool python3; do
  if ! command -v "$tool" >/dev/null 2>&1; then
    echo "SKIP: $tool is not installed"
    exit 77
  fi
done
here=$(dirname "$0")
# Under the asan preset, LeakSanitizer reports 112 bytes that a statically linked third-party
# library (no symbols) leaves at exit of the GUI process; ASan and UBSan stay on, only the exit
# leak check is off here. The libraries' own tests keep detect_leaks=1.
export ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0"
exec xvfb-run -a -s "-screen 0 1024x768x24" python3 "$here/window_test.py" "$@"
