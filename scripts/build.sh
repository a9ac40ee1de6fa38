#!/usr/bin/env bash
# Configures and builds spinflex (Release) in build/ (or $SPINFLEX_BUILD_DIR).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
if [ "${1:-}" = "-h" ] || [ "${1:-}" = "--help" ]; then
  echo "usage: scripts/build.sh [extra cmake options]  (build folder: \${SPINFLEX_BUILD_DIR:-build})"; exit 0
fi
build=${SPINFLEX_BUILD_DIR:-$here/build}
generator=()
command -v ninja >/dev/null && generator=(-G Ninja)
if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S "$here" -B "$build" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release "$@"
elif [ $# -gt 0 ]; then
  cmake -S "$here" -B "$build" "$@"
fi
cmake --build "$build" --parallel "$(nproc)"
