#!/bin/bash
# A Slurm batch job for the coupled spinning missile on N ranks: partitions the mesh once
# (rank 0 alone, a few seconds for the 1.2 M-cell mesh), then runs the coupled case from
# the pre-partitioned file, stopping with a checkpoint 2 minutes before the allocation
# ends (Slurm's USR1 at --signal time, and --max-wall-time as a second guard). Submit
# again with RESTART set to continue: the run continues bit for bit.
#   sbatch --ntasks=64 scripts/cluster/missile_coupled.slurm
#   sbatch --ntasks=64 --export=ALL,RESTART=results/missile_aeroelastic_spin_medium/missile_aeroelastic_spin_medium_checkpoint.h5 scripts/cluster/missile_coupled.slurm
# Variables: CASE (default cases/missile/aeroelastic_spin_medium.yaml), MESH (the case's
# mesh, default cases/missile/mesh/missile_medium.msh), SPINFLEX (default build/spinflex),
# SRUN (default srun; e.g. "mpirun -np 2" to try the script outside Slurm).
# The steady start (cases/missile/steady_medium.yaml) is a job of its own, run first.
#SBATCH --job-name=spinflex-missile
#SBATCH --time=12:00:00
#SBATCH --signal=USR1@120
#SBATCH --output=spinflex-%j.log
set -euo pipefail
cd "${SLURM_SUBMIT_DIR:-.}"
case_file=${CASE:-cases/missile/aeroelastic_spin_medium.yaml}
mesh=${MESH:-cases/missile/mesh/missile_medium.msh}
spinflex=${SPINFLEX:-build/spinflex}
ranks=${SLURM_NTASKS:?run under sbatch with --ntasks}
partition="${mesh%.msh}_${ranks}.h5"
# One partition file per mesh and rank count: made once, reused by every later job. The
# run refuses a partition file whose recorded mesh digest differs from the case's mesh.
if [ ! -s "$partition" ]; then
  "$spinflex" partition "$mesh" --parts "$ranks" -o "$partition"
fi
# The case names its mesh; the partition file replaces the read and the METIS call.
run_case="$(dirname "$case_file")/.$(basename "$case_file" .yaml)_${SLURM_JOB_ID:-job}.yaml"
sed "s|^  file: \(.*\.msh\)$|  file: \1\n  partition_file: $(realpath "$partition")|" "$case_file" > "$run_case"
[ -n "${KEEP_CASE:-}" ] || trap 'rm -f "$run_case"' EXIT
# Wall time left for the run: the allocation's end minus 3 minutes of margin.
end=$(squeue -h -j "${SLURM_JOB_ID}" -o %e 2>/dev/null || true)
limit=()
if [ -n "$end" ] && [ "$end" != "N/A" ]; then
  seconds=$(( $(date -d "$end" +%s) - $(date +%s) - 180 ))
  [ "$seconds" -gt 60 ] && limit=(--max-wall-time "$seconds")
fi
restart=()
[ -n "${RESTART:-}" ] && restart=(--restart "$RESTART")
set +e
${SRUN:-srun} "$spinflex" run "$run_case" "${restart[@]}" "${limit[@]}"
status=$?
set -e
# 4: stopped with a checkpoint (the wall time or the signal): submit again with RESTART.
[ "$status" -eq 4 ] && echo "spinflex stopped with a checkpoint: resubmit with RESTART=<output>/<case>_checkpoint.h5"
exit "$status"
