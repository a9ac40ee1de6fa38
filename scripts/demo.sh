#!/usr/bin/env bash
# The main job on the small default case: installs what is missing, builds (Release),
# generates the coarse missile mesh, and runs `spinflex run` on 2 MPI ranks (mesh check,
# METIS partition, halo exchange, HDF5 + XDMF output of partition id and cell volume),
# then prints the missile's structural frequencies without and with spin and writes the
# frequency-versus-spin-rate sweep and its figure.
# Results: results/missile_coarse/ (open missile_coarse.xdmf in ParaView).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
if [ "${1:-}" = "-h" ] || [ "${1:-}" = "--help" ]; then
  sed -n '2,7p' "$0" | sed 's/^# \{0,1\}//'; exit 0
fi
"$here/scripts/install-deps.sh"
"$here/scripts/build.sh"
build=${SPINFLEX_BUILD_DIR:-$here/build}
mesh="$here/cases/missile/mesh/missile_coarse.msh"
if [ ! -s "$mesh" ] || [ "$here/cases/missile/missile.geo" -nt "$mesh" ]; then
  "$here/scripts/mesh.sh" missile coarse "$mesh"
fi
"$build/spinflex" info "$mesh"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
mpirun --oversubscribe --allow-run-as-root -np 2 "$build/spinflex" run "$here/cases/missile/coarse.yaml"
results="$here/results/missile_coarse"
"$build/spinflex" modes "$here/cases/missile/structure.yaml" --spin-sweep 0:100:1 -o "$results/modes.h5"
/usr/bin/python3 "$here/scripts/plot_modes.py" "$results/modes.h5" -o "$results/frequency_vs_spin.png"
echo "demo: results in $results"
