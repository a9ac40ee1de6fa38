#!/usr/bin/env bash
# Flow-solver benchmark: LU-SGS pseudo-iteration throughput (cell-iterations per second
# per core) for Roe and AUSM+ at second order, on the coarse and medium missile meshes,
# 1 and 2 ranks, and the solver memory per cell. usage: scripts/bench-flow.sh
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
if [ "${1:-}" = "-h" ] || [ "${1:-}" = "--help" ]; then sed -n '2,4p' "$0" | sed 's/^# \{0,1\}//'; exit 0; fi
"$here/scripts/build.sh" >/dev/null
build=${SPINFLEX_BUILD_DIR:-$here/build}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
for level in coarse medium; do
  mesh="$here/cases/missile/mesh/missile_$level.msh"
  [ -s "$mesh" ] || "$here/scripts/mesh.sh" missile "$level" "$mesh"
  for flux in roe ausm_plus; do
    for ranks in 1 2; do
      mpirun --oversubscribe --allow-run-as-root -np "$ranks" "$build/bench/bench_flow" "$mesh" --flux "$flux" --order 2
    done
  done
done
