#!/usr/bin/env bash
# evrace quick start: installs what evrace needs (Debian 12, as root), builds it, and then
#   demo  runs the main job on its embedded default (the simulated race, bringup/race.yaml), or
#   test  runs the whole test suite.
# Usage: bash tools/quickstart.sh demo|test [extra args for evrace launch, e.g. --arg track=random:3]
set -euo pipefail
mode=${1:-}
case "$mode" in
  demo|test) shift ;;
  *) echo "usage: bash tools/quickstart.sh demo|test" >&2; exit 2 ;;
esac
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"

sudo_cmd=""
if [ "$(id -u)" -ne 0 ]; then sudo_cmd="sudo"; fi

packages=(build-essential cmake ninja-build pkg-config git
  libfastrtps-dev libfastcdr-dev fastddsgen
  libeigen3-dev libopencv-dev libfmt-dev libgtest-dev libgmock-dev libbenchmark-dev
  libyaml-cpp-dev libcli11-dev libzstd-dev liblz4-dev libsqlite3-dev nlohmann-json3-dev)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# The interop tests run independent decoders under Node.js (>= 18; Debian 12 ships 18).
if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
  missing+=(nodejs npm)
fi
if [ ${#missing[@]} -gt 0 ]; then
  echo "quickstart: installing ${missing[*]}"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

if [ "$mode" = test ] && [ -f tests/interop/package.json ]; then
  if [ ! -d tests/interop/node_modules ] || [ tests/interop/package-lock.json -nt tests/interop/node_modules ]; then
    (cd tests/interop && npm ci --no-audit --no-fund --loglevel=error)
  fi
fi

jobs=$(nproc)
cmake --preset release >/dev/null
cmake --build --preset release -j "$jobs"

if [ "$mode" = demo ]; then
  # The main job: the simulated race as separate DDS participants (bringup/race.yaml); each run
  # writes its picture, summary and bag under race_out/<time>/.
  out="race_out/$(date +%Y%m%d_%H%M%S)"
  exec build/release/tools/evrace launch bringup/race.yaml --arg "out=$out" "$@"
else
  cd build/release
  exec ctest --output-on-failure -j "$jobs" --timeout 600
fi
