#!/usr/bin/env bash
# Cost of one coupled physical step in steady LU-SGS iterations of the same mesh and ranks
# (a ratio, machine-independent), side by side in one invocation, 2 ranks, STEPS steps
# from the steady flow (the first 10 are the start and are reported apart):
#   missile (default): cases/missile/aeroelastic_spin_coarse.yaml (AUSM+ second order,
#     Newton-Krylov + block ILU in the streamwise order, 3.5 orders per step from the
#     quadratic extrapolation with the limiter relaxed between steps, 8 modes,
#     eta_1(0) = 1, spinning; or once Q settles to 1e-4 at 2.75 orders: reported last, as
#     quadratic_relaxed_force_stop; before it extrapolated_kept_force_stop, the same with
#     the linear start and the live limiter, and the variants before that without the stop
#     on Q either), first the settings it replaced (partition_kept: the partition's order,
#     3 orders from U^n, kept K steps);
#   --wing: cases/agard445/flutter_coarse.yaml (Roe, V_f = 0.342, 4 modes, 3 orders per
#     step by GMRES on the assembled first-order Jacobian from the quadratic extrapolation:
#     reported last, as first_order_quadratic_kept, after first_order_extrapolated_kept
#     from the linear one; the matrix-free variants before them
#     at 3.5 orders and GMRES to 0.03, the settings that keep their Q within 1e-4);
# each with the case file's drop orders and GMRES, and numerics.preconditioner_refresh
# newton_step, then physical_step, then physical_step kept for the case file's
# preconditioner_refresh_steps (K), all from U^n, then the last two from the extrapolated
# start (the missile's case file is extrapolated_kept_K_steps);
# against bench_flow's LU-SGS iteration (second order, limiter active, the case's flux) on
# the same mesh, measured right before each variant's run. Alternated REPEATS times; the
# best of each is reported, divided by the best LU-SGS iteration of the invocation and by
# the best of those measured next to the variant (the machine's speed drifts).
#   usage: scripts/bench-step.sh [--wing] [STEPS (default 30)] [REPEATS (default 2)]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
if [ "${1:-}" = "-h" ] || [ "${1:-}" = "--help" ]; then sed -n '2,26p' "$0" | sed 's/^# \{0,1\}//'; exit 0; fi
wing=0
if [ "${1:-}" = "--wing" ]; then wing=1; shift; fi
steps=${1:-30}
repeats=${2:-2}
[ "$steps" -gt 10 ] || { echo "bench-step.sh: STEPS must exceed 10 (the start transient)" >&2; exit 2; }
. "$here/scripts/bench-common.sh" bench-step
if [ "$wing" = 1 ]; then
  cases="$here/cases/agard445"
  mesh="$cases/mesh/agard445_coarse.msh"
  [ -s "$mesh" ] || "$here/scripts/mesh.sh" agard445 coarse "$mesh"
  work="$work/wing"; mkdir -p "$work"
  name=agard445; flux=roe; unsteady=flutter_coarse; unsteady_case=agard445_flutter_coarse
  label="coarse AGARD 445.6 wing"; every='s|fields_every: 40|fields_every: 0|;s|checkpoint_every: 100|checkpoint_every: 0|'
else
  name=missile; flux=ausm_plus; unsteady=aeroelastic_spin_coarse; unsteady_case=missile_aeroelastic_spin_coarse
  label="coarse missile"; every='s|fields_every: 50|fields_every: 0|;s|checkpoint_every: 250|checkpoint_every: 0|'
fi
steady="$work/steady/${name}_steady_coarse_checkpoint.h5"
if [ ! -s "$steady" ]; then
  sed -e "s|file: mesh/${name}_coarse.msh|file: $mesh|" -e "s|directory: .*|directory: $work/steady|" \
      "$cases/steady_coarse.yaml" > "$work/steady.yaml"
  "${mpirun[@]}" "$build/spinflex" run "$work/steady.yaml" | tail -1
fi
variants="newton_step physical_step kept extrapolated_physical_step extrapolated_kept"
kept=$(sed -n 's/^  preconditioner_refresh_steps: *\([0-9]*\).*/\1/p' "$cases/$unsteady.yaml")
[ -n "$kept" ] || { echo "bench-step.sh: no preconditioner_refresh_steps in $cases/$unsteady.yaml" >&2; exit 1; }
# A case file on the assembled first-order operator (the wing's) is its own last variant;
# the matrix-free variants then run with the GMRES tolerance and drop orders that case
# file had before (0.03, 3.5 orders: Q within 1e-4 of converged steps).
matrix_free=()
if grep -q "^  krylov_operator: first_order" "$cases/$unsteady.yaml"; then
  variants="$variants first_order_extrapolated_kept"
  matrix_free=(-e "/^  krylov_operator:/d" -e "s|^  krylov_tolerance: .*|  krylov_tolerance: 0.03|"
               -e "s|^  subiteration_drop_orders: .*|  subiteration_drop_orders: 3.5|")
fi
# A case file with the streamwise ILU (the missile's) is compared with the settings it
# replaced first: the partition's order, 3 orders from U^n.
if grep -q "^  ilu_ordering: streamwise" "$cases/$unsteady.yaml"; then
  variants="partition_kept $variants"
fi
# A case file that also stops on Q's change (the missile's) is its own last variant; the
# variants before it stop on the residual alone.
no_force_stop=()
if grep -q "^  force_tolerance:" "$cases/$unsteady.yaml"; then
  variants="$variants extrapolated_kept_force_stop"
  no_force_stop=(-e "/^  force_tolerance:/d" -e "/^  force_stop_min_drop_orders:/d")
fi
# A case file that relaxes the limiter between steps and starts from the quadratic
# extrapolation (the missile's) is its own last variant; the variants before it take the
# live limiter and the linear start.
if grep -q "^  limiter_step_relaxation:" "$cases/$unsteady.yaml"; then
  variants="$variants quadratic_relaxed_force_stop"
elif [ ${#matrix_free[@]} -gt 0 ] && grep -q "^  subiteration_start: extrapolated_quadratic" "$cases/$unsteady.yaml"; then
  variants="$variants first_order_quadratic_kept" # (the wing's case file: the quadratic start alone)
fi
for variant in $variants; do
  own=("${matrix_free[@]}" "${no_force_stop[@]}" -e "/^  limiter_step_relaxation:/d")
  [ "$variant" = first_order_extrapolated_kept ] && own=()
  [ "$variant" = extrapolated_kept_force_stop ] && own=(-e "/^  limiter_step_relaxation:/d")
  [ "$variant" = quadratic_relaxed_force_stop ] && own=()
  [ "$variant" = first_order_quadratic_kept ] && own=()
  [ "$variant" = partition_kept ] && own=("${no_force_stop[@]}" -e "/^  ilu_ordering:/d" -e "/^  preconditioner_states:/d"
                                        -e "s|^  subiteration_drop_orders: .*|  subiteration_drop_orders: 3|")
  sed "${own[@]}" -e "s|file: mesh/${name}_coarse.msh|file: $mesh|" -e "s|file: structure.yaml|file: $cases/structure.yaml|" \
      -e "s|file: ../../results/${name}_steady_coarse/${name}_steady_coarse_checkpoint.h5|file: $steady|" \
      -e "s|case: $unsteady_case|case: $variant|" -e "s|^  steps: [0-9]*|  steps: $steps|" -e "$every" \
      -e "/^  preconditioner_refresh:/d" -e "/^  preconditioner_refresh_steps:/d" -e "/^  subiteration_start:/d" \
      -e "s|directory: .*|directory: $work/$variant|" "$cases/$unsteady.yaml" > "$work/$variant.yaml"
  grep -q "^  steps: $steps\b" "$work/$variant.yaml" || { echo "bench-step.sh: could not set the steps in $work/$variant.yaml" >&2; exit 1; }
  case $variant in
    newton_step) settings="preconditioner_refresh: newton_step" ;;
    physical_step) settings="preconditioner_refresh: physical_step" ;;
    kept | partition_kept) settings="preconditioner_refresh: physical_step\n  preconditioner_refresh_steps: $kept" ;;
    extrapolated_physical_step) settings="preconditioner_refresh: physical_step\n  subiteration_start: extrapolated" ;;
    extrapolated_kept | first_order_extrapolated_kept | extrapolated_kept_force_stop) settings="preconditioner_refresh: physical_step\n  preconditioner_refresh_steps: $kept\n  subiteration_start: extrapolated" ;;
    first_order_quadratic_kept) settings="preconditioner_refresh: physical_step\n  preconditioner_refresh_steps: $kept\n  subiteration_start: extrapolated_quadratic" ;;
    quadratic_relaxed_force_stop) settings="preconditioner_refresh: physical_step\n  preconditioner_refresh_steps: $kept\n  subiteration_start: extrapolated_quadratic" ;;
  esac
  sed -i -e "s|^  preconditioner: block_ilu.*|  preconditioner: block_ilu\n  $settings|" "$work/$variant.yaml"
  grep -q "^  preconditioner_refresh: " "$work/$variant.yaml" || { echo "bench-step.sh: no block_ilu preconditioner in $work/$variant.yaml" >&2; exit 1; }
done

summarise() { # variant -> "s/step_all s/step_after evaluations_all evaluations_after orders_min gmres_after"
  /usr/bin/python3 - "$work/$1/$1_history.h5" <<'PY'
import sys, h5py
f = h5py.File(sys.argv[1])
columns = f["/history"].attrs["columns"].decode().split(",")
h = f["/history"][1:]
get = lambda name: h[:, columns.index(name)]
total = get("seconds_flow") + get("seconds_motion") + get("seconds_coupling")
evaluations, orders = get("residual_evaluations"), get("residual_drop_orders")
linear = get("linear_iterations")  # GMRES iterations of the step's Newton steps
print("%.4f %.4f %.2f %.2f %.2f %.2f" % (total.mean(), total[10:].mean(), evaluations.mean(),
                                         evaluations[10:].mean(), orders.min(), linear[10:].mean()))
PY
}
best() { sort -g | head -1; }
: > "$work/lusgs.txt"
for variant in $variants; do : > "$work/$variant.txt"; : > "$work/lusgs_$variant.txt"; done
# One LU-SGS measurement right before each variant's run: the machine's speed drifts over
# an invocation (15-30 % here), so each variant is also divided by its neighbours' best.
for repeat in $(seq "$repeats"); do
  for variant in $variants; do
    "${mpirun[@]}" "$build/bench/bench_flow" "$mesh" --flux "$flux" --order 2 --iterations 40 |
      sed -n 's/.*: \([0-9.e+-]*\) s per iteration.*/\1/p' | tee -a "$work/lusgs.txt" >> "$work/lusgs_$variant.txt"
    "${mpirun[@]}" "$build/spinflex" run "$work/$variant.yaml" > "$work/$variant.log"
    summarise "$variant" >> "$work/$variant.txt"
  done
done
lusgs=$(best < "$work/lusgs.txt")
cells=$(sed -n "s/.*[( ]\([0-9][0-9]*\) cells.*/\1/p" "$work/newton_step.log" | head -1)
echo "$label (${cells:-?} cells), 2 ranks: one steady LU-SGS iteration $lusgs s (best of all $(wc -l < "$work/lusgs.txt") measurements)"
for variant in $variants; do
  neighbour=$(best < "$work/lusgs_$variant.txt")
  sort -g "$work/$variant.txt" | head -1 | while read -r all after evaluations_all evaluations_after orders gmres; do
    label=${variant/kept/kept_${kept}_steps}
    printf '%-20s steps 1-%d: %.3f s/step = %.1f LU-SGS iterations (%.1f residual evaluations); steps 11-%d: %.3f s/step = %.1f LU-SGS iterations (%.1f evaluations, %.1f GMRES iterations; %.1f of the LU-SGS iteration measured next to it, %.4f s); least drop %.2f orders\n' \
      "$label" "$steps" "$all" "$(awk -v a="$all" -v b="$lusgs" 'BEGIN { print a / b }')" "$evaluations_all" "$steps" "$after" \
      "$(awk -v a="$after" -v b="$lusgs" 'BEGIN { print a / b }')" "$evaluations_after" "$gmres" \
      "$(awk -v a="$after" -v b="$neighbour" 'BEGIN { print a / b }')" "$neighbour" "$orders"
  done
done
