#!/usr/bin/env bash
# The main job on the paper's Mars example (section 4): check the PDDL, plan, build T'
# for rover A, draw it, and repair the paper's failures: the path w2-w1 blocked, the
# lander moved in sight (w3) and out of reach (w4).
set -euo pipefail
cd "$(dirname "$0")/.."
mars=${MARS:-build/cli/mars}
domain=domains/mars/domain.pddl
problem=problems/mars/paper.pddl
out=${DEMO_DIR:-$(mktemp -d)}
mkdir -p "$out"
echo "(files in $out)"

echo "== mars check $domain $problem"
$mars check "$domain" "$problem"

echo "== mars plan: the paper's plan"
$mars plan "$domain" "$problem" -o "$out/plan.json" --ipc "$out/plan.ipc"
cat "$out/plan.ipc"

echo "== mars extend: T' of rover-a"
$mars extend "$out/plan.json" --agent rover-a -o "$out/ts.mars"

echo "== mars show (text)"
$mars show "$out/ts.mars" --format text --max-states 16
$mars show "$out/ts.mars" --format dot -o "$out/ts.dot"
if command -v dot >/dev/null; then
  dot -Tsvg "$out/ts.dot" -o "$out/ts.svg" && echo "(T' drawn in $out/ts.svg)"
fi

state() {  # the paper's s_0 with some atoms replaced: state FILE FROM TO [FROM TO ...]
  local file=$1; shift
  local facts='(at rover-a w2)|(at-lander lander-l w2)|(path w1 w2)|(path w2 w1)|(path w1 w3)|(path w3 w1)|(path w2 w3)|(path w3 w2)|(empty rover-a-store)|(rock-at w1)'
  while (($#)); do facts=${facts//"$1"/$2}; shift 2; done
  python3 -c 'import json,sys; print(json.dumps({"facts": [f for f in sys.argv[1].split("|") if f]}))' "$facts" >"$file"
}

echo "== the path w2-w1 is blocked in s0: mars repair"
state "$out/blocked.json" '(path w2 w1)' ''
$mars repair "$out/ts.mars" --state "$out/blocked.json"

echo "== navigate w2 w1 had no effect (first situation): mars repair --failed-step 1"
state "$out/s0.json"
$mars repair "$out/ts.mars" --state "$out/s0.json" --failed-step 1

s2=('(at rover-a w2)' '(at rover-a w1)' '(empty rover-a-store)' '(full rover-a-store)'
    '(rock-at w1)' '(have-rock-analysis rover-a w1)')
echo "== after sampling, the lander has moved to w3 (in sight of w1): mars repair"
state "$out/lander-w3.json" "${s2[@]}" '(at-lander lander-l w2)' '(at-lander lander-l w3)'
$mars repair "$out/ts.mars" --state "$out/lander-w3.json"

echo "== the lander has moved to w4 (out of every waypoint's sight): needs help, exit 12"
state "$out/lander-w4.json" "${s2[@]}" '(at-lander lander-l w2)' '(at-lander lander-l w4)'
set +e
$mars repair "$out/ts.mars" --state "$out/lander-w4.json"
code=$?
set -e
echo "(exit code $code)"
[ "$code" -eq 12 ]

echo "== the team at work: mars simulate on the team problem with a scripted scenario"
echo "   (a move that did nothing, rover B blown away with a full store, the lander moved away,"
echo "    soil where the task has none: T', online search, another agent, replanning)"
$mars simulate domains/mars/domain.pddl problems/mars/team.pddl \
  --agents rover-a,rover-b,lander-l --scenario problems/mars/team-scenario.json \
  --events "$out/team-events.jsonl"
