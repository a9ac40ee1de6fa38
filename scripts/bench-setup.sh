#!/usr/bin/env bash
# Set-up, writes and memory of a run on the fine missile mesh (1.1 M cells; meshed if
# missing, about 3 min), 2 ranks: a 1-iteration steady run of cases/missile/steady_coarse.yaml
# on that mesh, from the .msh file (rank 0 reads and partitions it) and from a partition
# file (`spinflex partition`, each rank reads its part), REPEATS times alternated; prints the
# log's set-up split, the time to the solver's first iteration, the final writes and the
# peak memory. BINARY (default build/spinflex) may be another build to compare with.
#   usage: scripts/bench-setup.sh [REPEATS (default 2)] [BINARY]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
if [ "${1:-}" = "-h" ] || [ "${1:-}" = "--help" ]; then sed -n '2,8p' "$0" | sed 's/^# \{0,1\}//'; exit 0; fi
repeats=${1:-2}
. "$here/scripts/bench-common.sh" bench-setup
spinflex=${2:-$build/spinflex}
fine="$cases/mesh/missile_fine.msh"
[ -s "$fine" ] || "$here/scripts/mesh.sh" missile fine "$fine"
[ -s "$work/fine_2.h5" ] || "$spinflex" partition "$fine" --parts 2 -o "$work/fine_2.h5" | tail -1
sed -e "s|file: mesh/missile_coarse.msh|file: $fine|" -e "s|max_iterations: 2000|max_iterations: 1|" \
    -e "s|directory: .*|directory: $work/out|" "$cases/steady_coarse.yaml" > "$work/from_mesh.yaml"
sed -e "s|^  file: $fine|  file: $fine\n  partition_file: $work/fine_2.h5|" "$work/from_mesh.yaml" > "$work/from_partition_file.yaml"
for repeat in $(seq "$repeats"); do
  for variant in from_mesh from_partition_file; do
    echo "$variant (repeat $repeat):"
    "${mpirun[@]}" "$spinflex" run "$work/$variant.yaml" |
      grep -E "\] (read|steady run|wrote|peak memory)" | sed -e 's/^/  /' -e 's/ CFL .*//'
  done
done
