#!/usr/bin/env bash
# Cost of one coupled physical step in steady LU-SGS iterations of the same mesh and ranks
# (a ratio, machine-independent), side by side in one invocation: the spinning coupled
# coarse missile (cases/missile/aeroelastic_spin_coarse.yaml: AUSM+ second order,
# Newton-Krylov + block ILU, 3 orders per step, 8 modes, eta_1(0) = 1) from the steady
# flow, STEPS steps (the first 10 are the violent start and are reported apart), as the
# case file has it and with numerics.subiteration_start: extrapolated; and bench_flow's
# LU-SGS iteration (AUSM+ second order, limiter active) on the same mesh, 2 ranks.
# Alternated REPEATS times; the best of each is reported.
#   usage: scripts/bench-step.sh [STEPS (default 30)] [REPEATS (default 2)]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
if [ "${1:-}" = "-h" ] || [ "${1:-}" = "--help" ]; then sed -n '2,10p' "$0" | sed 's/^# \{0,1\}//'; exit 0; fi
steps=${1:-30}
repeats=${2:-2}
[ "$steps" -gt 10 ] || { echo "bench-step.sh: STEPS must exceed 10 (the start transient)" >&2; exit 2; }
. "$here/scripts/bench-common.sh" bench-step
steady="$work/steady/missile_steady_coarse_checkpoint.h5"
if [ ! -s "$steady" ]; then
  sed -e "s|file: mesh/missile_coarse.msh|file: $mesh|" -e "s|directory: .*|directory: $work/steady|" \
      "$cases/steady_coarse.yaml" > "$work/steady.yaml"
  "${mpirun[@]}" "$build/spinflex" run "$work/steady.yaml" | tail -1
fi
for variant in case_file extrapolated; do
  sed -e "s|file: mesh/missile_coarse.msh|file: $mesh|" -e "s|file: structure.yaml|file: $cases/structure.yaml|" \
      -e "s|file: ../../results/missile_steady_coarse/missile_steady_coarse_checkpoint.h5|file: $steady|" \
      -e "s|case: missile_aeroelastic_spin_coarse|case: $variant|" -e "s|steps: 5000|steps: $steps|" \
      -e "s|fields_every: 50|fields_every: 0|" -e "s|checkpoint_every: 250|checkpoint_every: 0|" \
      -e "s|directory: .*|directory: $work/$variant|" "$cases/aeroelastic_spin_coarse.yaml" > "$work/$variant.yaml"
done
sed -i "s|  flux: ausm_plus|  flux: ausm_plus\n  subiteration_start: extrapolated|" "$work/extrapolated.yaml"

summarise() { # variant -> "s/step_all s/step_after evaluations_all evaluations_after orders_min"
  /usr/bin/python3 - "$work/$1/$1_history.h5" <<'PY'
import sys, h5py
f = h5py.File(sys.argv[1])
columns = f["/history"].attrs["columns"].decode().split(",")
h = f["/history"][1:]
get = lambda name: h[:, columns.index(name)]
total = get("seconds_flow") + get("seconds_motion") + get("seconds_coupling")
evaluations, orders = get("residual_evaluations"), get("residual_drop_orders")
print("%.4f %.4f %.2f %.2f %.2f" % (total.mean(), total[10:].mean(), evaluations.mean(),
                                    evaluations[10:].mean(), orders.min()))
PY
}
best() { sort -g | head -1; }
: > "$work/lusgs.txt"; : > "$work/case_file.txt"; : > "$work/extrapolated.txt"
for repeat in $(seq "$repeats"); do
  "${mpirun[@]}" "$build/bench/bench_flow" "$mesh" --flux ausm_plus --order 2 --iterations 40 |
    sed -n 's/.*: \([0-9.e+-]*\) s per iteration.*/\1/p' >> "$work/lusgs.txt"
  for variant in case_file extrapolated; do
    "${mpirun[@]}" "$build/spinflex" run "$work/$variant.yaml" > "$work/$variant.log"
    summarise "$variant" >> "$work/$variant.txt"
  done
done
lusgs=$(best < "$work/lusgs.txt")
echo "coarse missile (81 478 cells), 2 ranks: one steady LU-SGS iteration $lusgs s (best of $repeats)"
for variant in case_file extrapolated; do
  sort -g "$work/$variant.txt" | head -1 | while read -r all after evaluations_all evaluations_after orders; do
    printf '%-13s steps 1-%d: %.3f s/step = %.1f LU-SGS iterations (%.1f residual evaluations); steps 11-%d: %.3f s/step = %.1f LU-SGS iterations (%.1f evaluations); least drop %.2f orders\n' \
      "$variant" "$steps" "$all" "$(awk -v a="$all" -v b="$lusgs" 'BEGIN { print a / b }')" "$evaluations_all" "$steps" "$after" \
      "$(awk -v a="$after" -v b="$lusgs" 'BEGIN { print a / b }')" "$evaluations_after" "$orders"
  done
done
