#!/usr/bin/env bash
# Command-line tests of spinflex: --help everywhere, exit codes, clear errors on bad
# input, and the main job on 2 ranks (on-the-fly partitioning and a partition file).
# usage: cli_test.sh SPINFLEX MESH_DIR WORK_DIR
set -uo pipefail
spinflex=$1
meshes=$2
work=$3
here=$(cd "$(dirname "$0")/.." && pwd)
rm -rf "$work" # results of an earlier run (histories are continued on restart)
mkdir -p "$work"
mpirun=(mpirun --oversubscribe --allow-run-as-root)
passed=0
failed=0
report() { # description, status
  if [ "$2" -eq 0 ]; then
    passed=$((passed + 1))
  else
    failed=$((failed + 1)); echo "FAILED: $1"; sed 's/^/  | /' "$work/out.txt" "$work/err.txt" | head -20
  fi
}
check() { # description, then the command; its output goes to out.txt and err.txt
  local what=$1; shift
  "$@" >"$work/out.txt" 2>"$work/err.txt"
  report "$what" $?
}
check_output() { # description, file, pattern: the last command's output contains the pattern
  grep -q -- "$3" "$2"
  report "$1" $?
}
check_no_output() { # description, file, pattern: the last command's output lacks the pattern
  # (not `check ... grep`: check sends its command's output to out.txt, emptying it first)
  ! grep -q -- "$3" "$2"
  report "$1" $?
}
exits_0_or_3() { # command: converged (0) or ended without its target (3), both fine here
  "$@"
  local code=$?
  [ $code -eq 0 ] || [ $code -eq 3 ]
}
expect_exit() { # code, then command
  local code=$1; shift
  "$@"
  [ $? -eq "$code" ]
}

check "--help" "$spinflex" --help
for sub in info partition run modes; do check "$sub --help" "$spinflex" "$sub" --help; done
check "no subcommand gives exit 2" expect_exit 2 "$spinflex"
check "unknown option gives exit 2" expect_exit 2 "$spinflex" info --no-such-option x
check "info on a good mesh" "$spinflex" info "$meshes/mixed_box.msh"
check_output "info reports closure ok" "$work/out.txt" "closure .* ok"
check "info on a missing file fails" expect_exit 1 "$spinflex" info "$work/missing.msh"
check_output "the message names the file" "$work/err.txt" "missing.msh: cannot open"
head -c 3000 "$meshes/mixed_box.msh" > "$work/truncated.msh"
check "info on a truncated file fails" expect_exit 1 "$spinflex" info "$work/truncated.msh"
check_output "the message names file and line" "$work/err.txt" "truncated.msh:[0-9]*:"

cat > "$work/case.yaml" <<YAML
case: missile_check
mesh:
  file: $meshes/missile_coarse.msh
output:
  directory: $work/results
YAML
check "main job on 2 ranks" "${mpirun[@]}" -np 2 "$spinflex" run "$work/case.yaml"
check_output "main job checks the halo" "$work/out.txt" "halo exchange: .* 0 wrong"
check "main job wrote HDF5" test -s "$work/results/missile_check.h5"
check_output "main job wrote XDMF" "$work/results/missile_check.xdmf" 'TopologyType="Mixed"'
check "partition" "$spinflex" partition "$meshes/missile_coarse.msh" --parts 2 -o "$work/missile_2.h5"
check_output "partition reports the edge cut" "$work/out.txt" "edge cut"
cat > "$work/case_file.yaml" <<YAML
case: missile_from_file
mesh:
  file: $meshes/missile_coarse.msh
  partition_file: $work/missile_2.h5
output:
  directory: $work/results
YAML
check "main job from a partition file" "${mpirun[@]}" -np 2 "$spinflex" run "$work/case_file.yaml"
check "partition file of 2 parts on 1 rank fails" expect_exit 1 "$spinflex" run "$work/case_file.yaml"
check_output "and says why" "$work/err.txt" "2 parts but the job runs on 1 ranks"
sed "s|file: $meshes/missile_coarse.msh|file: $meshes/missile_tiny.msh|" "$work/case_file.yaml" > "$work/case_other_mesh.yaml"
check "a partition file of another mesh than mesh.file is refused" expect_exit 1 "${mpirun[@]}" -np 2 "$spinflex" run "$work/case_other_mesh.yaml"
check_output "naming both" "$work/err.txt" "missile_2.h5 was made from another mesh than mesh.file .*missile_tiny.msh (digest [0-9a-f]*; the file has [0-9a-f]*)"

cat > "$work/bad_key.yaml" <<YAML
case: bad
mesh:
  file: $meshes/missile_coarse.msh
  fiel: typo
output:
  directory: $work/results
YAML
check "unknown config key fails" expect_exit 1 "$spinflex" run "$work/bad_key.yaml"
check_output "and names the key and the valid ones" "$work/err.txt" "bad_key.yaml:4: unknown key 'mesh.fiel' (valid keys: file, partition_file)"
cat > "$work/bad_mesh.yaml" <<YAML
mesh:
  file: $work/truncated.msh
output:
  directory: $work/results
YAML
check "a bad mesh on 2 ranks ends the job (no hang)" expect_exit 1 timeout 60 "${mpirun[@]}" -np 2 "$spinflex" run "$work/bad_mesh.yaml"
check "with one message" test "$(grep -c 'spinflex: error' "$work/err.txt")" -eq 1

# Flow: the supersonic wedge converges on 2 ranks; a restart continues bit for bit.
flow_case() { # name iterations [restart file]
  cat > "$work/$1.yaml" <<YAML
case: $1
mesh:
  file: $meshes/wedge.msh
freestream: {mach: 2.5, pressure: 100000.0, temperature: 300.0}
numerics: {flux: roe, order: 2}
boundaries: {wall: slip_wall, inflow: supersonic_inflow, top: farfield, outflow: supersonic_outflow, symmetry: symmetry}
time: {mode: steady, cfl: 50, cfl_start: 2, cfl_ramp_iterations: 100, max_iterations: $2, residual_drop_orders: 12}
output: {directory: $work/flow, progress_every: 20}
YAML
  if [ -n "${3:-}" ]; then printf 'restart:\n  file: %s\n' "$3" >> "$work/$1.yaml"; fi
}
flow_case wedge_full 120
# (the iteration limit comes before the 12 orders asked, as intended here: a plain "NOT
# converged" and exit 0, or exit 3 when convergence is required)
check "wedge flow on 2 ranks" "${mpirun[@]}" -np 2 "$spinflex" run "$work/wedge_full.yaml"
check_output "prints residuals and forces" "$work/out.txt" "iter .* res .* orders.* CX"
check_output "and where the set-up's time went" "$work/out.txt" "read .*wedge.msh ([0-9]* cells, fingerprint [0-9a-f]*), partitioned: .* (read [0-9.]* s, METIS [0-9.]* s, split [0-9.]* s, send [0-9.]* s, local meshes [0-9.]* s)"
check_output "says plainly that it did not converge" "$work/out.txt" "NOT converged after 120 iterations"
check_no_output "and, with no Newton-Krylov iterations, says nothing of GMRES" "$work/out.txt" "GMRES"
check_output "and where its residual is largest" "$work/out.txt" "the largest density residual [0-9.e+-]* kg/(m^3 s) ([0-9.e+-]* times the RMS) is in cell [0-9]* at (.*) m: density [0-9.e+-]* kg/m^3, pressure [0-9.e+-]* Pa, Mach [0-9.e+-]*$"
check_output "and reports its peak memory" "$work/out.txt" "peak memory [0-9]* MB on the largest rank ([0-9.]* KB per owned cell), [0-9.]* GB in all"
check "no abort banner of mpirun" test "$(grep -c 'non-zero' "$work/out.txt" "$work/err.txt" | awk -F: '{s += $2} END {print s}')" -eq 0
flow_case wedge_first 70
check "with --require-convergence it exits 3" expect_exit 3 "${mpirun[@]}" -np 2 "$spinflex" run "$work/wedge_first.yaml" --require-convergence
cp "$work/flow/wedge_first_checkpoint.h5" "$work/flow/restart_from.h5"
flow_case wedge_second 70 "$work/flow/restart_from.h5"
check "a restart at its iteration limit is refused" expect_exit 1 "${mpirun[@]}" -np 2 "$spinflex" run "$work/wedge_second.yaml"
check_output "saying that max_iterations is the total" "$work/err.txt" "restart_from.h5 has 70 iterations already, time.max_iterations 70 (the total, restarts included): raise it"
flow_case wedge_second 120 "$work/flow/restart_from.h5"
check "wedge, to 120 in all after a restart at 70" "${mpirun[@]}" -np 2 "$spinflex" run "$work/wedge_second.yaml"
check "restart continues bit for bit" h5diff "$work/flow/wedge_full_checkpoint.h5" "$work/flow/wedge_second_checkpoint.h5" /fields/state /fields/state
check "the history has one row per iteration" test -s "$work/flow/wedge_full_history.h5"

# LU-SGS until the limiter freezes, then Newton-Krylov at an adaptive CFL: 12 orders in a
# few Newton steps (LU-SGS alone stops at 120 iterations above, short of them); a restart
# within the Newton phase continues bit for bit (the CFL control's state is checkpointed).
hybrid_case() { # name iterations [restart file]
  flow_case "$1" "$2" "${3:-}"
  sed -i -e 's/^numerics: .*/numerics: {flux: roe, order: 2, freeze_limiter_after_orders: 2, pseudo_time_solver: lu_sgs_then_newton_krylov, preconditioner: block_ilu, krylov_iterations: 20}/' \
    -e 's/residual_drop_orders: 12}/residual_drop_orders: 12, cfl_adaptation: residual, cfl_max: 10000}/' "$work/$1.yaml"
}
hybrid_case wedge_hybrid 300
check "wedge, LU-SGS then Newton-Krylov" "${mpirun[@]}" -np 2 "$spinflex" run "$work/wedge_hybrid.yaml"
check_output "converges 12 orders within 100 iterations" "$work/out.txt" "converged after [0-9]\{2\} iterations: residual fell 1[2-9]"
check_output "the Newton iterations adapt the CFL (to cfl_max 1e4 at the end)" "$work/out.txt" "CFL 1e+04  "
check_output "and name their GMRES solves (mean iterations, largest residual)" "$work/out.txt" "CFL 1e+04  GMRES [0-9.]* it to [0-9.]*e-[0-9]*  "
# Each row's GMRES solve: none in the LU-SGS rows, 1-20 iterations in the Newton rows, the
# matrix-free products 1 + iterations evaluations, the end at the tolerance (0.05, the
# default) unless at krylov_iterations.
check "the history holds each Newton iteration's GMRES iterations and residual" /usr/bin/python3 -c "
import h5py, sys
f = h5py.File('$work/flow/wedge_hybrid_history.h5')
c = f['/history'].attrs['columns'].decode().split(',')
h = f['/history'][:-1]  # the last row: the converged state, no iteration
n, r, e = (h[:, c.index(k)] for k in ('linear_iterations', 'linear_residual', 'residual_evaluations'))
newton = n > 0
print(int(newton.sum()), 'Newton rows of', len(h))
sys.exit(0 if 3 <= newton.sum() < len(h) - 20 and all(newton[int(newton.argmax()):])
         and ((n[newton] <= 20) & (e[newton] == 1 + n[newton])).all()
         and ((r[newton] <= 0.05) | (n[newton] == 20)).all() and (r[~newton] == 0).all() else 1)"
# A Newton phase whose GMRES makes no headway (1 iteration, the scalar preconditioner): its
# unconverged end says that the linear solves held it back, and what to change.
hybrid_case wedge_weak 100
sed -i -e 's/preconditioner: block_ilu, krylov_iterations: 20}/preconditioner: scalar, krylov_iterations: 1}/' "$work/wedge_weak.yaml"
check "wedge, Newton-Krylov with 1 GMRES iteration, 100 iterations" "${mpirun[@]}" -np 2 "$spinflex" run "$work/wedge_weak.yaml"
check_output "ends unconverged" "$work/out.txt" "NOT converged after 100 iterations"
check_output "naming the weak linear solves" "$work/out.txt" "note: the GMRES solves of the last 10 Newton-Krylov iterations ended at 0\.[5-9][0-9]-[01]\.[0-9]* of their start residual (numerics.krylov_tolerance 0.05, krylov_iterations 1): the linear solves held the run back; raise krylov_iterations or lower the CFL number"
hybrid_case wedge_hybrid_first 66
check "the same to iteration 66 (Newton since about 61)" "${mpirun[@]}" -np 2 "$spinflex" run "$work/wedge_hybrid_first.yaml"
hybrid_case wedge_hybrid_second 300 "$work/flow/wedge_hybrid_first_checkpoint.h5"
check "and restarted there" "${mpirun[@]}" -np 2 "$spinflex" run "$work/wedge_hybrid_second.yaml"
check "the adaptive-CFL restart continues bit for bit" h5diff "$work/flow/wedge_hybrid_checkpoint.h5" "$work/flow/wedge_hybrid_second_checkpoint.h5" /fields/state /fields/state
# The Newton phase by the first-order operator (a defect correction) with its block ILU
# kept up to 5 Newton iterations while the CFL stays and the residual falls, the CFL cut
# after 3 level iterations in a row: 12 orders with fewer builds than Newton iterations; a
# restart at iteration 75 (CFL 1000 since about 67, factors kept) continues bit for bit,
# the checkpoint keeping the state the factors were built at.
kept_case() { # name iterations [restart file]
  hybrid_case "$1" "$2" "${3:-}"
  sed -i -e 's/preconditioner: block_ilu, /preconditioner: block_ilu, krylov_operator: first_order, preconditioner_refresh_iterations: 5, /' \
    -e 's/cfl_max: 10000}/cfl_max: 1000, cfl_stall_iterations: 3}/' "$work/$1.yaml"
}
kept_case wedge_kept 300
check "wedge, Newton on the first-order operator, its factors kept" "${mpirun[@]}" -np 2 "$spinflex" run "$work/wedge_kept.yaml" --require-convergence
check_output "converges 12 orders" "$work/out.txt" "converged after [0-9]* iterations: residual fell 1[2-9]"
kept_builds=$(sed -n 's/.*preconditioner was built \([0-9]*\) times for \([0-9]*\) Newton iterations.*/\1 \2/p' "$work/out.txt")
check "with fewer builds than Newton iterations (11 for 31 when written)" test "${kept_builds% *}" -lt "$(( ${kept_builds#* } / 2 ))"
kept_case wedge_kept_first 75
check "the same to iteration 75" "${mpirun[@]}" -np 2 "$spinflex" run "$work/wedge_kept_first.yaml"
check "its checkpoint keeps the factors' state" h5ls "$work/flow/wedge_kept_first_checkpoint.h5/fields/preconditioner_state"
kept_case wedge_kept_second 300 "$work/flow/wedge_kept_first_checkpoint.h5"
check "and restarted there" "${mpirun[@]}" -np 2 "$spinflex" run "$work/wedge_kept_second.yaml" --require-convergence
check "the restart with kept factors continues bit for bit" h5diff "$work/flow/wedge_kept_checkpoint.h5" "$work/flow/wedge_kept_second_checkpoint.h5" /fields/state /fields/state
kept_case bad_kept 10
sed -i -e 's/preconditioner: block_ilu, krylov_operator: first_order, /preconditioner: scalar, /' "$work/bad_kept.yaml"
check "kept factors without a block preconditioner are refused" expect_exit 1 "$spinflex" run "$work/bad_kept.yaml"
check_output "saying what they need" "$work/err.txt" "bad_kept.yaml:[0-9]*: 'numerics.preconditioner_refresh_iterations': keeps a block Jacobian: it needs preconditioner block_sgs or block_ilu"
kept_case bad_kept_faces 10
sed -i -e 's/preconditioner: block_ilu, /preconditioner: block_ilu, preconditioner_states: faces, /' "$work/bad_kept_faces.yaml"
check "kept factors at face states are refused" expect_exit 1 "$spinflex" run "$work/bad_kept_faces.yaml"
check_output "saying why" "$work/err.txt" "'numerics.preconditioner_refresh_iterations': keeps factors that a restart builds again from their cell states: it needs preconditioner_states: cells"
# A second-order run whose first-order start converges before first_order_iterations
# goes on to second order at once (it used to end "converged" with the first-order state):
# 4 orders first order by iteration 103 of 1000 when written, then second order; the same
# path as a run told to start second order at that iteration, bit for bit and one
# iteration later (the CFL fixed, so nothing else depends on the iteration number).
start_case() { # name first_order_iterations
  flow_case "$1" 600
  sed -i -e "s/^numerics: .*/numerics: {flux: roe, order: 2, first_order_iterations: $2}/" \
    -e 's/^time: .*/time: {mode: steady, cfl: 20, max_iterations: 600, residual_drop_orders: 4}/' "$work/$1.yaml"
}
iterations_of() { sed -n 's/.*\] converged after \([0-9]*\) iterations.*/\1/p' "$work/out.txt"; }
start_case wedge_start_long 1000
check "wedge, a first-order start of 1000 iterations" "${mpirun[@]}" -np 2 "$spinflex" run "$work/wedge_start_long.yaml" --require-convergence
check_output "ends when its residual has converged" "$work/out.txt" "iter  *[0-9]*  the first-order start converged (4.[0-9]* orders): second order from the next iteration (first_order_iterations 1000 not reached)"
switch=$(sed -n 's/.*iter  *\([0-9]*\)  the first-order start converged.*/\1/p' "$work/out.txt")
long_iterations=$(iterations_of)
check "and converges in second order after it" test "${long_iterations:-0}" -gt "${switch:-1000}"
start_case wedge_start_at "${switch:-1}"
check "the same with first_order_iterations $switch" "${mpirun[@]}" -np 2 "$spinflex" run "$work/wedge_start_at.yaml" --require-convergence
check "one iteration fewer ($long_iterations when long)" test "$(iterations_of)" -eq "$(( ${long_iterations:-0} - 1 ))"
check "gives the same state bit for bit" h5diff "$work/flow/wedge_start_long_checkpoint.h5" "$work/flow/wedge_start_at_checkpoint.h5" /fields/state /fields/state
refreeze_case() { # name iterations: the hybrid wedge with the limiter refrozen to 1e-3
  hybrid_case "$1" "$2"
  sed -i -e 's/freeze_limiter_after_orders: 2, /freeze_limiter_after_orders: 2, limiter_refreeze_tolerance: 1.0e-3, /' "$work/$1.yaml"
}
refreeze_case wedge_refreeze 400
check "wedge, the limiter refrozen at each converged state" "${mpirun[@]}" -np 2 "$spinflex" run "$work/wedge_refreeze.yaml" --require-convergence
check_output "until it is converged too" "$work/out.txt" "the limiter is converged too"
refreeze_iterations=$(sed -n 's/.*converged after \([0-9]*\) iterations.*/\1/p' "$work/out.txt")
first_check=$(sed -n 's/.*iter *\([0-9]*\)  the frozen problem converged (limiter check 1).*/\1/p' "$work/out.txt")
refreeze_case wedge_refreeze_cut $((${first_check:-0} + 1))
check "a refreeze in the last allowed iteration is not a convergence" expect_exit 3 "${mpirun[@]}" -np 2 "$spinflex" run "$work/wedge_refreeze_cut.yaml" --require-convergence
check_output "and says so" "$work/out.txt" "note: time.max_iterations [0-9]* came with the limiter just refrozen, its new problem not yet converged"
# Refrozen after every iteration once frozen (limiter_refreeze_every_iteration): the same
# fixed point and end test, reached in fewer iterations; a restart inside the frozen phase
# (iteration 64: frozen near 59) continues bit for bit, the limiter's moves included.
refreeze_every_case() { # name iterations [restart file]
  hybrid_case "$1" "$2" "${3:-}"
  sed -i -e 's/freeze_limiter_after_orders: 2, /freeze_limiter_after_orders: 2, limiter_refreeze_tolerance: 1.0e-3, limiter_refreeze_every_iteration: true, /' "$work/$1.yaml"
}
refreeze_every_case wedge_refreeze_every 400
check "wedge, the limiter refrozen after every iteration once frozen" "${mpirun[@]}" -np 2 "$spinflex" run "$work/wedge_refreeze_every.yaml" --require-convergence
check_output "says how often it moved" "$work/out.txt" "the limiter was checked after [0-9]* unconverged iterations of the frozen phase and refrozen after [1-9][0-9]* of them"
every_iterations=$(sed -n 's/.*converged after \([0-9]*\) iterations.*/\1/p' "$work/out.txt")
check "in fewer iterations than refrozen at converged states only (71 against 112 when written)" test "${every_iterations:-999}" -lt "${refreeze_iterations:-0}"
# The states follow the limiter by about 0.04 per unit change of a factor (the wedge's unit
# test), so each run's last change below 1e-3 leaves it within about 4e-5 of the live
# limiter's solution: the two within 1e-4 (density and energy of their largest, momentum
# of the largest momentum).
check "reaches the converged-state refreeze's solution (1e-4)" /usr/bin/python3 -c "
import h5py, numpy as np
a = h5py.File('$work/flow/wedge_refreeze_checkpoint.h5')['/fields/state'][:]
b = h5py.File('$work/flow/wedge_refreeze_every_checkpoint.h5')['/fields/state'][:]
scale = np.abs(a).max(axis=0); scale[1:4] = np.abs(a[:, 1:4]).max()
d = (np.abs(a - b) / scale).max()
print('largest scaled difference %.2e' % d)
assert d < 1e-4, d"
refreeze_every_case wedge_refreeze_every_first 64
check "the same to iteration 64" "${mpirun[@]}" -np 2 "$spinflex" run "$work/wedge_refreeze_every_first.yaml"
check_output "inside the frozen phase" "$work/out.txt" "refrozen after [1-9][0-9]* of them"
refreeze_every_case wedge_refreeze_every_second 400 "$work/flow/wedge_refreeze_every_first_checkpoint.h5"
check "and restarted there" "${mpirun[@]}" -np 2 "$spinflex" run "$work/wedge_refreeze_every_second.yaml" --require-convergence
check "the restart continues bit for bit (state and limiter)" h5diff "$work/flow/wedge_refreeze_every_checkpoint.h5" "$work/flow/wedge_refreeze_every_second_checkpoint.h5" /fields /fields
hybrid_case bad_refreeze_every 10
sed -i -e 's/freeze_limiter_after_orders: 2, /freeze_limiter_after_orders: 2, limiter_refreeze_every_iteration: true, /' "$work/bad_refreeze_every.yaml"
check "refreezing every iteration without a tolerance is refused" expect_exit 1 "$spinflex" run "$work/bad_refreeze_every.yaml"
check_output "saying what it needs" "$work/err.txt" "bad_refreeze_every.yaml:[0-9]*: 'numerics.limiter_refreeze_every_iteration': needs limiter_refreeze_tolerance"
hybrid_case bad_hybrid 10
sed -i -e 's/freeze_limiter_after_orders: 2, //' "$work/bad_hybrid.yaml"
check "LU-SGS then Newton-Krylov without a limiter freeze is refused" expect_exit 1 "$spinflex" run "$work/bad_hybrid.yaml"
check_output "saying what it needs" "$work/err.txt" "bad_hybrid.yaml:5: 'numerics.pseudo_time_solver': lu_sgs_then_newton_krylov switches when the limiter freezes: it needs order 2 and freeze_limiter_after_orders"
flow_case bad_refreeze 10
sed -i -e 's/^numerics: {/numerics: {limiter_refreeze_tolerance: 0.01, /' "$work/bad_refreeze.yaml"
check "a limiter refreeze without a limiter freeze is refused" expect_exit 1 "$spinflex" run "$work/bad_refreeze.yaml"
check_output "saying what it needs" "$work/err.txt" "bad_refreeze.yaml:[0-9]*: 'numerics.limiter_refreeze_tolerance': refreezes a frozen limiter: it needs freeze_limiter_after_orders"
flow_case bad_cfl 10
sed -i -e 's/residual_drop_orders: 12}/residual_drop_orders: 12, cfl_growth: 2}/' "$work/bad_cfl.yaml"
check "an adaptation setting without cfl_adaptation is refused" expect_exit 1 "$spinflex" run "$work/bad_cfl.yaml"
check_output "naming the key" "$work/err.txt" "bad_cfl.yaml:7: 'time.cfl_growth': is a setting of cfl_adaptation: residual"

# A run whose sub-iterations stop converging ends with an error instead of running on
# into a divergence (one LU-SGS sub-iteration per step falls 0.4-0.5 orders), and writes
# no checkpoint within the unconverged steps.
cat > "$work/unconverged.yaml" <<YAML
case: unconverged
mesh: {file: $meshes/wedge.msh}
restart: {file: $work/flow/wedge_full_checkpoint.h5}
freestream: {mach: 2.5, pressure: 100000.0, temperature: 300.0}
numerics: {flux: ausm_plus, order: 2}
boundaries: {wall: slip_wall, inflow: supersonic_inflow, top: farfield, outflow: supersonic_outflow, symmetry: symmetry}
time: {mode: unsteady, time_step: 2.0e-5, steps: 20, cfl: 5, max_subiterations: 1, subiteration_drop_orders: 3}
motion: {type: spin, spin_rate: 5.0, centre_of_mass: [0.5, 0.0, 0.0]}
output: {directory: $work/unconverged, progress_every: 1, checkpoint_every: 2}
YAML
check "unconverged steps end the run" expect_exit 1 "${mpirun[@]}" -np 2 "$spinflex" run "$work/unconverged.yaml"
check_output "saying so, with the orders of each step" "$work/err.txt" "the sub-iterations fell less than 1.00 orders in 5 consecutive steps (steps 1-5: 0\.[0-9]*, .*): stopped before the flow diverges"
check_output "each progress line says where a step at the limit has its largest residual" "$work/out.txt" "^ *1 step(s) since the last line ended at time.max_subiterations; in step 3 the largest density residual .* is in cell [0-9]* at (.*) m: density"
check "and writing no checkpoint within them" test ! -e "$work/unconverged/unconverged_checkpoint.h5"

# Rank counts: the steady wedge converged 10 orders on 1, 3, 4 and 8 ranks (oversubscribed)
# gives the same state to 1e-8 of each variable's scale (measured 1e-11 to 4e-11: the
# LU-SGS sweeps lag the ghost corrections differently, the converged equations are the
# same).
ranks_case() { # ranks
  cat > "$work/ranks_$1.yaml" <<YAML
case: ranks_$1
mesh: {file: $meshes/wedge.msh}
freestream: {mach: 2.5, pressure: 100000.0, temperature: 300.0}
numerics: {flux: roe, order: 2}
boundaries: {wall: slip_wall, inflow: supersonic_inflow, top: farfield, outflow: supersonic_outflow, symmetry: symmetry}
time: {mode: steady, cfl: 50, cfl_start: 2, cfl_ramp_iterations: 100, max_iterations: 1500, residual_drop_orders: 10}
forces: {marker: wall, reference_point: [0, 0, 0], reference_area: 1.0, reference_length: 1.0}
output: {directory: $work/ranks, progress_every: 500}
YAML
}
for ranks in 1 3 4 8; do
  ranks_case $ranks
  check "steady wedge converged on $ranks rank(s)" "${mpirun[@]}" --bind-to none -np $ranks "$spinflex" run "$work/ranks_$ranks.yaml" --require-convergence
done
check "3, 4 and 8 ranks give the 1-rank state to 1e-8" /usr/bin/python3 -c "
import h5py, numpy as np, sys
state = lambda n: h5py.File('$work/ranks/ranks_%d_checkpoint.h5' % n)['/fields/state'][...]
one = state(1)
scale = np.abs(one).max(axis=0)
scale[1:4] = scale[1:4].max()  # momentum: one scale (rho w is zero on the plane wedge)
worst = max((np.abs(state(n) - one) / scale).max() for n in (3, 4, 8))
print('largest difference / scale: %.2e' % worst)
sys.exit(0 if worst < 1e-8 else 1)"

# Unsteady: the wedge mesh spinning (dual time, BDF2, Newton-Krylov sub-iterations);
# from the steady wedge flow, 4 steps straight, and 2 steps then a restart for 2 more,
# end in the same bits.
spin_case() { # name steps [restart file]
  cat > "$work/$1.yaml" <<YAML
case: $1
mesh:
  file: $meshes/wedge.msh
freestream: {mach: 2.5, pressure: 100000.0, temperature: 300.0}
numerics: {flux: ausm_plus, order: 2, pseudo_time_solver: newton_krylov, krylov_iterations: 5, subiteration_start: extrapolated}
boundaries: {wall: slip_wall, inflow: supersonic_inflow, top: farfield, outflow: supersonic_outflow, symmetry: symmetry}
time: {mode: unsteady, time_step: 2.0e-5, steps: $2, cfl: 100, max_subiterations: 4, subiteration_drop_orders: 3}
motion: {type: spin, spin_rate: 5.0, centre_of_mass: [0.5, 0.0, 0.0]}
output: {directory: $work/flow, progress_every: 1}
YAML
  if [ -n "${3:-}" ]; then printf 'restart:\n  file: %s\n' "$3" >> "$work/$1.yaml"; fi
}
spin_case spin_full 4 "$work/flow/wedge_full_checkpoint.h5"
check "spinning wedge, 4 steps" "${mpirun[@]}" -np 2 "$spinflex" run "$work/spin_full.yaml"
check_output "prints sub-iterations and residual evaluations" "$work/out.txt" "step .* sub-its, .* residuals"
check_output "and the GMRES iterations of its Newton steps" "$work/out.txt" "step .* sub-its, .* residuals, .* GMRES it ("
# Per step: 1 to 5 GMRES iterations per Newton step (krylov_iterations 5), each a
# matrix-free product, i.e. a residual evaluation besides each Newton step's base one.
check "the history's GMRES iterations agree with the sub-iterations and evaluations" /usr/bin/python3 -c "
import h5py, sys
f = h5py.File('$work/flow/spin_full_history.h5')
c = f['/history'].attrs['columns'].decode().split(',')
h = f['/history'][:]
sub, evaluations, linear = (h[:, c.index(k)] for k in ('subiterations', 'residual_evaluations', 'linear_iterations'))
print(list(zip(sub, evaluations, linear)))
sys.exit(0 if len(h) == 4 and ((sub >= 1) & (linear >= sub) & (linear <= 5 * sub) & (evaluations >= linear + sub + 1)).all() else 1)"
spin_case spin_first 2 "$work/flow/wedge_full_checkpoint.h5"
check "spinning wedge, 2 steps" "${mpirun[@]}" -np 2 "$spinflex" run "$work/spin_first.yaml"
cp "$work/flow/spin_first_checkpoint.h5" "$work/flow/spin_restart_from.h5"
spin_case spin_second 4 "$work/flow/spin_restart_from.h5"
check "spinning wedge, 2 more after a restart" "${mpirun[@]}" -np 2 "$spinflex" run "$work/spin_second.yaml"
check_output "restart continues at step 2" "$work/out.txt" "restarted from .* at step 2, t = 4e-05"
check "unsteady restart continues bit for bit (U^n)" h5diff "$work/flow/spin_full_checkpoint.h5" "$work/flow/spin_second_checkpoint.h5" /fields/state /fields/state
check "unsteady restart continues bit for bit (U^n-1)" h5diff "$work/flow/spin_full_checkpoint.h5" "$work/flow/spin_second_checkpoint.h5" /fields/state_n /fields/state_n
spin_case spin_full 4 "$work/flow/spin_restart_from.h5"
check "a run restarted from its own earlier checkpoint" "${mpirun[@]}" -np 2 "$spinflex" run "$work/spin_full.yaml"
check "keeps one history row per step (steps 2, 3 replaced, not repeated)" bash -c "h5ls '$work/flow/spin_full_history.h5/history' | grep -q '{4/Inf, 24}'"
# Stopping early (a batch scheduler's wall-time limit): --max-wall-time and SIGTERM finish
# the iteration or step in hand, write a checkpoint, say so and exit 4; a restart continues.
flow_case wedge_long 100000
sed -i 's/residual_drop_orders: 12/residual_drop_orders: 20/' "$work/wedge_long.yaml"
check "--max-wall-time stops a steady run with a checkpoint (exit 4)" expect_exit 4 "${mpirun[@]}" -np 2 "$spinflex" run "$work/wedge_long.yaml" --max-wall-time 0:03
check_output "saying why and how to continue" "$work/out.txt" "the wall-time limit (--max-wall-time 3 s) is near: stopped after [0-9]* iterations.*--restart .*wedge_long_checkpoint.h5"
stopped=$(sed -n 's/.*stopped after \([0-9]*\) iterations.*/\1/p' "$work/out.txt")
cp "$work/out.txt" "$work/wall.txt"
check "before the limit" /usr/bin/python3 -c "
import re, sys
line = [l for l in open('$work/wall.txt') if 'stopped after' in l][0]
sys.exit(0 if float(re.match(r'\[\s*([0-9.]+) s\]', line).group(1)) < 3.0 else 1)"
cp "$work/flow/wedge_long_checkpoint.h5" "$work/flow/wedge_long_restart.h5"
check "--restart continues it" expect_exit 4 "${mpirun[@]}" -np 2 "$spinflex" run "$work/wedge_long.yaml" --restart "$work/flow/wedge_long_restart.h5" --max-wall-time 2
check_output "at the iteration it stopped at" "$work/out.txt" "restarted from .*wedge_long_restart.h5 at iteration ${stopped:-none}$"
check "a --max-wall-time that is not a time is refused" expect_exit 1 "${mpirun[@]}" -np 2 "$spinflex" run "$work/wedge_long.yaml" --max-wall-time 1:xx
check_output "saying what is expected" "$work/err.txt" "expected seconds (3600) or \[H:\]M:S"
spin_case spin_term 100000 "$work/flow/wedge_full_checkpoint.h5"
"${mpirun[@]}" -np 2 "$spinflex" run "$work/spin_term.yaml" >"$work/term.txt" 2>&1 &
job=$!
for _ in $(seq 300); do grep -q "step .* sub-its" "$work/term.txt" && break; sleep 0.1; done
pkill -TERM -f "^$spinflex run $work/spin_term.yaml" # the ranks, as a scheduler does
timeout 60 tail --pid=$job -f /dev/null
wait $job
report "SIGTERM to the ranks stops an unsteady run with a checkpoint (exit 4)" $(($? == 4 ? 0 : 1))
# (between steps: "stopped after step N"; within one: "stopped in step N+1 ... (step N, ...")
check_output "saying so" "$work/term.txt" "SIGTERM received: stopped \(after\|in\) step [0-9]* of 100000"
stopped=$(sed -n -e 's/.*stopped after step \([0-9]*\) of.*/\1/p' -e 's/.*stopped in step .*(step \([0-9]*\), t = .*/\1/p' "$work/term.txt")
spin_case spin_term $((${stopped:-0} + 2)) "$work/flow/wedge_full_checkpoint.h5"
check "--restart continues it for 2 more steps" "${mpirun[@]}" -np 2 "$spinflex" run "$work/spin_term.yaml" --restart "$work/flow/spin_term_checkpoint.h5"
check_output "from the step it stopped at" "$work/out.txt" "restarted from .* at step ${stopped:-none},"
check_output "to its end" "$work/out.txt" "step *$((${stopped:-0} + 2)) "
# time.start: steps 1-2 by LU-SGS, then the case's Newton-Krylov (told apart by their
# residual evaluations per sub-iteration); a restart inside the start phase continues bit
# for bit.
started_case() { # name steps [restart file]
  spin_case "$@"
  sed -i 's/^time: {\(.*\)}$/time: {\1, start: {steps: 2, pseudo_time_solver: lu_sgs, cfl: 5, max_subiterations: 6}}/' "$work/$1.yaml"
}
started_case spin_started 4 "$work/flow/wedge_full_checkpoint.h5"
check "a start phase of 2 LU-SGS steps, then Newton-Krylov" "${mpirun[@]}" -np 2 "$spinflex" run "$work/spin_started.yaml"
check_output "said in the log" "$work/out.txt" "start: steps 1-2 with lu_sgs sub-iterations (at most 6, CFL 5, 3.0 orders, from the extrapolation), then newton_krylov (CFL 100)"
# The start phase's own residual drop and start (the run's: 3 orders, extrapolated).
started_case spin_started_own 2 "$work/flow/wedge_full_checkpoint.h5"
sed -i 's/max_subiterations: 6}}/max_subiterations: 30, subiteration_drop_orders: 1, subiteration_start: previous_step}}/' "$work/spin_started_own.yaml"
check "a start phase with its own drop and start" "${mpirun[@]}" -np 2 "$spinflex" run "$work/spin_started_own.yaml"
check_output "said in the log" "$work/out.txt" "start: steps 1-2 with lu_sgs sub-iterations (at most 30, CFL 5, 1.0 orders), then newton_krylov (CFL 100)"
check "its steps end at 1 order, from U^n (no extrapolation's residual)" /usr/bin/python3 -c "
import h5py, sys
h = h5py.File('$work/flow/spin_started_own_history.h5')['history']
cols = bytes(h.attrs['columns']).decode().split(',')
rows = {int(r[cols.index('step')]): r for r in h[...]}
get = lambda s, c: rows[s][cols.index(c)]
# LU-SGS from U^n: one residual per sub-iteration and the one it stops on
ok = all(1.0 <= get(s, 'residual_drop_orders') < 3.0 and get(s, 'subiterations') < 30 and
         get(s, 'residual_evaluations') == get(s, 'subiterations') + 1 for s in (1, 2))
print([(get(s, 'subiterations'), get(s, 'residual_evaluations'), round(get(s, 'residual_drop_orders'), 2)) for s in (1, 2)])
sys.exit(0 if ok else 1)"
check "LU-SGS in steps 1-2, Newton-Krylov in 3-4 (residuals per sub-iteration)" /usr/bin/python3 -c "
import h5py, sys
h = h5py.File('$work/flow/spin_started_history.h5')['history']
cols = bytes(h.attrs['columns']).decode().split(',')
rows = {int(r[cols.index('step')]): r for r in h[...]}
per = lambda s: (rows[s][cols.index('residual_evaluations')], rows[s][cols.index('subiterations')])
# LU-SGS: one residual per sub-iteration, one to stop on, one for the step's start; a
# Newton step takes one per Krylov iteration besides its own
lusgs = all(per(s)[0] <= per(s)[1] + 2 for s in (1, 2))
newton = all(per(s)[0] >= 2 * per(s)[1] + 2 for s in (3, 4))
print([per(s) for s in (1, 2, 3, 4)])
sys.exit(0 if lusgs and newton else 1)"
started_case spin_started_first 1 "$work/flow/wedge_full_checkpoint.h5"
check "the start phase, 1 step" "${mpirun[@]}" -np 2 "$spinflex" run "$work/spin_started_first.yaml"
started_case spin_started_second 4 "$work/flow/spin_started_first_checkpoint.h5"
check "and 3 more after a restart" "${mpirun[@]}" -np 2 "$spinflex" run "$work/spin_started_second.yaml"
check "a restart in the start phase continues bit for bit" h5diff "$work/flow/spin_started_checkpoint.h5" "$work/flow/spin_started_second_checkpoint.h5" /fields/state /fields/state
# A stop within a long step (the wall-time limit; SIGTERM to the ranks): the checkpoint of
# the steps before it; a restart repeats the step and ends in the same bits.
started_case spin_started_3 3 "$work/flow/wedge_full_checkpoint.h5"
check "the start phase and one Newton-Krylov step" "${mpirun[@]}" -np 2 "$spinflex" run "$work/spin_started_3.yaml"
started_case spin_long 3 "$work/flow/wedge_full_checkpoint.h5"
sed -i 's/cfl: 100, max_subiterations: 4,/cfl: 1.0e-6, max_subiterations: 100000,/' "$work/spin_long.yaml" # step 3: minutes
check "--max-wall-time within a long step stops it (exit 4)" expect_exit 4 "${mpirun[@]}" -np 2 "$spinflex" run "$work/spin_long.yaml" --max-wall-time 2
check_output "with the checkpoint of the step before" "$work/out.txt" "the wall-time limit (--max-wall-time 2 s) is near: stopped in step 3 of 3, which a restart repeats; wrote .*spin_long_checkpoint.h5 .*(step 2, t = 4e-05 s)"
started_case spin_long_resumed 3 "$work/flow/spin_long_checkpoint.h5"
check "its restart repeats step 3" "${mpirun[@]}" -np 2 "$spinflex" run "$work/spin_long_resumed.yaml"
check "and ends in the same bits as a run straight through" h5diff "$work/flow/spin_started_3_checkpoint.h5" "$work/flow/spin_long_resumed_checkpoint.h5" /fields/state /fields/state
check "a restart at the last step is refused" expect_exit 1 "${mpirun[@]}" -np 2 "$spinflex" run "$work/spin_long_resumed.yaml" --restart "$work/flow/spin_long_resumed_checkpoint.h5"
check_output "saying that time.steps is the total" "$work/err.txt" "has 3 steps already, time.steps 3 (the total, restarts included): raise it to continue"
"${mpirun[@]}" -np 2 "$spinflex" run "$work/spin_long.yaml" >"$work/term.txt" 2>&1 &
job=$!
for _ in $(seq 300); do grep -q "step *2 " "$work/term.txt" && break; sleep 0.1; done
sleep 0.3
pkill -TERM -f "^$spinflex run $work/spin_long.yaml"
timeout 60 tail --pid=$job -f /dev/null
wait $job
report "SIGTERM to the ranks within a long step stops it (exit 4)" $(($? == 4 ? 0 : 1))
check_output "with the checkpoint of the step before" "$work/term.txt" "SIGTERM received: stopped in step 3 of 3, which a restart repeats"
flow_case started_steady 10
sed -i 's/^time: {\(.*\)}$/time: {\1, start: {steps: 2}}/' "$work/started_steady.yaml"
check "time.start in a steady run is refused" expect_exit 1 "$spinflex" run "$work/started_steady.yaml"
check_output "saying what it is for" "$work/err.txt" "started_steady.yaml:.*'time.start': is for unsteady runs"
started_case started_bad 4 "$work/flow/wedge_full_checkpoint.h5"
sed -i 's/max_subiterations: 6}}/max_subiterations: 6, limiter: none}}/' "$work/started_bad.yaml"
check "an unknown key in time.start is refused" expect_exit 1 "$spinflex" run "$work/started_bad.yaml"
check_output "naming the valid ones" "$work/err.txt" "unknown key 'time.start.limiter' (valid keys: steps, pseudo_time_solver, cfl, max_subiterations, subiteration_drop_orders, subiteration_start)"
sed -i 's/, limiter: none}}/, subiteration_start: sideways}}/' "$work/started_bad.yaml"
check "an unknown start of the start phase is refused" expect_exit 1 "$spinflex" run "$work/started_bad.yaml"
check_output "naming file, line and the valid ones" "$work/err.txt" "started_bad.yaml:.*'time.start.subiteration_start': unknown start 'sideways' (valid: previous_step, extrapolated; the extrapolation's order is numerics')"
flow_case bad_name 10
sed -i 's|^case: bad_name|case: ../../escaped|' "$work/bad_name.yaml"
check "a case name that is a path is refused" expect_exit 1 "${mpirun[@]}" -np 2 "$spinflex" run "$work/bad_name.yaml"
check_output "naming file, line and rule" "$work/err.txt" "bad_name.yaml:1.*'../../escaped' is not a case name"
# A restart on another mesh with the same cell count (one node moved by 1 nm) is refused.
/usr/bin/python3 - "$meshes/wedge.msh" "$work/wedge_moved.msh" <<'PY'
import sys
lines = open(sys.argv[1]).read().split("\n")
start = lines.index("$Nodes") + 2
while True:  # the first entity block with nodes: header, tags, then coordinates
    dim, tag, parametric, count = map(int, lines[start].split())
    if count > 0:
        break
    start += 1
coordinates = start + 1 + count
x = lines[coordinates].split()
x[0] = repr(float(x[0]) + 1e-9)
lines[coordinates] = " ".join(x)
open(sys.argv[2], "w").write("\n".join(lines))
PY
flow_case wedge_moved 10 "$work/flow/wedge_full_checkpoint.h5"
sed -i "s|file: $meshes/wedge.msh|file: $work/wedge_moved.msh|" "$work/wedge_moved.yaml"
check "a restart from a checkpoint of another mesh is refused" expect_exit 1 "${mpirun[@]}" -np 2 "$spinflex" run "$work/wedge_moved.yaml"
check_output "naming both fingerprints" "$work/err.txt" "wedge_full_checkpoint.h5: checkpoint of another mesh (mesh fingerprint [0-9a-f]*; this run's mesh has [0-9a-f]*)"
# A full file system during a 2-rank write (a 2 MB tmpfs filled to 1.9 MB): the job ends
# at once with one message, exit 1, not a hang; needs root and tmpfs (skipped without).
full="$work/full"
mkdir -p "$full"
if mount -t tmpfs -o size=2m tmpfs "$full" 2>/dev/null; then
  head -c 1900000 /dev/zero > "$full/filler"
  flow_case wedge_full_disk 30
  sed -i "s|output: {directory: $work/flow|output: {directory: $full, checkpoint_every: 10|" "$work/wedge_full_disk.yaml"
  check "a full disk during a 2-rank write ends the job (no hang)" expect_exit 1 timeout 60 "${mpirun[@]}" -np 2 "$spinflex" run "$work/wedge_full_disk.yaml"
  check_output "with one message naming the reason" "$work/err.txt" "no space left on device"
  check "only one" test "$(grep -c 'spinflex: error' "$work/err.txt")" -eq 1
  check "and no temporary file left" bash -c "! ls '$full'/*.tmp 2>/dev/null"
  umount "$full"
else
  echo "cli: skipped the full-disk check (cannot mount a tmpfs here)"
fi
# Empty parts are refused where the partition is made: on the fly and by spinflex partition.
cat > "$work/six_tets.su2" <<'SU2'
NDIME= 3
NELEM= 6
10 0 1 2 6
10 0 2 3 6
10 0 3 7 6
10 0 7 4 6
10 0 4 5 6
10 0 5 1 6
NPOIN= 8
0 0 0
1 0 0
1 1 0
0 1 0
0 0 1
1 0 1
1 1 1
0 1 1
NMARK= 1
MARKER_TAG= wall
MARKER_ELEMS= 12
5 0 1 2
5 0 2 3
5 4 6 5
5 4 7 6
5 0 5 1
5 0 4 5
5 3 2 6
5 3 6 7
5 0 3 7
5 0 7 4
5 1 5 6
5 1 6 2
SU2
check "the 6-tet mesh reads" "$spinflex" info "$work/six_tets.su2"
check "partition into more parts than METIS fills is refused" expect_exit 1 "$spinflex" partition "$meshes/wedge.msh" --parts 600 -o "$work/wedge_600.h5"
check_output "naming the counts" "$work/err.txt" "cannot split 600 cells into 600 parts: METIS left .* of them empty; use fewer ranks"
cat > "$work/six.yaml" <<YAML
mesh: {file: $work/six_tets.su2}
freestream: {mach: 0.5, pressure: 100000.0, temperature: 300.0}
boundaries: {wall: slip_wall}
time: {mode: steady, max_iterations: 5}
output: {directory: $work/six}
YAML
check "a run on more ranks than METIS can fill ends (no hang)" expect_exit 1 timeout 60 "${mpirun[@]}" -np 4 "$spinflex" run "$work/six.yaml"
check_output "with the reason" "$work/err.txt" "cannot split 6 cells into 4 parts"
# A restart state that is not a flow (one cell at negative pressure) is refused when read,
# steady and unsteady, naming the file and the cell.
cp "$work/flow/wedge_full_checkpoint.h5" "$work/flow/broken.h5"
/usr/bin/python3 -c "
import h5py, sys
with h5py.File(sys.argv[1], 'r+') as f:
    f['/fields/state'][123, 4] = -1.0e5  # negative energy: negative pressure
" "$work/flow/broken.h5"
flow_case wedge_broken 20 "$work/flow/broken.h5"
check "a restart state that is not physical is refused" expect_exit 1 "${mpirun[@]}" -np 2 "$spinflex" run "$work/wedge_broken.yaml"
check_output "naming the file and the cell" "$work/err.txt" "broken.h5: the restart state is not a physical flow: cell 124 at (.*) m has density"
spin_case spin_broken 2 "$work/flow/broken.h5"
check "and so in an unsteady run" expect_exit 1 "${mpirun[@]}" -np 2 "$spinflex" run "$work/spin_broken.yaml"
check_output "naming it" "$work/err.txt" "broken.h5: the restart state is not a physical flow"
# Divergence: a Mach number above numerics.max_mach (here just above the wedge's 2.537
# peak) ends the run with the cell, its location and where the last good state went;
# steady and unsteady, one message, exit 1.
flow_case wedge_diverging 300
sed -i 's/numerics: {flux: roe, order: 2}/numerics: {flux: roe, order: 2, max_mach: 2.52}/' "$work/wedge_diverging.yaml"
check "a diverging steady run ends with exit 1" expect_exit 1 "${mpirun[@]}" -np 2 "$spinflex" run "$work/wedge_diverging.yaml"
check_output "naming the cell, its location and its Mach number" "$work/err.txt" "the flow diverged: cell [0-9]* at (.*) m has density .* Mach 2.5[2-9]"
check_output "and where the last good state is" "$work/err.txt" "the last good state is in .*wedge_diverging_checkpoint.h5"
check "with one message" test "$(grep -c 'spinflex: error' "$work/err.txt")" -eq 1
check "the last good state passes the check" /usr/bin/python3 -c "
import h5py, numpy as np, sys
u = h5py.File('$work/flow/wedge_diverging_checkpoint.h5')['/fields/state'][...]
rho, m, e = u[:, 0], u[:, 1:4], u[:, 4]
p = 0.4 * (e - 0.5 * (m * m).sum(axis=1) / rho)
mach = np.sqrt((m * m).sum(axis=1)) / rho / np.sqrt(1.4 * p / rho)
sys.exit(0 if rho.min() > 0 and p.min() > 0 and mach.max() <= 2.52 else 1)"
spin_case spin_diverging 20
sed -i 's/subiteration_start: extrapolated}/subiteration_start: extrapolated, max_mach: 2.505}/' "$work/spin_diverging.yaml"
check "a diverging unsteady run ends with exit 1" expect_exit 1 "${mpirun[@]}" -np 2 "$spinflex" run "$work/spin_diverging.yaml"
check_output "naming the step and the checkpoint before it" "$work/err.txt" "in step 0; .*spin_diverging_checkpoint.h5 holds the flow before that step"
sed -i 's/time_step: 2.0e-5/time_step: 3.0e-5/' "$work/spin_second.yaml"
check "a restart with another time step is refused" expect_exit 1 "${mpirun[@]}" -np 2 "$spinflex" run "$work/spin_second.yaml"
check_output "naming both steps" "$work/err.txt" "written with time step 2e-05 s, but this case has 3e-05 s"
cat > "$work/bad_flow.yaml" <<YAML
mesh: {file: $meshes/wedge.msh}
freestream: {mach: 0.8, pressure: 100000.0, temperature: 300.0}
boundaries: {wall: slip_wall, inflow: supersonic_inflow, top: farfield, outflow: supersonic_outflow, symmetry: symmetry}
time: {mode: steady}
output: {directory: $work/flow}
YAML
check "supersonic inflow at Mach 0.8 is refused" expect_exit 1 "$spinflex" run "$work/bad_flow.yaml"
check_output "and says why" "$work/err.txt" "supersonic_inflow needs a free-stream Mach number above 1"
sed -i -e 's/mach: 0.8/mach: 2.5/' -e 's/^time: .*/numerics: {pseudo_time_solver: newton_krylov, preconditioner: ilu}\ntime: {mode: steady}/' "$work/bad_flow.yaml"
check "an unknown preconditioner is refused" expect_exit 1 "$spinflex" run "$work/bad_flow.yaml"
check_output "naming the file, line and the valid ones" "$work/err.txt" "bad_flow.yaml:4: 'numerics.preconditioner': unknown preconditioner 'ilu' (valid: scalar, block_sgs, block_ilu)"
sed -i -e 's/preconditioner: ilu}/subiteration_start: quadratic}/' "$work/bad_flow.yaml"
check "an unknown sub-iteration start is refused" expect_exit 1 "$spinflex" run "$work/bad_flow.yaml"
check_output "naming the valid ones" "$work/err.txt" "bad_flow.yaml:4: 'numerics.subiteration_start': unknown start 'quadratic' (valid: previous_step, extrapolated, extrapolated_quadratic)"
sed -i -e 's/subiteration_start: quadratic}/preconditioner_refresh: every_step}/' "$work/bad_flow.yaml"
check "an unknown preconditioner refresh is refused" expect_exit 1 "$spinflex" run "$work/bad_flow.yaml"
check_output "naming the valid ones" "$work/err.txt" "bad_flow.yaml:4: 'numerics.preconditioner_refresh': unknown refresh 'every_step' (valid: newton_step, physical_step)"
sed -i -e 's/preconditioner_refresh: every_step}/preconditioner_refresh: physical_step}/' "$work/bad_flow.yaml"
check "a refresh of the scalar preconditioner is refused" expect_exit 1 "$spinflex" run "$work/bad_flow.yaml"
check_output "saying what it needs" "$work/err.txt" "'numerics.preconditioner_refresh': physical_step keeps a block Jacobian: it needs preconditioner block_sgs or block_ilu"
sed -i -e 's/preconditioner_refresh: physical_step}/preconditioner: block_ilu, preconditioner_refresh_steps: 5}/' "$work/bad_flow.yaml"
check "factors kept across steps without physical_step are refused" expect_exit 1 "$spinflex" run "$work/bad_flow.yaml"
check_output "saying what they need" "$work/err.txt" "'numerics.preconditioner_refresh_steps': keeps the preconditioner across physical steps: it needs preconditioner_refresh: physical_step"
sed -i -e 's/preconditioner: block_ilu, preconditioner_refresh_steps: 5}/krylov_operator: jacobian}/' "$work/bad_flow.yaml"
check "an unknown Krylov operator is refused" expect_exit 1 "$spinflex" run "$work/bad_flow.yaml"
check_output "naming the valid ones" "$work/err.txt" "bad_flow.yaml:4: 'numerics.krylov_operator': unknown operator 'jacobian' (valid: matrix_free, first_order)"
sed -i -e 's/krylov_operator: jacobian}/krylov_operator: first_order}/' "$work/bad_flow.yaml"
check "the first-order operator without a block preconditioner is refused" expect_exit 1 "$spinflex" run "$work/bad_flow.yaml"
check_output "saying what it needs" "$work/err.txt" "'numerics.krylov_operator': first_order uses the block preconditioner's Jacobian: it needs preconditioner block_ilu or block_sgs"
sed -i -e 's/krylov_operator: first_order}/preconditioner: block_ilu, ilu_ordering: upstream}/' "$work/bad_flow.yaml"
check "an unknown ILU ordering is refused" expect_exit 1 "$spinflex" run "$work/bad_flow.yaml"
check_output "naming the valid ones" "$work/err.txt" "bad_flow.yaml:4: 'numerics.ilu_ordering': unknown ordering 'upstream' (valid: partition, streamwise)"
sed -i -e 's/preconditioner: block_ilu, ilu_ordering: upstream}/preconditioner: block_sgs, ilu_ordering: streamwise}/' "$work/bad_flow.yaml"
check "a streamwise ILU without the ILU is refused" expect_exit 1 "$spinflex" run "$work/bad_flow.yaml"
check_output "saying what it needs" "$work/err.txt" "'numerics.ilu_ordering': orders the block ILU's elimination: it needs preconditioner block_ilu"
sed -i -e 's/preconditioner: block_sgs, ilu_ordering: streamwise}/preconditioner_states: nodes}/' "$work/bad_flow.yaml"
check "unknown preconditioner states are refused" expect_exit 1 "$spinflex" run "$work/bad_flow.yaml"
check_output "naming the valid ones" "$work/err.txt" "bad_flow.yaml:4: 'numerics.preconditioner_states': unknown states 'nodes' (valid: cells, faces)"
sed -i -e 's/preconditioner_states: nodes}/preconditioner_states: faces}/' "$work/bad_flow.yaml"
check "face states of the scalar preconditioner are refused" expect_exit 1 "$spinflex" run "$work/bad_flow.yaml"
check_output "saying what they need" "$work/err.txt" "'numerics.preconditioner_states': faces sets the block preconditioner's flux Jacobians: it needs preconditioner block_ilu or block_sgs"


# Coupled aeroelastic runs on the tiny missile (15 034 cells), from its steady flow.
cat > "$work/tiny_steady.yaml" <<YAML
case: tiny_steady
mesh: {file: $meshes/missile_tiny.msh}
freestream: {mach: 2.5, pressure: 35600.0, temperature: 236.15, angle_of_attack_deg: 2.07}
numerics: {flux: ausm_plus, order: 2, first_order_iterations: 200, freeze_limiter_after_orders: 2.5}
boundaries: {wall: slip_wall, farfield: farfield}
time: {mode: steady, cfl: 10, cfl_start: 1, cfl_ramp_iterations: 200, max_iterations: 2000, residual_drop_orders: 6}
forces: {marker: wall, reference_area: 0.0314159, reference_length: 0.2}
output: {directory: $work/coupled, progress_every: 500}
YAML
check "steady flow about the tiny missile" "${mpirun[@]}" -np 2 "$spinflex" run "$work/tiny_steady.yaml"
check_output "prints lift and drag (wind axes)" "$work/out.txt" "wind axes CL [-+][0-9.]* CD [-+][0-9.]*"
check "CL and CD in the history are the body-axis coefficients turned by alpha = 2.07 deg" /usr/bin/python3 -c "
import h5py, numpy as np, sys
f = h5py.File('$work/coupled/tiny_steady_history.h5')
c = f['/history'].attrs['columns'].decode().split(',')
h = f['/history'][...]
col = lambda n: h[:, c.index(n)]
a = np.radians(2.07)
cl, cd = col('cz') * np.cos(a) - col('cx') * np.sin(a), col('cx') * np.cos(a) + col('cz') * np.sin(a)
err = max(np.abs(cl - col('cl')).max(), np.abs(cd - col('cd')).max()) / np.abs(col('cz')).max()
sys.exit(0 if err < 1e-12 and np.abs(col('cl')).max() > 0 else 1)"
# (dt 1e-4 s: at 2e-4 s, from this limited steady flow, Newton-Krylov at CFL 1000 lost
# step 3 on 2 ranks - the residual rose 15-fold in one sub-iteration and never recovered,
# also at CFL 100 or 60 Krylov iterations - while 1 rank converged it in 6. With the cells
# in upstream-first order and eta_1(0) = 1 both rank counts still lose steps 2-6 there:
# the tiny mesh's violent start is beyond the sub-iterations; the coarse mesh's is not,
# see the 1-rank spinning start below.)
coupled_case() { # name steps [restart file] directory [preconditioner_refresh]
  cat > "$work/$1.yaml" <<YAML
case: $1
mesh: {file: $meshes/missile_tiny.msh}
restart: {file: ${3:-$work/coupled/tiny_steady_checkpoint.h5}}
freestream: {mach: 2.5, pressure: 35600.0, temperature: 236.15, angle_of_attack_deg: 2.07}
numerics: {flux: ausm_plus, order: 2, pseudo_time_solver: newton_krylov, krylov_iterations: 30, krylov_tolerance: 1.0e-3, preconditioner: block_ilu${5:+, preconditioner_refresh: $5}}
boundaries: {wall: slip_wall, farfield: farfield}
time: {mode: unsteady, time_step: 1.0e-4, steps: $2, cfl: 1000, max_subiterations: 30, subiteration_drop_orders: 9}
motion: {type: spin, spin_rate: 31.3}
structure: {file: $here/cases/missile/structure.yaml}
aeroelastic: {initial_displacement: [0.05, 0, 0, 0, 0, 0, 0, 0], initial_velocity: [0, 1.0, 0, 0, 0, 0, 0, 0]}
forces: {marker: wall, reference_area: 0.0314159, reference_length: 0.2}
output: {directory: $work/coupled/$4, progress_every: 1, fields_every: 2}
YAML
}
coupled_case coupled_1 4 "" one
coupled_case coupled_2 4 "" two
check "coupled missile, 4 steps on 1 rank" "${mpirun[@]}" -np 1 "$spinflex" run "$work/coupled_1.yaml"
check "coupled missile, 4 steps on 2 ranks" "${mpirun[@]}" -np 2 "$spinflex" run "$work/coupled_2.yaml"
check_output "prints the initial deformation" "$work/out.txt" "initial state: largest wall displacement 0.005"
check_output "and the modal coordinates each step" "$work/out.txt" "step      4 .* eta_1 +0.04"
compare_histories() { # file A, file B, relative tolerance (of each dataset's largest value), [skip], [rows]
  # skip: history columns left out besides the timings (the solver's counts differ with
  # the partition; the physics must not)
  /usr/bin/python3 - "$@" <<'PY'
import sys, h5py, numpy as np
a, b, tolerance = h5py.File(sys.argv[1]), h5py.File(sys.argv[2]), float(sys.argv[3])
skip = sys.argv[4].split(",") if len(sys.argv) > 4 else []
rows = int(sys.argv[5]) if len(sys.argv) > 5 else 5
worst = 0.0
for name in ["/modal/displacement", "/modal/velocity", "/modal/force", "/modal/total_force"]:
    x, y = a[name][...], b[name][...]
    assert x.shape == y.shape and x.shape[0] == rows, (name, x.shape, y.shape)
    worst = max(worst, np.abs(x - y).max() / np.abs(x).max())
columns = a["/history"].attrs["columns"].decode().split(",")
keep = [k for k, c in enumerate(columns) if not c.startswith("seconds_") and c not in skip]
x, y = a["/history"][:, keep], b["/history"][:, keep]
scale = np.maximum(np.abs(x).max(axis=0), 1e-300)
worst = max(worst, (np.abs(x - y).max(axis=0) / scale).max())
print("largest relative difference %.3e" % worst)
sys.exit(0 if worst <= tolerance else 1)
PY
}
check "1 rank and 2 ranks: the same modal history (1e-10)" compare_histories "$work/coupled/one/coupled_1_history.h5" "$work/coupled/two/coupled_2_history.h5" 1e-10 subiterations,residual_evaluations,linear_iterations,residual_drop_orders,force_change
check "and the same mesh nodes" /usr/bin/python3 -c "
import sys, h5py, numpy as np
a = h5py.File('$work/coupled/one/coupled_1.h5')['/mesh/nodes'][...]
b = h5py.File('$work/coupled/two/coupled_2.h5')['/mesh/nodes'][...]
sys.exit(0 if np.abs(a - b).max() <= 1e-12 * np.abs(a).max() else 1)"
check "the wall series is one XDMF temporal collection" grep -c 'CollectionType="Temporal"' "$work/coupled/two/coupled_2_surface.xdmf"
check "with a snapshot every 2 steps" test "$(grep -c '<Grid Name="wall"' "$work/coupled/two/coupled_2_surface.xdmf")" -eq 3
check "every output names the mesh, the case and the program" /usr/bin/python3 -c "
import sys, h5py
for name in ['coupled_2.h5', 'coupled_2_checkpoint.h5', 'coupled_2_history.h5', 'coupled_2_surface_000002.h5']:
    attrs = h5py.File('$work/coupled/two/' + name).attrs
    assert len(attrs['mesh_fingerprint']) == 16 and b'aeroelastic' in attrs['case_text'] and attrs['program'].startswith(b'spinflex'), name"
check "the figure script draws the coupled run (headless)" env MPLBACKEND=Agg /usr/bin/python3 "$here/scripts/figures.py" "$work/coupled/two" --pairs --spinflex "$spinflex" -o "$work/coupled/figures"
check "histories, pairs, spectra, forces, wall views and the summary" bash -c "cd '$work/coupled/figures' && test -s histories_coupled_2.png && test -s pair_1.png && test -s spectrum_pair_1.png && test -s forces.png && test -s wall_coupled_2.png && grep -q 'coupled_2' summary.md"
# Restart: 4 steps straight (above, 2 ranks) = 2 steps, then a restart for 2 more.
coupled_case coupled_first 2 "" first
check "coupled missile, 2 steps" "${mpirun[@]}" -np 2 "$spinflex" run "$work/coupled_first.yaml"
cp "$work/coupled/first/coupled_first_checkpoint.h5" "$work/coupled/restart_from.h5"
cp "$work/coupled/first/coupled_first_history.h5" "$work/coupled/first/coupled_second_history.h5"
coupled_case coupled_second 4 "" first # the case starts from the steady flow; --restart overrides
check "2 more after a restart (run --restart)" "${mpirun[@]}" -np 2 "$spinflex" run "$work/coupled_second.yaml" --restart "$work/coupled/restart_from.h5"
check_output "restart continues at step 2" "$work/out.txt" "restarted from .* at step 2, t = 0.0002"
check_output "and reports the mesh it restored" "$work/out.txt" "state at the restart: .* smallest cell volume ratio 0.9"
check_output "and takes the modal morphs from the checkpoint (no selection)" "$work/out.txt" "one morph per mode (.* s, the selections restored from the checkpoint)"
check "run --restart of a missing file is refused" expect_exit 1 "${mpirun[@]}" -np 2 "$spinflex" run "$work/coupled_second.yaml" --restart "$work/coupled/no_such_checkpoint.h5"
check_output "naming it" "$work/err.txt" "no_such_checkpoint.h5: no such file"
check "coupled restart: the same history, bit for bit" compare_histories "$work/coupled/two/coupled_2_history.h5" "$work/coupled/first/coupled_second_history.h5" 0
for field in /fields/state /fields/state_n /components/structure/state /components/structure/hlm_rate /components/motion/eta /components/motion/eta_previous /components/modal_morph/mode_1 /components/modal_morph/fingerprint; do
  check "coupled restart: $field bit for bit" h5diff "$work/coupled/two/coupled_2_checkpoint.h5" "$work/coupled/first/coupled_second_checkpoint.h5" $field $field
done
# The block ILU built once per physical step (the missile's and the wing's case files), in
# the streamwise order (the missile's, of the undeformed mesh): a restart still continues
# bit for bit, the factors rebuilt where the straight run rebuilds, in the same order.
coupled_case kept_straight 4 "" kept_straight "physical_step, ilu_ordering: streamwise"
coupled_case kept_first 2 "" kept_first "physical_step, ilu_ordering: streamwise"
check "coupled missile, factors kept per step, 4 steps" "${mpirun[@]}" -np 2 "$spinflex" run "$work/kept_straight.yaml"
check "and 2 steps" "${mpirun[@]}" -np 2 "$spinflex" run "$work/kept_first.yaml"
cp "$work/coupled/kept_first/kept_first_history.h5" "$work/coupled/kept_first/kept_second_history.h5"
coupled_case kept_second 4 "" kept_first "physical_step, ilu_ordering: streamwise"
check "then 2 more after a restart" "${mpirun[@]}" -np 2 "$spinflex" run "$work/kept_second.yaml" --restart "$work/coupled/kept_first/kept_first_checkpoint.h5"
check "the restart with kept factors: the same history, bit for bit" compare_histories "$work/coupled/kept_straight/kept_straight_history.h5" "$work/coupled/kept_first/kept_second_history.h5" 0
check "and the same state, bit for bit" h5diff "$work/coupled/kept_straight/kept_straight_checkpoint.h5" "$work/coupled/kept_first/kept_second_checkpoint.h5" /fields/state /fields/state
# Kept across physical steps too (built at steps 0, 1, 2 of 4 here): a restart at a multiple
# of the refresh steps continues bit for bit; elsewhere it says that its path differs.
every2="physical_step, preconditioner_refresh_steps: 2"
coupled_case across_straight 4 "" across_straight "$every2"
coupled_case across_first 2 "" across_first "$every2"
check "coupled missile, factors kept for 2 steps, 4 steps" "${mpirun[@]}" -np 2 "$spinflex" run "$work/across_straight.yaml"
# (The builds of the schedule are 3; a step whose Newton step with kept factors gains less
# than half an order rebuilds them early, counted apart: since session 20's steady start
# of the tiny missile, step 4 does so once.)
check_output "built at steps 0, 1 and 2, and any stale factors rebuilt apart" "$work/out.txt" "block preconditioner: \(3 builds, 0\|4 builds, 1\|5 builds, 2\) of them before their step"
check "and 2 steps" "${mpirun[@]}" -np 2 "$spinflex" run "$work/across_first.yaml"
cp "$work/coupled/across_first/across_first_history.h5" "$work/coupled/across_first/across_second_history.h5"
coupled_case across_second 4 "" across_first "$every2"
check "then 2 more after a restart at step 2" "${mpirun[@]}" -np 2 "$spinflex" run "$work/across_second.yaml" --restart "$work/coupled/across_first/across_first_checkpoint.h5"
check "the restart: the same history, bit for bit" compare_histories "$work/coupled/across_straight/across_straight_history.h5" "$work/coupled/across_first/across_second_history.h5" 0
check "and the same state, bit for bit" h5diff "$work/coupled/across_straight/across_straight_checkpoint.h5" "$work/coupled/across_first/across_second_checkpoint.h5" /fields/state /fields/state
coupled_case across_one 1 "" across_one "$every2"
check "a run of 1 step kept for 2" "${mpirun[@]}" -np 2 "$spinflex" run "$work/across_one.yaml"
cp "$work/coupled/across_one/across_one_history.h5" "$work/coupled/across_one/across_odd_history.h5"
coupled_case across_odd 2 "" across_one "$every2"
check "restarted at step 1" "${mpirun[@]}" -np 2 "$spinflex" run "$work/across_odd.yaml" --restart "$work/coupled/across_one/across_one_checkpoint.h5"
check_output "says that its path differs from a straight run's" "$work/out.txt" "step 1 is not a multiple of numerics.preconditioner_refresh_steps (2): the preconditioner is built now"
coupled_case across_three 2 "" across_three "physical_step, preconditioner_refresh_steps: 3"
check "factors kept for a count that does not divide checkpoint_every are refused" expect_exit 1 "${mpirun[@]}" -np 2 "$spinflex" run "$work/across_three.yaml"
check_output "naming both keys" "$work/err.txt" "'numerics.preconditioner_refresh_steps': 3 does not divide output.checkpoint_every (200): a restart from a checkpoint builds the preconditioner"
# The limiter relaxed between steps and the quadratic start (the missile's case files):
# 4 steps straight and 3 then a restart for 1 more end in the same bits (the checkpoint
# holds U^(n-2) and the step's limiter factors); 1 rank as 2; the keys' refusals.
relaxed="physical_step, limiter_step_relaxation: 0.5, subiteration_start: extrapolated_quadratic"
coupled_case relaxed_straight 4 "" relaxed_straight "$relaxed"
coupled_case relaxed_one 4 "" relaxed_one "$relaxed"
coupled_case relaxed_first 3 "" relaxed_first "$relaxed"
check "coupled missile, limiter relaxed between steps, quadratic start, 4 steps" "${mpirun[@]}" -np 2 "$spinflex" run "$work/relaxed_straight.yaml"
check "and on 1 rank" "${mpirun[@]}" -np 1 "$spinflex" run "$work/relaxed_one.yaml"
check "1 rank and 2 ranks: the same modal history (1e-10)" compare_histories "$work/coupled/relaxed_one/relaxed_one_history.h5" "$work/coupled/relaxed_straight/relaxed_straight_history.h5" 1e-10 subiterations,residual_evaluations,linear_iterations,residual_drop_orders,force_change
check "and 3 steps" "${mpirun[@]}" -np 2 "$spinflex" run "$work/relaxed_first.yaml"
check "whose checkpoint holds U^(n-2) and the limiter factors" bash -c "h5ls '$work/coupled/relaxed_first/relaxed_first_checkpoint.h5/fields' | grep -q '^state_nm1 ' && h5ls '$work/coupled/relaxed_first/relaxed_first_checkpoint.h5/fields' | grep -q '^limiter '"
cp "$work/coupled/relaxed_first/relaxed_first_history.h5" "$work/coupled/relaxed_first/relaxed_second_history.h5"
coupled_case relaxed_second 4 "" relaxed_first "$relaxed"
check "then 1 more after a restart at step 3" "${mpirun[@]}" -np 2 "$spinflex" run "$work/relaxed_second.yaml" --restart "$work/coupled/relaxed_first/relaxed_first_checkpoint.h5"
check "the restart: the same history, bit for bit" compare_histories "$work/coupled/relaxed_straight/relaxed_straight_history.h5" "$work/coupled/relaxed_first/relaxed_second_history.h5" 0
check "and the same state and limiter, bit for bit" h5diff "$work/coupled/relaxed_straight/relaxed_straight_checkpoint.h5" "$work/coupled/relaxed_first/relaxed_second_checkpoint.h5" /fields /fields
coupled_case relaxed_plain 4 "" relaxed_plain "physical_step"
check "a case without the keys continues from such a checkpoint" "${mpirun[@]}" -np 2 "$spinflex" run "$work/relaxed_plain.yaml" --restart "$work/coupled/relaxed_first/relaxed_first_checkpoint.h5"
coupled_case relaxed_old 4 "" relaxed_old "$relaxed"
check "and one with them from a checkpoint without the fields" "${mpirun[@]}" -np 2 "$spinflex" run "$work/relaxed_old.yaml" --restart "$work/coupled/kept_first/kept_first_checkpoint.h5"
check_output "saying that its first step takes the linear start" "$work/out.txt" "kept_first_checkpoint.h5 has no state_nm1 (U^(n-2)): the first step starts from the linear extrapolation"
check_output "and the live limiter" "$work/out.txt" "kept_first_checkpoint.h5 has no limiter factors: the first step takes the live limiter"
flow_case bad_step_relaxation 10
sed -i -e 's/^numerics: {/numerics: {limiter_step_relaxation: 0.5, /' "$work/bad_step_relaxation.yaml"
check "the step relaxation in a steady run is refused" expect_exit 1 "$spinflex" run "$work/bad_step_relaxation.yaml"
check_output "saying what it is for" "$work/err.txt" "bad_step_relaxation.yaml:[0-9]*: 'time.mode': numerics.limiter_step_relaxation is for unsteady runs"
coupled_case bad_relaxation 4 "" bad "physical_step, limiter_step_relaxation: 1.5"
check "a relaxation above 1 is refused" expect_exit 1 "$spinflex" run "$work/bad_relaxation.yaml"
check_output "naming the key" "$work/err.txt" "bad_relaxation.yaml:[0-9]*: 'numerics.limiter_step_relaxation': must be in (0, 1]"
cat > "$work/bad_centre.yaml" <<YAML
mesh: {file: $meshes/missile_tiny.msh}
freestream: {mach: 2.5, pressure: 35600.0, temperature: 236.15}
boundaries: {wall: slip_wall, farfield: farfield}
time: {mode: unsteady, time_step: 2.0e-4, steps: 2}
motion: {type: spin, spin_rate: 31.3, centre_of_mass: [2.37, 0.0, 0.0]}
structure: {file: $here/cases/missile/structure.yaml}
aeroelastic: {}
output: {directory: $work/coupled}
YAML
check "a rotation centre that is not the structure's centre of mass is refused" expect_exit 1 "$spinflex" run "$work/bad_centre.yaml"
check_output "naming both" "$work/err.txt" "motion.centre_of_mass = (2.37, 0, 0) m (.*bad_centre.yaml:5) differs from the structural model's (2.39909, 0, 0) m (.*structure.yaml:"
sed -e 's/, centre_of_mass: \[2.37, 0.0, 0.0\]//' -e "s|structure: {file: .*}|structure: {model: beam, spin_rate: 31.3, beam: {length: 4.74, bending_stiffness: 1.0e6, mass_per_length: 60.0}}|" "$work/bad_centre.yaml" > "$work/bad_spin.yaml"
check "a spin rate in the structure section is refused" expect_exit 1 "$spinflex" run "$work/bad_spin.yaml"
check_output "saying where the spin goes" "$work/err.txt" "bad_spin.yaml:6: 'structure.spin_rate': the spin is not a structure key: give it once, as motion.spin_rate"
sed -e 's/, centre_of_mass: \[2.37, 0.0, 0.0\]//' -e 's/^aeroelastic: {}/aeroelastic: {initial_displacement: [1, 0]}/' "$work/bad_centre.yaml" > "$work/bad_eta.yaml"
check "an initial displacement of the wrong length is refused" expect_exit 1 "$spinflex" run "$work/bad_eta.yaml"
check_output "naming the count" "$work/err.txt" "bad_eta.yaml:7: 'aeroelastic.initial_displacement': needs one value per mode used (8)"
sed -i 's/^aeroelastic: .*/aeroelastic: {modes: [1, 9]}/' "$work/bad_eta.yaml"
check "a mode the model does not have is refused" expect_exit 1 "$spinflex" run "$work/bad_eta.yaml"
check_output "naming it" "$work/err.txt" "'aeroelastic.modes': mode 9 does not exist (the model has 8"
sed -i 's/^aeroelastic: .*/aeroelastic: {release_at: 3}/' "$work/bad_eta.yaml"
check "an unknown aeroelastic key is refused" expect_exit 1 "$spinflex" run "$work/bad_eta.yaml"
check_output "naming the valid ones" "$work/err.txt" "bad_eta.yaml:7: unknown key 'aeroelastic.release_at' (valid keys: modes, initial_displacement"
sed -i 's/^aeroelastic: .*/aeroelastic: {force_stop_min_drop_orders: 2}/' "$work/bad_eta.yaml"
check "a residual floor for a stop on Q without that stop is refused" expect_exit 1 "$spinflex" run "$work/bad_eta.yaml"
check_output "saying what it needs" "$work/err.txt" "bad_eta.yaml:7: 'aeroelastic.force_stop_min_drop_orders': needs force_tolerance (the stop it bounds)"
sed -i 's/^aeroelastic: .*/aeroelastic: {force_tolerance: 1.0e-4, force_stop_min_drop_orders: 3}/' "$work/bad_eta.yaml"
check "a residual floor at the residual's own stop is refused" expect_exit 1 "$spinflex" run "$work/bad_eta.yaml"
check_output "naming that stop" "$work/err.txt" "'aeroelastic.force_stop_min_drop_orders': must be at least 0 and below time.subiteration_drop_orders (3), where the residual alone ends the sub-iterations"
sed -e 's/^aeroelastic: .*/aeroelastic: {}/' -e 's/^boundaries:/numerics: {bounded_cell_cfl_factor: 1.5}\nboundaries:/' "$work/bad_eta.yaml" > "$work/bad_cut.yaml"
check "a CFL cut above 1 is refused" expect_exit 1 "$spinflex" run "$work/bad_cut.yaml"
check_output "saying its range" "$work/err.txt" "bad_cut.yaml:3: 'numerics.bounded_cell_cfl_factor': must lie in (0, 1\] (1: no cut)"

# The paper's start on the coarse missile, no spin: eta_1(0) = 1 (a large deflection of
# mass-normalized modes: 0.118 m at the nose), 30 steps from the steady flow.
sed -e "s|file: mesh/missile_coarse.msh|file: $meshes/missile_coarse.msh|" -e "s|directory: ../../results/missile_steady_coarse|directory: $work/decay|" \
    -e "s|progress_every: 50|progress_every: 1000|" "$here/cases/missile/steady_coarse.yaml" > "$work/decay_steady.yaml"
check "steady flow about the coarse missile" "${mpirun[@]}" -np 2 "$spinflex" run "$work/decay_steady.yaml"
sed -e "s|file: mesh/missile_coarse.msh|file: $meshes/missile_coarse.msh|" \
    -e "s|file: ../../results/missile_steady_coarse/missile_steady_coarse_checkpoint.h5|file: $work/decay/missile_steady_coarse_checkpoint.h5|" \
    -e "s|file: structure.yaml|file: $here/cases/missile/structure.yaml|" -e "s|steps: 5000|steps: 30|" \
    -e "s|directory: ../../results/missile_aeroelastic_nospin_coarse|directory: $work/decay|" "$here/cases/missile/aeroelastic_nospin_coarse.yaml" > "$work/decay.yaml"
check "coupled coarse missile without spin, eta_1(0) = 1, 30 steps" "${mpirun[@]}" -np 2 "$spinflex" run "$work/decay.yaml"
check_output "prints the nose deflection at start" "$work/out.txt" "initial state: largest wall displacement 0.118. m at (0.0000, 0.0000, 0.0000) m"
check "starts at 1, stays bounded, keeps a valid mesh" /usr/bin/python3 -c "
import sys, h5py, numpy as np
f = h5py.File('$work/decay/missile_aeroelastic_nospin_coarse_history.h5')
eta = f['/modal/displacement'][...]
columns = f['/history'].attrs['columns'].decode().split(',')
h = f['/history'][...]
ratio = h[:, columns.index('min_volume_ratio')]
print('eta_1 from %.4f to %.4f, max |eta| %.4f, min volume ratio %.4f' % (eta[0, 0], eta[-1, 0], np.abs(eta).max(), ratio.min()))
assert eta.shape == (31, 8) and eta[0, 0] == 1.0
assert np.abs(eta).max() <= 1.0 + 1e-9 and 0.5 < eta[-1, 0] < 0.9  # cos(2 pi 19.93 Hz 6 ms) = 0.72
assert ratio.min() > 0.5
"

# AGARD 445.6 on the tiny wing mesh (12 488 cells): the flutter case's free stream from
# its similarity parameters, the steady flow rescaled to it, 1 rank against 2 ranks, the
# damping identification and the flutter search with its resume.
sed -e "s|file: mesh/agard445_coarse.msh|file: $meshes/agard445_tiny.msh|" -e "s|directory: ../../results/agard445_steady_coarse|directory: $work/agard|" \
    "$here/cases/agard445/steady_coarse.yaml" > "$work/agard_steady.yaml"
check "steady flow about the tiny AGARD wing" "${mpirun[@]}" -np 2 "$spinflex" run "$work/agard_steady.yaml"
agard_case() { # name steps directory [numerics]
  sed -e "s|file: mesh/agard445_coarse.msh|file: $meshes/agard445_tiny.msh|" \
      -e "s|file: ../../results/agard445_steady_coarse/agard445_steady_coarse_checkpoint.h5|file: $work/agard/agard445_steady_coarse_checkpoint.h5|" \
      -e "s|file: structure.yaml|file: $here/cases/agard445/structure.yaml|" -e "s|steps: 640 |steps: $2 |" -e "s|case: agard445_flutter_coarse|case: $1|" \
      -e "s|directory: ../../results/agard445_flutter_coarse|directory: $work/agard/$3|" -e "s|progress_every: 20|progress_every: 10|" \
      -e "s|checkpoint_every: 100|checkpoint_every: 0|" -e "s|fields_every: 40|fields_every: 0|" "$here/cases/agard445/flutter_coarse.yaml" > "$work/$1.yaml"
  if [ -n "${4:-}" ]; then sed -i "s|  krylov_iterations: 10|  krylov_iterations: 30|; s|  krylov_tolerance: .*|  krylov_tolerance: 1.0e-3|; s|  subiteration_drop_orders: .*|  subiteration_drop_orders: 9|; s|  max_subiterations: 20|  max_subiterations: 30|" "$work/$1.yaml"; fi
}
agard_case agard_1 6 one tight
agard_case agard_2 6 two tight
check "coupled AGARD wing, 6 steps on 1 rank" "${mpirun[@]}" -np 1 "$spinflex" run "$work/agard_1.yaml"
check_output "prints the free stream of the flutter point" "$work/out.txt" "free stream: M 0.901, V 274.27 m/s, rho 0.0995 kg/m^3, p 6585.69 Pa"
check_output "and rescales the steady flow to it" "$work/out.txt" "another free stream of the same Mach number, rescaled"
check "coupled AGARD wing, 6 steps on 2 ranks" "${mpirun[@]}" -np 2 "$spinflex" run "$work/agard_2.yaml"
check "1 rank and 2 ranks: the same generalized forces and displacements (1e-10)" compare_histories "$work/agard/one/agard_1_history.h5" "$work/agard/two/agard_2_history.h5" 1e-10 subiterations,residual_evaluations,linear_iterations,residual_drop_orders,force_change 7
agard_case agard_search 60 search
check "flutter search, 2 points of 60 steps" exits_0_or_3 "${mpirun[@]}" -np 2 "$spinflex" flutter "$work/agard_search.yaml" --speed-index 0.30:0.40 --max-points 2
check_output "identifies each point's flutter mode" "$work/out.txt" "speed index 0.40000: flutter mode .* Hz (omega/omega_alpha .*), damping ratio"
check_output "after running each (the marker the resumed call below must not print)" "$work/out.txt" "speed index 0.30000: V "
cp "$work/out.txt" "$work/search_out.txt"
check "each point's progress lines time its own steps (not the points before it)" /usr/bin/python3 -c "
import re, sys
rates = [float(m) for m in re.findall(r'step +60 .* ([0-9.]+) s/step', open('$work/search_out.txt').read())]
print(rates)
sys.exit(0 if len(rates) == 2 and rates[1] < 1.5 * rates[0] else 1)"
check "writes the table of points" /usr/bin/python3 -c "
import sys, h5py
f = h5py.File('$work/agard/search/agard_search_flutter.h5')
assert f['/points'].shape == (2, 6), f['/points'].shape
assert list(f['/points'][:, 0]) == [0.30, 0.40]"
check "a second call resumes and redoes no finished point" exits_0_or_3 "${mpirun[@]}" -np 2 "$spinflex" flutter "$work/agard_search.yaml" --speed-index 0.30:0.40 --max-points 2
check_output "saying so" "$work/out.txt" "agard_search_flutter.h5: 2 finished points, resuming"
check_no_output "and runs no point" "$work/out.txt" "speed index [0-9.]*: V "
check "damping identification of a history" "$spinflex" damping "$work/agard/search/agard_search_vf0.40000/agard_search_vf0.40000_history.h5" --modes 1,2
check_output "prints frequencies, damping ratios and the fit" "$work/out.txt" "fit quality: RMS(fit - signal) / RMS(signal) = "

# same_final_coefficients HISTORY_1 HISTORY_2 KEYS TOLERANCE: the two steady runs' last
# rows agree in each history column of KEYS (comma-separated) to TOLERANCE, relative.
same_final_coefficients() {
  /usr/bin/python3 - "$@" <<'PY'
import sys, h5py
files, keys, tolerance = sys.argv[1:3], sys.argv[3].split(','), float(sys.argv[4])
rows = []
for name in files:
    f = h5py.File(name)
    c = f['/history'].attrs['columns'].decode().split(',')
    rows.append({k: f['/history'][-1, c.index(k)] for k in keys})
differences = {k: abs(rows[0][k] - rows[1][k]) / abs(rows[0][k]) for k in keys}
print(' '.join('%s %.2e' % item for item in differences.items()))
sys.exit(0 if max(differences.values()) < tolerance else 1)
PY
}
# The lambda-shock wing (cases/transonic_wing: the ONERA M6 planform, NACA 0010, M 0.8395,
# 3.06 deg; 73 360 cells), the shipped case file from the free stream on 1 and 2 ranks: 6
# orders, and CN and Cm_y to 1e-5 (measured 5e-7 and 1e-6; 3 ranks 1.8e-6, 2.7e-6). LU-SGS
# alone stalls near 2.4 orders in 1500 iterations there (docs/performance.md, session 24).
for n in 1 2; do
  sed -e "s|file: mesh/transonic_wing_coarse.msh|file: $meshes/transonic_wing_coarse.msh|" \
      -e "s|directory: ../../results/transonic_wing_steady_coarse|directory: $work/wing_$n|" \
      "$here/cases/transonic_wing/steady_coarse.yaml" > "$work/wing_$n.yaml"
  check "the lambda-shock wing on $n rank(s)" "${mpirun[@]}" -np $n "$spinflex" run "$work/wing_$n.yaml" --require-convergence
  check_output "converges 6 orders within 60 iterations" "$work/out.txt" "converged after [1-5][0-9] iterations: residual fell 6"
  check_output "its frozen phase accelerated (anderson_depth)" "$work/out.txt" "Anderson acceleration (depth 3) combined [1-9][0-9]* of the frozen phase's iterations"
done
check "gives the same CN and Cm_y (1e-5) on 1 and 2 ranks" same_final_coefficients \
  "$work/wing_1/transonic_wing_steady_coarse_history.h5" "$work/wing_2/transonic_wing_steady_coarse_history.h5" cz,cmy 1e-5
# The limiter frozen on a stall (freeze_limiter_after_stall_iterations): the same wing with
# the freeze's drop set out of reach (4 orders) and a stall of 5 iterations freezes it at
# iteration 31 when written (37 with the finite-difference flux blocks), converges, and to
# the case file's forces (the refreezes end at the live limiter's answer either way); a
# restart inside the stall's count (at 29) continues bit for bit; the key without the
# freeze it brings forward is refused.
stall_case() { # name max_iterations [restart]
  sed -e "/^  freeze_limiter_after_stall_iterations: /d" \
      -e "s|^  freeze_limiter_after_orders: .*|  freeze_limiter_after_orders: 4\n  freeze_limiter_after_stall_iterations: 5|" \
      -e "s|max_iterations: 300|max_iterations: $2|" -e "s|directory: .*|directory: $work/$1|" "$work/wing_2.yaml" > "$work/$1.yaml"
  if [ -n "${3:-}" ]; then printf 'restart:\n  file: %s\n' "$3" >> "$work/$1.yaml"; fi
}
stall_case wing_stall 300
check "the lambda-shock wing, its limiter frozen on a stall" "${mpirun[@]}" -np 2 "$spinflex" run "$work/wing_stall.yaml" --require-convergence
check_output "says so" "$work/out.txt" "the limiter froze after 5 iterations without a new low of the second-order residual, .* orders below its first (freeze_limiter_after_stall_iterations)"
check "to the case file's CN and Cm_y (1e-5)" same_final_coefficients \
  "$work/wing_2/transonic_wing_steady_coarse_history.h5" "$work/wing_stall/transonic_wing_steady_coarse_history.h5" cz,cmy 1e-5
stall_case wing_stall_first 29
check "the same to iteration 29" "${mpirun[@]}" -np 2 "$spinflex" run "$work/wing_stall_first.yaml"
check "its checkpoint keeps the stall's count" bash -c "h5dump -a /limiter_stall_iterations '$work/wing_stall_first/transonic_wing_steady_coarse_checkpoint.h5' | grep -q '(0): [1-4]\$'"
stall_case wing_stall_second 300 "$work/wing_stall_first/transonic_wing_steady_coarse_checkpoint.h5"
check "and restarted there" "${mpirun[@]}" -np 2 "$spinflex" run "$work/wing_stall_second.yaml" --require-convergence
check "the restart continues bit for bit" h5diff "$work/wing_stall/transonic_wing_steady_coarse_checkpoint.h5" \
  "$work/wing_stall_second/transonic_wing_steady_coarse_checkpoint.h5" /fields/state /fields/state
sed -e "/^  freeze_limiter_after_orders: /d" -e "/^  limiter_refreeze/d" "$work/wing_stall.yaml" > "$work/bad_stall.yaml"
check "a stall freeze without freeze_limiter_after_orders is refused" expect_exit 1 "$spinflex" run "$work/bad_stall.yaml"
check_output "saying what it needs" "$work/err.txt" "'numerics.freeze_limiter_after_stall_iterations': brings the freeze forward: it needs freeze_limiter_after_orders"
# The Roe flux's frozen-dissipation Jacobian (numerics.preconditioner_flux_jacobian) is
# refused with another flux, naming the key and what it needs.
sed -e "/^  preconditioner_flux_jacobian: /d" -e "s|^  flux: roe|  flux: ausm_plus|" \
    -e "s|^  preconditioner: block_ilu|  preconditioner: block_ilu\n  preconditioner_flux_jacobian: frozen_dissipation|" \
    "$work/wing_2.yaml" > "$work/bad_flux_jacobian.yaml"
check "the frozen-dissipation Jacobian with AUSM+ is refused" expect_exit 1 "$spinflex" run "$work/bad_flux_jacobian.yaml"
check_output "naming the key and what it needs" "$work/err.txt" "preconditioner_flux_jacobian.*it needs flux roe"
# Anderson acceleration (numerics.anderson_depth): the same fixed point as without it (CN
# and Cm_y to 1e-5; measured the same to the printed 6 digits); its history is checkpointed,
# so a restart inside the accelerated phase (at iteration 30; the limiter froze at 21)
# continues bit for bit; with LU-SGS alone the key is refused.
sed -e "/^  anderson_depth: /d" -e "s|directory: .*|directory: $work/wing_plain|" "$work/wing_2.yaml" > "$work/wing_plain.yaml"
check "the lambda-shock wing without Anderson acceleration" "${mpirun[@]}" -np 2 "$spinflex" run "$work/wing_plain.yaml" --require-convergence
check "converges to the same CN and Cm_y (1e-5)" same_final_coefficients \
  "$work/wing_2/transonic_wing_steady_coarse_history.h5" "$work/wing_plain/transonic_wing_steady_coarse_history.h5" cz,cmy 1e-5
sed -e "s|max_iterations: 300|max_iterations: 30|" -e "s|directory: .*|directory: $work/wing_aa_first|" \
    "$work/wing_2.yaml" > "$work/wing_aa_first.yaml"
check "the lambda-shock wing to iteration 30" "${mpirun[@]}" -np 2 "$spinflex" run "$work/wing_aa_first.yaml"
check "its checkpoint holds the Anderson history" bash -c \
  "h5ls '$work/wing_aa_first/transonic_wing_steady_coarse_checkpoint.h5/fields' | grep -q anderson_history"
sed -e "s|directory: .*|directory: $work/wing_aa_second|" "$work/wing_2.yaml" > "$work/wing_aa_second.yaml"
printf 'restart:\n  file: %s\n' "$work/wing_aa_first/transonic_wing_steady_coarse_checkpoint.h5" >> "$work/wing_aa_second.yaml"
check "and restarted there" "${mpirun[@]}" -np 2 "$spinflex" run "$work/wing_aa_second.yaml" --require-convergence
check "the restart continues bit for bit" h5diff "$work/wing_2/transonic_wing_steady_coarse_checkpoint.h5" \
  "$work/wing_aa_second/transonic_wing_steady_coarse_checkpoint.h5" /fields/state /fields/state
sed -e "s|^  pseudo_time_solver: .*|  pseudo_time_solver: lu_sgs|" -e "/^  krylov_operator: /d" \
    -e "/^  preconditioner/d" "$work/wing_2.yaml" > "$work/bad_anderson.yaml"
check "Anderson acceleration of LU-SGS alone is refused" expect_exit 1 "$spinflex" run "$work/bad_anderson.yaml"
check_output "naming the key and what it needs" "$work/err.txt" "anderson_depth.*it needs pseudo_time_solver newton_krylov or lu_sgs_then_newton_krylov"

# The converged steady missile (coarse, 6 orders, the shipped case's numerics) on 1 and 2
# ranks: CN and CX to 1e-5 (issue 13). Frozen once at 2.5 orders, where the limiter
# chatters, the partitions froze different factors (1.7e-5 in CX; the former rule, counted
# from the first-order residual, gave 9e-4); refrozen at the converged states until no
# factor moves by 0.01, both solve the live limiter's problem (measured 1e-6 or better;
# the case file of session 23, refrozen after every iteration to 0.005: CX 1.1e-6, CN 2.7e-7).
for n in 1 2; do
  sed -e "s|file: mesh/missile_coarse.msh|file: $meshes/missile_coarse.msh|" \
      -e "s|directory: ../../results/missile_steady_coarse|directory: $work/steady_$n|" \
      -e "s|progress_every: 50|progress_every: 1000|" "$here/cases/missile/steady_coarse.yaml" > "$work/steady_$n.yaml"
  check "the steady coarse missile on $n rank(s)" "${mpirun[@]}" -np $n "$spinflex" run "$work/steady_$n.yaml" --require-convergence
  check_output "refreezes the limiter until it is converged too" "$work/out.txt" "the frozen problem converged (limiter check [0-9]*): the limiter of its state moves a factor by .*: the limiter is converged too"
done
check "gives the same CN and CX (1e-5) on 1 and 2 ranks" same_final_coefficients \
  "$work/steady_1/missile_steady_coarse_history.h5" "$work/steady_2/missile_steady_coarse_history.h5" cz,cx 1e-5
# The coupled spinning missile's violent start (eta_1(0) = 1, the shipped case's numerics)
# on one rank: the cells' order starts at the upstream end, so the block ILU of the
# supersonic flow is nearly exact; from a least-degree start the sub-iterations fell only
# 2.4, 1.7, 1.3 orders in 20 Newton steps (2 ranks happened to converge).
sed -e "s|file: mesh/missile_coarse.msh|file: $meshes/missile_coarse.msh|" -e "s|file: structure.yaml|file: $here/cases/missile/structure.yaml|" \
    -e "s|file: ../../results/missile_steady_coarse/missile_steady_coarse_checkpoint.h5|file: $work/steady_1/missile_steady_coarse_checkpoint.h5|" \
    -e "s|steps: 5000|steps: 3|" -e "s|fields_every: 50|fields_every: 0|" -e "s|checkpoint_every: 250|checkpoint_every: 0|" \
    -e "s|directory: .*|directory: $work/spin_start_1|" "$here/cases/missile/aeroelastic_spin_coarse.yaml" > "$work/spin_start_1.yaml"
check "the coupled spinning missile's start on 1 rank" "${mpirun[@]}" -np 1 "$spinflex" run "$work/spin_start_1.yaml"
check "converges every step (3.5 orders, or Q settled to 1e-4 at 2.75) in at most 10 sub-iterations" /usr/bin/python3 -c "
import h5py, sys
f = h5py.File('$work/spin_start_1/missile_aeroelastic_spin_coarse_history.h5')
c = f['/history'].attrs['columns'].decode().split(',')
h = f['/history'][1:]
its, orders = h[:, c.index('subiterations')], h[:, c.index('residual_drop_orders')]
settled = h[:, c.index('force_change')] <= 1e-4
print('sub-iterations', list(its), 'orders', list(orders), 'Q settled', list(settled))
done = (orders >= 3.5) | ((orders >= 2.75) & settled)
sys.exit(0 if len(its) == 3 and its.max() <= 10 and done.all() else 1)"
echo "cli: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
