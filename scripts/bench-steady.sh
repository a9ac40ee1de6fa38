#!/usr/bin/env bash
# Steady time to solution, side by side in one invocation: the coarse missile
# (cases/missile/steady_coarse.yaml: AUSM+ second order, 200 first-order iterations, the
# limiter frozen 2.5 orders below the first second-order residual, 6 orders) with the
# case file's LU-SGS then Newton-Krylov (block ILU, 10 GMRES iterations, adaptive CFL from
# 10 up to 1000 once the limiter is frozen) and with LU-SGS alone (CFL 10), on 2 ranks,
# alternated REPEATS times. Prints per run the wall time
# of the iterations (the log's time at convergence less its time at iteration 0), the
# iterations, CX and CZ, then the best time of each and their ratio.
#   usage: scripts/bench-steady.sh [REPEATS (default 2)]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
if [ "${1:-}" = "-h" ] || [ "${1:-}" = "--help" ]; then sed -n '2,10p' "$0" | sed 's/^# \{0,1\}//'; exit 0; fi
repeats=${1:-2}
. "$here/scripts/bench-common.sh" bench-steady
for variant in lu_sgs lu_sgs_then_newton_krylov; do
  sed -e "s|file: mesh/missile_coarse.msh|file: $mesh|" -e "s|^case: .*|case: $variant|" \
      -e "s|directory: .*|directory: $work/$variant|" -e "s|checkpoint_every: 500|checkpoint_every: 0|" \
      "$cases/steady_coarse.yaml" > "$work/$variant.yaml"
done
grep -q "pseudo_time_solver: lu_sgs_then_newton_krylov" "$work/lu_sgs.yaml" ||
  { echo "bench-steady.sh: $cases/steady_coarse.yaml no longer uses lu_sgs_then_newton_krylov" >&2; exit 1; }
sed -i -e "s|pseudo_time_solver: lu_sgs_then_newton_krylov|pseudo_time_solver: lu_sgs|" \
       -e "/cfl_adaptation: residual/d" -e "/cfl_max: 1000/d" "$work/lu_sgs.yaml"
measure() { # variant -> "seconds iterations CX CZ"
  "${mpirun[@]}" "$build/spinflex" run "$work/$1.yaml" > "$work/$1.log"
  local start end line
  start=$(sed -n 's/^\[ *\([0-9.]*\) s\] iter      0 .*/\1/p' "$work/$1.log")
  line=$(grep -E "\] (converged|NOT converged) after" "$work/$1.log")
  end=$(echo "$line" | sed 's/^\[ *\([0-9.]*\) s\].*/\1/')
  echo "$line" | sed -n "s/.*after \([0-9]*\) iterations.*CX \([-+0-9.]*\) CY [-+0-9.]* CZ \([-+0-9.]*\),.*/$(awk "BEGIN {print $end - $start}") \1 \2 \3/p"
}
: > "$work/times_lu_sgs.txt"; : > "$work/times_lu_sgs_then_newton_krylov.txt"
for repeat in $(seq "$repeats"); do
  for variant in lu_sgs lu_sgs_then_newton_krylov; do
    result=$(measure "$variant")
    printf '%-26s repeat %d: %s s, %s iterations, CX %s, CZ %s\n' "$variant" "$repeat" $result
    echo "$result" | cut -d' ' -f1 >> "$work/times_$variant.txt"
  done
done
plain=$(sort -g "$work/times_lu_sgs.txt" | head -1)
hybrid=$(sort -g "$work/times_lu_sgs_then_newton_krylov.txt" | head -1)
printf 'best: LU-SGS %.2f s, LU-SGS then Newton-Krylov %.2f s; ratio %.3f\n' "$plain" "$hybrid" \
  "$(awk "BEGIN {print $hybrid / $plain}")"
