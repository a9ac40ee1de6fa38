#!/usr/bin/env bash
# Steady time to solution of the wing cases, side by side in one invocation (2 ranks): the
# lambda-shock wing (cases/transonic_wing/steady_coarse.yaml: the ONERA M6 planform, NACA
# 0010, M 0.8395, 3.06 deg), the AGARD stress case (M 0.96, 3 deg) and the AGARD flutter
# point's steady flow (M 0.901, 0 deg), each with its case file (10 first-order iterations,
# the CFL ramp over 15) and with the start of session 23 (20 and 30: `start_20_30`), and
# where the case file accelerates its frozen phase (numerics.anderson_depth) without that
# (`no_anderson`), alternated REPEATS times; then LU-SGS alone on the lambda-shock wing
# once (CFL 10, 1500 iterations at most: the solver of issue 12's table, which stalls
# there). Prints per run the wall time of the iterations (the log's time at the end less
# its time at iteration 0), the iterations, the drop and CN, then the best of each and
# their ratios.
#   usage: scripts/bench-steady-wings.sh [REPEATS (default 2)]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
if [ "${1:-}" = "-h" ] || [ "${1:-}" = "--help" ]; then sed -n '2,13p' "$0" | sed 's/^# \{0,1\}//'; exit 0; fi
repeats=${1:-2}
. "$here/scripts/bench-common.sh" bench-steady-wings # (it also meshes the coarse missile)
cases="transonic_wing/steady_coarse agard445/steady_alpha3_m096_coarse agard445/steady_coarse"
name_of() { echo "${1%%/*}_${1##*/}"; }
for case in $cases; do
  dir="$here/cases/${case%%/*}"
  mesh=$(sed -n 's/^  file: mesh\/\(.*\.msh\)$/\1/p' "$dir/${case##*/}.yaml")
  [ -s "$dir/mesh/$mesh" ] || "$here/scripts/mesh.sh" "${case%%/*}" coarse "$dir/mesh/$mesh"
  name=$(name_of "$case")
  sed -e "s|file: mesh/|file: $dir/mesh/|" -e "s|directory: .*|directory: $work/$name|" \
      -e "s|checkpoint_every: 50|checkpoint_every: 0|" "$dir/${case##*/}.yaml" > "$work/$name.yaml"
  for pattern in "^  first_order_iterations: 10$" "^  cfl_ramp_iterations: 15$"; do
    grep -q "$pattern" "$work/$name.yaml" || { echo "bench-steady-wings.sh: $case.yaml no longer has '$pattern'" >&2; exit 1; }
  done
  sed -e "s|^  first_order_iterations: 10|  first_order_iterations: 20|" -e "s|^  cfl_ramp_iterations: 15|  cfl_ramp_iterations: 30|" \
      -e "s|directory: .*|directory: $work/${name}_start_20_30|" "$work/$name.yaml" > "$work/${name}_start_20_30.yaml"
  if grep -q "^  anderson_depth: " "$work/$name.yaml"; then
    sed -e "/^  anderson_depth: /d" -e "s|directory: .*|directory: $work/${name}_no_anderson|" \
        "$work/$name.yaml" > "$work/${name}_no_anderson.yaml"
  fi
done
variants_of() { # the case file, then its variants
  echo "$1" "$1_start_20_30"
  [ ! -e "$work/$1_no_anderson.yaml" ] || echo "$1_no_anderson"
}
wing=$(name_of transonic_wing/steady_coarse)
sed -e "s|directory: .*|directory: $work/${wing}_lu_sgs|" -e "s|pseudo_time_solver: newton_krylov|pseudo_time_solver: lu_sgs|" \
    -e "/^  krylov_/d" -e "/^  preconditioner/d" -e "/^  anderson_depth:/d" -e "s|^  cfl: 1000|  cfl: 10|" -e "/^  cfl_start:/d" -e "/^  cfl_ramp_iterations:/d" \
    -e "s|max_iterations: 300|max_iterations: 1500|" "$work/$wing.yaml" > "$work/${wing}_lu_sgs.yaml"
for repeat in $(seq "$repeats"); do
  for case in $cases; do
    for run in $(variants_of "$(name_of "$case")"); do
      result=$(steady_run "$run" | awk '{print $1, $2, $3, $5}')
      printf '%-52s repeat %d: %s s, %s iterations, %s orders, CZ %s\n' "$run" "$repeat" $result
      echo "$result" | cut -d' ' -f1 >> "$work/times_$run.txt.$$"
    done
  done
done
result=$(steady_run "${wing}_lu_sgs" | awk '{print $1, $2, $3, $5}')
printf '%-52s once:     %s s, %s iterations, %s orders, CZ %s\n' "${wing}_lu_sgs" $result
best() { sort -g "$work/times_$1.txt.$$" | head -1; }
for case in $cases; do
  name=$(name_of "$case")
  printf 'best %-45s case file %.2f s, start_20_30 %.2f s: ratio %.3f\n' "$name" "$(best "$name")" \
    "$(best "${name}_start_20_30")" "$(awk "BEGIN {print $(best "$name") / $(best "${name}_start_20_30")}")"
  if [ -e "$work/${name}_no_anderson.yaml" ]; then
    printf 'best %-45s case file %.2f s, no_anderson %.2f s: ratio %.3f\n' "$name" "$(best "$name")" \
      "$(best "${name}_no_anderson")" "$(awk "BEGIN {print $(best "$name") / $(best "${name}_no_anderson")}")"
  fi
done
printf 'the lambda-shock wing: the case file %.2f s against LU-SGS alone %s s (%s orders)\n' \
  "$(best "$wing")" "$(echo "$result" | cut -d' ' -f1)" "$(echo "$result" | cut -d' ' -f3)"
rm -f "$work"/times_*.txt.$$
