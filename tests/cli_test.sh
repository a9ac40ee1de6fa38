#!/usr/bin/env bash
# Command-line tests of spinflex: --help everywhere, exit codes, clear errors on bad
# input, and the main job on 2 ranks (on-the-fly partitioning and a partition file).
# usage: cli_test.sh SPINFLEX MESH_DIR WORK_DIR
set -uo pipefail
spinflex=$1
meshes=$2
work=$3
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

echo "cli: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
