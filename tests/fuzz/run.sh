#!/usr/bin/env bash
# Seeds the corpora from the shipped files and runs every fuzz target for a bounded time,
# two at a time (the CI machine has 2 cores). A crash, leak, sanitizer report, timeout or
# out-of-memory fails the run; the input that did it is kept in OUT/artifacts/<target>/.
# Usage: tests/fuzz/run.sh BUILD_DIR [SECONDS_PER_TARGET] [OUT_DIR]
#   BUILD_DIR: configured with CXX=clang++ -DMARS_FUZZ=ON and built (fuzz_* and mars).
set -euo pipefail
src=$(cd "$(dirname "$0")/../.." && pwd)
build=$(realpath "$1")
seconds=${2:-60}
out=${3:-$build/fuzz-run}
mars="$build/cli/mars"
bench=${MARS_BENCHMARKS_DIR:-$src/../shared/benchmarks}
mkdir -p "$out"

# seed TARGET FILE [PREFIX_BYTE]: one corpus file named after the file's place.
seed() {
  local dir="$out/seeds/$1" name
  mkdir -p "$dir"
  name=$(echo "$2" | sed "s|^$src/||; s|^$bench/|bench-|; s|/|-|g")
  if [ $# -ge 3 ]; then { printf "$3"; cat "$2"; } > "$dir/$name"; else cp "$2" "$dir/$name"; fi
}
work="$out/work"
rm -rf "$work" "$out/seeds"
mkdir -p "$work"

# PDDL: our domains and problems, the malformed ones, the benchmarks when present.
for f in "$src"/domains/*/domain.pddl "$src"/tests/data/*/domain.pddl "$src"/tests/data/bad/*.pddl; do
  seed pddl "$f" '\000'
done
for f in "$src"/problems/*/*.pddl "$src"/tests/data/*/problem.pddl "$src"/tests/data/bad/*.pddl; do
  seed pddl "$f" '\001'
done
if [ -d "$bench" ]; then
  for f in "$bench"/*/domain.pddl; do seed pddl "$f" '\000'; done
  for f in "$bench"/*/p01.pddl; do seed pddl "$f" '\001'; done
fi
# PDDL 2.1 durative actions: each temporal domain also translated against the target's small
# problem ('\002'), the temporal Mars problem also translated against its temporal domain ('\003').
tbench=$(dirname "$bench")/benchmarks-temporal
for f in "$src"/domains/mars-temporal/domain.pddl "$src"/tests/data/bad/*durati*.pddl; do
  seed pddl "$f" '\002'
done
for f in "$src"/problems/mars-temporal/*.pddl; do seed pddl "$f" '\003'; done
if [ -d "$tbench" ]; then
  for f in "$tbench"/*/domain.pddl; do seed pddl "$f" '\002'; done
  for f in "$tbench"/*/p01.pddl; do seed pddl "$f" '\001'; done
fi

# output.sas, plan.json, T' (ts.json and binary) and states from the Mars example, made by mars itself.
domain=$src/domains/mars/domain.pddl
for p in "$src"/problems/mars/paper.pddl "$src"/problems/mars/p01.pddl; do
  n=$(basename "$p" .pddl)
  "$mars" -q translate "$domain" "$p" -o "$work/$n.sas"
  "$mars" -q plan "$domain" "$p" -o "$work/$n.plan.json" --ipc "$work/$n.ipc" >/dev/null
  "$mars" -q extend "$work/$n.plan.json" --agent rover-a -o "$work/$n.ts.json"
  "$mars" -q extend "$work/$n.plan.json" --agent rover-a -o "$work/$n.ts.mars"
  seed sas "$work/$n.sas"
  seed plan "$work/$n.plan.json"
  seed plan "$work/$n.ipc"
  seed ts "$work/$n.ts.json"
  seed ts "$work/$n.ts.mars"
done
for f in "$src"/tests/data/plans/* "$src"/problems/*/*.plan; do seed plan "$f"; done
for f in "$src"/problems/mars/*.json; do seed state "$f" '\000'; done
for f in "$src"/problems/mars/*.pddl; do seed state "$f" '\001'; done

status=0
run() {  # run TARGET: fuzz for $seconds, corpus grows in $out/corpus/TARGET
  local t=$1
  mkdir -p "$out/corpus/$t" "$out/artifacts/$t"
  if "$build/tests/fuzz/fuzz_$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
      -max_len=65536 -print_final_stats=1 -artifact_prefix="$out/artifacts/$t/" \
      "$out/corpus/$t" "$out/seeds/$t" > "$out/$t.log" 2>&1; then
    echo "fuzz_$t: $(grep -m1 -o 'stat::number_of_executed_units: *[0-9]*' "$out/$t.log" | grep -o '[0-9]*$') runs in ${seconds}s, no finding"
  else
    echo "fuzz_$t: FINDING, see $out/$t.log and $out/artifacts/$t/" >&2
    tail -40 "$out/$t.log" >&2
    return 1
  fi
}
targets=(pddl sas plan state ts)
for ((i = 0; i < ${#targets[@]}; i += 2)); do
  pids=()
  for t in "${targets[@]:i:2}"; do run "$t" & pids+=($!); done
  for p in "${pids[@]}"; do wait "$p" || status=1; done
done
exit $status
