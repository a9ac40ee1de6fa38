#!/usr/bin/env bash
# Steady time to solution, side by side in one invocation: the coarse missile
# (cases/missile/steady_coarse.yaml: AUSM+ second order, 200 first-order iterations, the
# limiter frozen 2.5 orders below the first second-order residual, then refrozen halfway
# after every iteration until a converged state's limiter moves no factor by 0.005, 6
# orders) with the case file's LU-SGS then Newton-Krylov (block ILU, 10 GMRES iterations,
# adaptive CFL from 10 up to 1000 once the limiter is frozen); the same refrozen only at
# converged states (to 0.01: the case file of sessions 7-15, `converged_state_refreeze`);
# and LU-SGS alone (CFL 10, the case file's refreeze), on 2 ranks, alternated REPEATS
# times. Prints per run the wall time of the iterations (the log's time at convergence
# less its time at iteration 0), the iterations, CX and CZ, then the best time of each and
# their ratios to the case file's.
#   usage: scripts/bench-steady.sh [REPEATS (default 2)]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
if [ "${1:-}" = "-h" ] || [ "${1:-}" = "--help" ]; then sed -n '2,13p' "$0" | sed 's/^# \{0,1\}//'; exit 0; fi
repeats=${1:-2}
. "$here/scripts/bench-common.sh" bench-steady
variants="lu_sgs converged_state_refreeze lu_sgs_then_newton_krylov"
for variant in $variants; do
  sed -e "s|file: mesh/missile_coarse.msh|file: $mesh|" -e "s|^case: .*|case: $variant|" \
      -e "s|directory: .*|directory: $work/$variant|" -e "s|checkpoint_every: 500|checkpoint_every: 0|" \
      "$cases/steady_coarse.yaml" > "$work/$variant.yaml"
done
grep -q "pseudo_time_solver: lu_sgs_then_newton_krylov" "$work/lu_sgs.yaml" ||
  { echo "bench-steady.sh: $cases/steady_coarse.yaml no longer uses lu_sgs_then_newton_krylov" >&2; exit 1; }
sed -i -e "s|pseudo_time_solver: lu_sgs_then_newton_krylov|pseudo_time_solver: lu_sgs|" \
       -e "/cfl_adaptation: residual/d" -e "/cfl_max: 1000/d" "$work/lu_sgs.yaml"
grep -q "^  limiter_refreeze_every_iteration: true" "$work/converged_state_refreeze.yaml" ||
  { echo "bench-steady.sh: $cases/steady_coarse.yaml no longer refreezes every iteration" >&2; exit 1; }
sed -i -e "/^  limiter_refreeze_every_iteration:/d" \
       -e "s|^  limiter_refreeze_tolerance: .*|  limiter_refreeze_tolerance: 0.01|" "$work/converged_state_refreeze.yaml"
measure() { # variant -> "seconds iterations CX CZ"
  "${mpirun[@]}" "$build/spinflex" run "$work/$1.yaml" > "$work/$1.log"
  local start end line
  start=$(sed -n 's/^\[ *\([0-9.]*\) s\] iter      0 .*/\1/p' "$work/$1.log")
  line=$(grep -E "\] (converged|NOT converged) after" "$work/$1.log")
  end=$(echo "$line" | sed 's/^\[ *\([0-9.]*\) s\].*/\1/')
  echo "$line" | sed -n "s/.*after \([0-9]*\) iterations.*CX \([-+0-9.]*\) CY [-+0-9.]* CZ \([-+0-9.]*\),.*/$(awk "BEGIN {print $end - $start}") \1 \2 \3/p"
}
for variant in $variants; do : > "$work/times_$variant.txt"; done
for repeat in $(seq "$repeats"); do
  for variant in $variants; do
    result=$(measure "$variant")
    printf '%-26s repeat %d: %s s, %s iterations, CX %s, CZ %s\n' "$variant" "$repeat" $result
    echo "$result" | cut -d' ' -f1 >> "$work/times_$variant.txt"
  done
done
best() { sort -g "$work/times_$1.txt" | head -1; }
plain=$(best lu_sgs); converged=$(best converged_state_refreeze); hybrid=$(best lu_sgs_then_newton_krylov)
printf 'best: LU-SGS %.2f s, refrozen at converged states %.2f s, the case file %.2f s; the case file / LU-SGS %.3f, / refrozen at converged states %.3f\n' \
  "$plain" "$converged" "$hybrid" "$(awk "BEGIN {print $hybrid / $plain}")" "$(awk "BEGIN {print $hybrid / $converged}")"
