# Sourced by the missile benchmarks (bench-step.sh, bench-steady.sh): builds, sets
# build, mpirun (2 ranks), cases, mesh (the coarse missile, meshed if missing) and work
# (results/NAME, created). Needs `here` (the repository) set by the caller.
#   usage: . "$here/scripts/bench-common.sh" NAME
"$here/scripts/build.sh" >/dev/null
build=${SPINFLEX_BUILD_DIR:-$here/build}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
mpirun=(mpirun --oversubscribe --allow-run-as-root -np 2)
cases="$here/cases/missile"
mesh="$cases/mesh/missile_coarse.msh"
[ -s "$mesh" ] || "$here/scripts/mesh.sh" missile coarse "$mesh"
work="$here/results/$1"
mkdir -p "$work"
