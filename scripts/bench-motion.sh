#!/usr/bin/env bash
# Mesh-motion benchmark: greedy selection time and time per deformation update (solve,
# evaluation, geometry) on the coarse and medium missile meshes, 1 and 2 ranks.
# usage: scripts/bench-motion.sh
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
if [ "${1:-}" = "-h" ] || [ "${1:-}" = "--help" ]; then sed -n '2,4p' "$0" | sed 's/^# \{0,1\}//'; exit 0; fi
"$here/scripts/build.sh" >/dev/null
build=${SPINFLEX_BUILD_DIR:-$here/build}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
for level in coarse medium; do
  mesh="$here/cases/missile/mesh/missile_$level.msh"
  [ -s "$mesh" ] || "$here/scripts/mesh.sh" missile "$level" "$mesh"
  for ranks in 1 2; do
    mpirun --oversubscribe --allow-run-as-root -np "$ranks" "$build/bench/bench_motion" "$mesh" \
      "$here/cases/missile/structure.yaml"
  done
done
# Cost against the number of support points: the support radius sets it.
for radius in 0.75 3.0; do
  "$build/bench/bench_motion" "$here/cases/missile/mesh/missile_medium.msh" "$here/cases/missile/structure.yaml" \
    --radius "$radius"
done
