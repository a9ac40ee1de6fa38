#!/usr/bin/env bash
# Checks that ParaView opens spinflex results: installs ParaView's Python (large, so not
# part of install-deps.sh), writes the main job's output on the mixed-element box and
# opens it with pvpython. usage: scripts/check-paraview.sh [RESULT.xdmf]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
if [ "${1:-}" = "-h" ] || [ "${1:-}" = "--help" ]; then sed -n '2,4p' "$0" | sed 's/^# \{0,1\}//'; exit 0; fi
command -v pvpython >/dev/null || DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends python3-paraview paraview
result=${1:-}
if [ -z "$result" ]; then
  "$here/scripts/build.sh" >/dev/null
  work=$(mktemp -d)
  "$here/scripts/mesh.sh" mixed_box 1 "$work/mixed_box.msh" >/dev/null
  printf 'case: mixed_box\nmesh:\n  file: mixed_box.msh\noutput:\n  directory: .\n' > "$work/case.yaml"
  OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 \
    mpirun --oversubscribe --allow-run-as-root -np 2 "${SPINFLEX_BUILD_DIR:-$here/build}/spinflex" run "$work/case.yaml"
  result="$work/mixed_box.xdmf"
fi
pvpython "$here/scripts/paraview_check.py" "$result"
