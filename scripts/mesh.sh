#!/usr/bin/env bash
# Generates a mesh from the project's Gmsh scripts.
#   scripts/mesh.sh CASE LEVEL [OUTPUT]
# CASE:  missile | agard445 | transonic_wing (cases/CASE/CASE.geo) or a verification mesh
#        mixed_box | wedge | freestream_box (cases/verification/CASE.geo)
# LEVEL: coarse | medium | fine (fine: missile only; tiny: not for verification meshes, for tests;
#        verification meshes take 1, 2, 3...)
# OUTPUT defaults to cases/CASE/mesh/CASE_LEVEL.msh; an OUTPUT ending in .su2 is
# written in SU2 format, one ending in .bin.msh as binary MSH 4.1.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)

usage() { sed -n '2,8p' "$0" | sed 's/^# \{0,1\}//'; }
if [ $# -lt 2 ] || [ "$1" = "-h" ] || [ "$1" = "--help" ]; then
  usage
  [ $# -ge 1 ] && [ "$1" != "-h" ] && [ "$1" != "--help" ] && exit 2
  [ $# -ge 1 ] && exit 0
  exit 2
fi
case_name=$1
level_name=$2
case "$level_name" in
  tiny) level=0 ;; coarse) level=1 ;; medium) level=2 ;; fine) level=3 ;;
  [1-9]) level=$level_name ;;
  *) echo "mesh.sh: unknown level '$level_name' (expected tiny, coarse, medium, fine or 1-9)" >&2; exit 2 ;;
esac
case "$case_name" in
  missile|agard445|transonic_wing) geo="$here/cases/$case_name/$case_name.geo"; out_dir="$here/cases/$case_name/mesh" ;;
  mixed_box|wedge|freestream_box) geo="$here/cases/verification/$case_name.geo"; out_dir="$here/cases/verification/mesh"; verification=1 ;;
  *) echo "mesh.sh: unknown case '$case_name' (expected missile, agard445, transonic_wing, mixed_box, wedge or freestream_box)" >&2; exit 2 ;;
esac
if [ "$level" -eq 0 ] && [ "${verification:-0}" = 1 ]; then
  echo "mesh.sh: level tiny is for the missile, agard445 and transonic_wing only" >&2; exit 2
fi
if { [ "$case_name" = agard445 ] || [ "$case_name" = transonic_wing ]; } && [ "$level" -gt 2 ]; then
  echo "mesh.sh: $case_name has levels coarse and medium" >&2; exit 2
fi
output=${3:-$out_dir/${case_name}_${level_name}.msh}
mkdir -p "$(dirname "$output")"
command -v gmsh >/dev/null || { echo "mesh.sh: gmsh not found (apt-get install gmsh, or ./scripts/install-deps.sh)" >&2; exit 1; }
format=(-format msh41)
case "$output" in
  *.su2) format=(-format su2) ;;
  *.bin.msh) format=(-format msh41 -bin) ;;
esac
log="${output%.*}.gmsh.log"
echo "mesh.sh: meshing $case_name level $level_name -> $output"
if ! gmsh -3 "$geo" -setnumber level "$level" "${format[@]}" -o "$output" > "$log" 2>&1; then
  tail -20 "$log" >&2
  echo "mesh.sh: gmsh failed (full log: $log)" >&2
  exit 1
fi
if grep -q "^Error" "$log"; then
  grep "^Error" "$log" >&2
  echo "mesh.sh: gmsh reported errors (full log: $log)" >&2
  exit 1
fi
grep -E "nodes .* elements" "$log" | tail -1
