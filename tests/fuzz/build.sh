#!/bin/sh
# Builds and runs the PDDL fuzzer with clang's libFuzzer, ASan and UBSan, outside any CMake
# build folder. Usage: tests/fuzz/build.sh [OUT_DIR] [SECONDS]
# The corpus is seeded with the good test pair and the benchmark PDDL (first byte: 0 for a
# domain, 1 for a problem).
set -eu
src=$(cd "$(dirname "$0")/../.." && pwd)
out=${1:-/tmp/mars-fuzz}
seconds=${2:-180}
mkdir -p "$out/corpus"
clang++ -std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
  -I"$src" "$src/tests/fuzz/parse_fuzz.cpp" "$src"/parser/*.cpp "$src"/core/*.cpp -lfmt \
  -o "$out/parse_fuzz"
seed() {  # seed FILE KIND
  name=$(basename "$(dirname "$1")")-$(basename "$1")
  { printf "$2"; cat "$1"; } > "$out/corpus/$name"
}
for f in "$src"/tests/data/good/domain.pddl; do seed "$f" '\000'; done
for f in "$src"/tests/data/good/problem.pddl; do seed "$f" '\001'; done
bench=${MARS_BENCHMARKS_DIR:-$src/../shared/benchmarks}
if [ -d "$bench" ]; then
  for f in "$bench"/*/domain*.pddl; do seed "$f" '\000'; done
  for f in "$bench"/*/p0[12].pddl; do seed "$f" '\001'; done
fi
"$out/parse_fuzz" -max_total_time="$seconds" -max_len=65536 -timeout=5 -rss_limit_mb=2048 \
  "$out/corpus"
