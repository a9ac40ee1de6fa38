#!/usr/bin/env bash
# Flow-solver benchmark: LU-SGS pseudo-iteration throughput (cell-iterations per second
# per core) for Roe and AUSM+ at second order, on the coarse and medium missile meshes,
# 1 and 2 ranks, the solver memory per cell, and the unsteady sub-iterations per step at
# the missile's time step (LU-SGS vs Newton-Krylov). usage: scripts/bench-flow.sh
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
if [ "${1:-}" = "-h" ] || [ "${1:-}" = "--help" ]; then sed -n '2,5p' "$0" | sed 's/^# \{0,1\}//'; exit 0; fi
"$here/scripts/build.sh" >/dev/null
build=${SPINFLEX_BUILD_DIR:-$here/build}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
for level in coarse medium; do
  mesh="$here/cases/missile/mesh/missile_$level.msh"
  [ -s "$mesh" ] || "$here/scripts/mesh.sh" missile "$level" "$mesh"
  for flux in roe ausm_plus; do
    # 1 and 2 ranks alternated three times: this machine is noisy; take the best of each.
    for repeat in 1 2 3; do
      for ranks in 1 2; do
        mpirun --oversubscribe --allow-run-as-root -np "$ranks" "$build/bench/bench_flow" "$mesh" --flux "$flux" --order 2
      done
    done
  done
done

# Unsteady sub-iterations at the missile's step (2e-4 s, spinning at 31.3 rad/s, coarse
# mesh, 2 ranks), side by side in one invocation: 3 steps with LU-SGS alone (up to 100
# iterations) and with Newton-Krylov (the case file's settings), each to 3 orders.
case_dir="$here/cases/missile"
steady_checkpoint="$here/results/missile_steady_coarse/missile_steady_coarse_checkpoint.h5"
[ -s "$case_dir/mesh/missile_coarse.msh" ] || "$here/scripts/mesh.sh" missile coarse
[ -s "$steady_checkpoint" ] || (cd "$here" && mpirun --oversubscribe -np 2 "$build/spinflex" run cases/missile/steady_coarse.yaml >/dev/null) || true
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for solver in lu_sgs newton_krylov; do
  sed -e "s|^  file: mesh/|  file: $case_dir/mesh/|" -e "s|^  file: ../../results/|  file: $here/results/|" \
      -e "s|directory: .*|directory: $work/$solver|" -e "s/steps: 20/steps: 3/" \
      -e "s/max_subiterations: 20/max_subiterations: 100/" "$case_dir/spin_coarse.yaml" > "$work/$solver.yaml"
  [ "$solver" = lu_sgs ] && sed -i -e "s/pseudo_time_solver: newton_krylov/pseudo_time_solver: lu_sgs/" -e "s/  cfl: 1000/  cfl: 20/" "$work/$solver.yaml"
  echo "unsteady sub-iterations, $solver:"
  mpirun --oversubscribe -np 2 "$build/spinflex" run "$work/$solver.yaml" | grep " step "
done
