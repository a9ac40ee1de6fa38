#!/usr/bin/env bash
# Kernel benchmark: the gradient module's passes (least-squares coefficients, gradients,
# gradients and bounds, Venkatakrishnan limiter) on one process, best of REPEATS each, in
# ms and ns per stencil member, on the coarse missile and the coarse AGARD wing (meshed if
# missing). With OTHER (another build's bench/bench_kernels) the two binaries alternate
# twice on each mesh, so that a change is measured side by side; equal checksums mean the
# same bits. usage: scripts/bench-kernels.sh [REPEATS (default 50)] [OTHER]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
if [ "${1:-}" = "-h" ] || [ "${1:-}" = "--help" ]; then sed -n '2,7p' "$0" | sed 's/^# \{0,1\}//'; exit 0; fi
repeats=${1:-50}
other=${2:-}
"$here/scripts/build.sh" >/dev/null
build=${SPINFLEX_BUILD_DIR:-$here/build}
echo "== $(date -u +%F) $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2)"
for case in missile agard445; do
  mesh="$here/cases/$case/mesh/${case}_coarse.msh"
  [ -s "$mesh" ] || "$here/scripts/mesh.sh" "$case" coarse "$mesh"
  for round in 1 2; do
    echo "-- this build ($build), round $round"
    "$build/bench/bench_kernels" "$mesh" --repeats "$repeats"
    if [ -n "$other" ]; then
      echo "-- $other, round $round"
      "$other" "$mesh" --repeats "$repeats"
    fi
    [ -n "$other" ] || break
  done
done
