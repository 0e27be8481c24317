#!/usr/bin/env bash
# Installs the Debian packages roadloop builds, tests and benchmarks with.
# Idempotent: asks apt only for packages that are missing, and does nothing when all are there.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  libcgal-dev libosd-dev libglfw3-dev libglm-dev libepoxy-dev libimgui-dev
  nlohmann-json3-dev libcli11-dev libstb-dev libgtest-dev libbenchmark-dev
  libegl-dev libgl-dev libegl-mesa0 libgl1-mesa-dri
  xvfb xdotool x11-apps
  clang-14 libclang-rt-14-dev
  python3-shapely python3-mapbox-earcut
  pybind11-dev python3-dev python3-numpy python3-pytest python3-dask python3-distributed
  libsimdjson-dev zlib1g-dev
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0

echo "roadloop: installing ${missing[*]}" >&2
sudo_cmd=()
[ "$(id -u)" -ne 0 ] && sudo_cmd=(sudo)
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
