#!/usr/bin/env bash
# Mesh benchmark: read + face build time and memory per cell, METIS partition time, and
# halo-exchange time per call on 2 ranks, on the medium missile mesh (about 425 k cells;
# generated if missing). usage: scripts/bench-mesh.sh [MESH]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
if [ "${1:-}" = "-h" ] || [ "${1:-}" = "--help" ]; then sed -n '2,4p' "$0" | sed 's/^# \{0,1\}//'; exit 0; fi
"$here/scripts/build.sh" >/dev/null
build=${SPINFLEX_BUILD_DIR:-$here/build}
mesh=${1:-$here/cases/missile/mesh/missile_medium.msh}
if [ ! -s "$mesh" ]; then "$here/scripts/mesh.sh" missile medium "$mesh"; fi
echo "== $(date -u +%F) $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2)"
"$build/bench/bench_mesh" "$mesh" --repeat 3
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
mpirun --oversubscribe --allow-run-as-root -np 2 "$build/bench/bench_mesh" "$mesh" --halo
