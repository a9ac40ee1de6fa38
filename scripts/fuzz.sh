#!/usr/bin/env bash
# Fuzzes the mesh readers with libFuzzer (clang, AddressSanitizer, UBSan) for a bounded
# time each: scripts/fuzz.sh [SECONDS_PER_READER] (default 60). Not part of the tests.
# Seeds: the generated test meshes (build/test-meshes). Crashes are kept in fuzz-out/.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
if [ "${1:-}" = "-h" ] || [ "${1:-}" = "--help" ]; then sed -n '2,4p' "$0" | sed 's/^# \{0,1\}//'; exit 0; fi
seconds=${1:-60}
command -v clang++ >/dev/null || apt-get install -y -q clang
out="$here/fuzz-out"
mkdir -p "$out"
meshes="$here/build/test-meshes"
[ -s "$meshes/mixed_box.msh" ] || "$here/scripts/generate-test-meshes.sh" "$meshes"
sources=("$here"/src/core/error.cpp "$here"/src/mesh/*.cpp "$here"/src/mesh/readers/*.cpp)
for reader in gmsh su2; do
  binary="$out/fuzz_$reader"
  clang++ -std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
    -I"$here/src" "${sources[@]}" "$here/tests/fuzz/fuzz_$reader.cpp" -o "$binary"
  corpus="$out/corpus_$reader"
  mkdir -p "$corpus"
  if [ "$reader" = gmsh ]; then
    cp "$meshes/mixed_box.msh" "$meshes/mixed_box.bin.msh" "$corpus/"
    head -c 4000 "$meshes/wedge.msh" > "$corpus/wedge_head.msh"
  else
    cp "$meshes/mixed_box.su2" "$corpus/"
  fi
  echo "fuzz.sh: $reader for $seconds s"
  (cd "$out" && "$binary" -max_total_time="$seconds" -max_len=200000 -rss_limit_mb=4096 \
     -artifact_prefix="$out/crash_${reader}_" "$corpus" 2>&1 | tail -5)
done
if ls "$out"/crash_* >/dev/null 2>&1; then echo "fuzz.sh: crashes found: $(ls "$out"/crash_*)"; exit 1; fi
echo "fuzz.sh: no crash"
