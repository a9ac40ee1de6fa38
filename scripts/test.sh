#!/usr/bin/env bash
# Installs what is missing, builds, and runs the whole test suite (ctest, including the
# 2-rank MPI tests). Exits non-zero on any failure.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
if [ "${1:-}" = "-h" ] || [ "${1:-}" = "--help" ]; then
  echo "usage: scripts/test.sh [ctest options, e.g. -R unit]"; exit 0
fi
"$here/scripts/install-deps.sh"
"$here/scripts/build.sh"
build=${SPINFLEX_BUILD_DIR:-$here/build}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
cd "$build"
ctest --output-on-failure --timeout 900 "$@"
