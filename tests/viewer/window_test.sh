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
exec xvfb-run -a -s "-screen 0 1024x768x24" python3 "$here/window_test.py" "$@"
