#!/usr/bin/env python3
"""Help between agents (`mars assist`), with every answer checked in the world.

For each problem: `mars plan --agents ... --team-dir` (the team's plan and one plan file
per agent), `mars extend` of each agent's file (its own T'). Then, for each step of the
plan and its agent X, the failures the paper names:
  - step i had no effect (X's T', `--failed-step i`);
  - seeded changes of a precondition variable of step i (exogenous events);
X's `mars repair` answers from its own T'. Each needs-help answer is given as it is to
`mars assist` with the other agents' T's (`--request`), policy keep-goals, `--replan`;
the team's continuation (or new plan) is executed on the PDDL with `mars validate` from
the observed state (`--write-problem`). Reported: answers by kind, helpers' verdicts, the
in-process time per helper (the answers' `time_us`), and checked / wrong counts.

  python3 bench/assist.py                        # mars team, rovers, satellite, logistics00
  python3 bench/assist.py --domains rovers --problems 3 --perturbations 5
  python3 bench/assist.py --cpu --problems 10 --perturbations 1 --extend-time-limit 20s

With --cpu, per problem also: `mars assist` as a command (up to three of its needs-help
requests, without --replan) in whole-process CPU (user + sys of the child) against
`mars --version`, run in turn so the machine's load falls on both alike; and all its requests
through one `mars assist --stream` process, the per-request CPU being the difference between
a stream of R copies of the requests and one of a single copy, over (R - 1) x requests.

Standard library only; timings mean little on a loaded machine.
"""
import argparse
import json
import os
import random
import statistics
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from repair import cpu_of, loglog_slope, plan_states, run, state_facts  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
AGENT_TYPES = {"rovers": "rover", "satellite": "satellite", "logistics00": "truck,airplane",
               "transport": "vehicle", "depot": "truck,hoist"}


def instances(bench, domains, per_domain, names=()):
    out = []
    for name in domains:
        if name == "mars":
            out.append(("mars", "team", ROOT / "domains/mars/domain.pddl",
                        ROOT / "problems/mars/team.pddl", ["--agents", "rover-a,rover-b,lander-l"]))
            continue
        folder = bench / name
        if not folder.is_dir():
            print(f"warning: {folder} not found, skipping {name}", file=sys.stderr)
            continue
        problems = sorted(folder.glob("p*.pddl"))
        problems = [p for p in problems if p.stem in names] if names else problems[:per_domain]
        for p in problems:
            d = folder / f"domain-{p.stem}.pddl"
            out.append((name, p.stem, d if d.exists() else folder / "domain.pddl", p,
                        ["--agent-type", AGENT_TYPES[name]]))
    return out


def owner_of(action, agents):
    for word in action.strip("()").split()[1:]:
        if word in agents:
            return word
    return None


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--mars", default=str(ROOT / "build" / "cli" / "mars"))
    ap.add_argument("--benchmarks", default=os.environ.get("MARS_BENCHMARKS_DIR", str(ROOT.parent / "shared" / "benchmarks")))
    ap.add_argument("--domains", default="mars,rovers,satellite,logistics00")
    ap.add_argument("--problems", type=int, default=3)
    ap.add_argument("--problem-names", default="", help="these problems (p08,p09,p10) instead of the first --problems")
    ap.add_argument("--perturbations", type=int, default=3, help="exogenous changes per step")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--json", help="write all rows here")
    ap.add_argument("--extend-time-limit", default="", help="per agent's T' (default: none)")
    ap.add_argument("--cpu", action="store_true", help="also assist's whole-process CPU against --version")
    ap.add_argument("--rounds", type=int, default=11, help="--cpu: runs of each command")
    ap.add_argument("--stream-repeats", type=int, default=20, help="--cpu: copies of the requests in the long stream")
    ap.add_argument("--work", help="keep the team plans, T's and --cpu's stream requests here")
    ap.add_argument("--callgrind", action="store_true",
                    help="--cpu: also count instructions (valgrind --tool=callgrind): repeatable under load")
    args = ap.parse_args()
    mars, rng = args.mars, random.Random(args.seed)
    if not Path(args.benchmarks).is_dir():
        print(f"benchmark folder {args.benchmarks} absent: only the bundled team problem", file=sys.stderr)
    rows, cpu_rows = [], []
    with tempfile.TemporaryDirectory(prefix="mars-assist-bench-") as tmp:
        tmp = Path(args.work) if args.work else Path(tmp)
        tmp.mkdir(parents=True, exist_ok=True)
        for name, prob, domain, problem, agent_args in instances(Path(args.benchmarks), args.domains.split(","), args.problems,
                                                                    [n for n in args.problem_names.split(",") if n]):
            tag = f"{name}/{prob}"
            team_dir = tmp / tag.replace("/", "-")
            team_dir.mkdir(exist_ok=True)
            proc, _ = run([mars, "-q", "plan", str(domain), str(problem), *agent_args, "--team-dir",
                           str(team_dir), "-o", str(team_dir / "plan.json"), "--time-limit", "60s"])
            if proc.returncode != 0:
                print(f"{tag}: mars plan exit {proc.returncode}, skipped", file=sys.stderr)
                continue
            plan = json.loads((team_dir / "plan.json").read_text())
            agents = plan["team"]["agents"]
            if len(agents) < 2:
                print(f"{tag}: one agent only, nobody to ask: skipped", file=sys.stderr)
                continue
            for agent in agents:
                limit = ["--time-limit", args.extend_time_limit] if args.extend_time_limit else []
                proc, _ = run([mars, "-q", "extend", str(team_dir / f"{agent}.json"), "-o", str(team_dir / f"{agent}.mars"), *limit])
                if proc.returncode != 0:
                    print(f"{tag}: extend {agent} exit {proc.returncode}", file=sys.stderr)
            ts_json = team_dir / "joint.json"
            run([mars, "-q", "extend", str(team_dir / "plan.json"), "-o", str(ts_json), "--seed-budget", "0", "--no-first-situation"])
            joint = json.loads(ts_json.read_text())
            task, states = plan["task"], plan_states(joint)
            ops = [s["operator"] for s in plan["plan"]]
            failures = []
            for i, step in enumerate(plan["plan"]):
                agent = owner_of(step["action"], agents)
                if agent is None:
                    continue
                failures.append((agent, states[i], ["--failed-step", str(i + 1)], "no-effect", i + 1))
                pre_vars = [v for v, _ in task["operators"][ops[i]]["pre"] if len(task["variables"][v]["values"]) > 1]
                for _ in range(args.perturbations if pre_vars else 0):
                    state = list(states[i])
                    v = rng.choice(pre_vars)
                    state[v] = rng.choice([d for d in range(len(task["variables"][v]["values"])) if d != state[v]])
                    failures.append((agent, state, [], "exogenous", i + 1))
            asked = []  # (helpers, state file, request file) of each needs-help answer
            for agent, state, extra, kind, step in failures:
                state_file = team_dir / "state.json"
                state_file.write_text(json.dumps(state_facts(joint["task"], state)))
                proc, _ = run([mars, "-q", "repair", str(team_dir / f"{agent}.mars"), "--state", str(state_file), *extra])
                try:
                    answer = json.loads(proc.stdout)
                except json.JSONDecodeError:
                    print(f"{tag}: repair exit {proc.returncode}: {proc.stderr.strip()[:200]}", file=sys.stderr)
                    continue
                row = {"instance": tag, "agent": agent, "kind": kind, "step": step, "repair": answer["status"]}
                if answer["status"] == "needs-help" and answer.get("help"):
                    need = team_dir / "need.json"
                    need.write_text(proc.stdout)
                    helpers = []
                    for other in agents:
                        if other != agent:
                            helpers += ["--helper", str(team_dir / f"{other}.mars")]
                    if args.cpu:
                        k = len(asked)
                        (team_dir / f"state-{k}.json").write_text(state_file.read_text())
                        (team_dir / f"need-{k}.json").write_text(proc.stdout)
                        asked.append((helpers, team_dir / f"state-{k}.json", team_dir / f"need-{k}.json"))
                    observed = team_dir / "observed.pddl"
                    proc, wall = run([mars, "-q", "assist", *helpers, "--state", str(state_file), "--request", str(need),
                                      "--replan", "--write-problem", str(observed)])
                    if proc.returncode not in (0, 12):
                        print(f"{tag}: assist exit {proc.returncode}: {proc.stderr.strip()[:300]}", file=sys.stderr)
                        row["assist"] = f"exit {proc.returncode}"
                        rows.append(row)
                        continue
                    a = json.loads(proc.stdout)
                    row.update({"assist": a["status"], "chosen": a["chosen"], "assist_wall_s": wall,
                                "helper_us": [h["time_us"] for h in a["helpers"]],
                                "helper_cpu_us": [h["cpu_us"] for h in a["helpers"]],
                                "verdicts": [h["answer"] for h in a["helpers"]]})
                    actions = a["continuation"] if a["status"] == "helped" else a.get("replan", {}).get("plan", [])
                    row["complete"] = a.get("continuation_complete", False) or a["status"] == "replanned"
                    if a["status"] == "replanned" or (a["status"] == "helped" and row["complete"]):
                        plan_file = team_dir / "answer.plan"
                        plan_file.write_text("\n".join(actions) + "\n")
                        v, _ = run([mars, "-q", "validate", str(domain), str(observed), str(plan_file)])
                        row["valid"] = v.returncode == 0
                rows.append(row)
            print(f"{tag}: {len(agents)} agents, makespan {plan['team']['makespan']} for {len(ops)} steps, "
                  f"{len(failures)} failures", file=sys.stderr)
            if args.cpu and asked:
                cpu_rows.append(assist_cpu(mars, tag, team_dir, asked, args))
    summarize(rows)
    if args.cpu:
        summarize_cpu(cpu_rows, args)
    if args.json:
        Path(args.json).write_text(json.dumps({"failures": rows, "cpu": cpu_rows}, indent=1))


def assist_cpu(mars, tag, team_dir, asked, args):
    """`mars assist` of one problem as a command against `mars --version`, and per request
    through `--stream`."""
    picks = sorted({0, len(asked) // 2, len(asked) - 1})
    cmds = {"version": [mars, "--version"]}
    for k in picks:
        helpers, state, need = asked[k]
        cmds[k] = [mars, "-q", "assist", *helpers, "--state", str(state), "--request", str(need)]
    cpu = {k: [] for k in cmds}
    for _ in range(args.rounds):
        for k, cmd in cmds.items():
            seconds, code = cpu_of(cmd)
            if k != "version" and code not in (0, 12):
                print(f"{tag}: assist exit {code}", file=sys.stderr)
            cpu[k].append(seconds)
    version = statistics.median(cpu["version"])
    assist = statistics.median(statistics.median(cpu[k]) for k in picks)
    # The searches each answer reports (the helpers' cpu_us: their searches and ways back).
    reported = statistics.median(
        sum(h["cpu_us"] for h in json.loads(run(cmds[k])[0].stdout)["helpers"]) * 1e-6 for k in picks)
    ir = {}
    if args.callgrind:
        ir = {k: instructions(cmd) for k, cmd in cmds.items()}
    # The stream: requests with the same helpers (the first request's), as lines.
    helpers = asked[0][0]
    lines = [dict(json.loads(s.read_text()), request=json.loads(n.read_text()))
             for h, s, n in asked if h == helpers]
    text = "".join(json.dumps(line) + "\n" for line in lines)
    cmd = [mars, "-q", "assist", *helpers, "--stream"]
    (team_dir / "stream.jsonl").write_text(text)  # for a closer look: cmd < stream.jsonl
    (team_dir / "stream.cmd").write_text(" ".join(cmd[1:]) + "\n")
    short = statistics.median(cpu_of(cmd, stdin=text)[0] for _ in range(5))
    long = statistics.median(cpu_of(cmd, stdin=text * args.stream_repeats)[0] for _ in range(5))
    per_request = max(0.0, long - short) / ((args.stream_repeats - 1) * len(lines))
    if args.callgrind:
        ir["stream_request"] = (instructions(cmd, text * args.stream_repeats) - instructions(cmd, text)) / (
            (args.stream_repeats - 1) * len(lines))
    size = sum(Path(h).stat().st_size for h in helpers[1::2])
    print(f"{tag}: assist CPU {assist * 1e3:.2f} ms against --version {version * 1e3:.2f} ms "
          f"({assist / version:.2f}x; 1.5x + the searches it reports {(1.5 * version + reported) * 1e3:.2f} ms); "
          f"--stream {per_request * 1e6:.0f} us per request ({len(lines)} requests)"
          + (f"; instructions: assist {statistics.median(ir[k] for k in picks) / 1e6:.2f} M, --version "
             f"{ir['version'] / 1e6:.2f} M, stream {ir['stream_request'] / 1e3:.0f} k per request" if ir else ""),
          file=sys.stderr)
    return {"instance": tag, "requests": len(asked), "helpers": len(helpers) // 2, "helper_bytes": size,
            "version_cpu_s": version, "assist_cpu_s": assist, "reported_search_cpu_s": reported,
            "stream_request_cpu_s": per_request, "stream_lines": len(lines),
            "instructions": {str(k): v for k, v in ir.items()}}


def instructions(cmd, stdin=None):
    """Instructions the process runs (valgrind --tool=callgrind), its output discarded."""
    import re
    import subprocess
    proc = subprocess.run(["valgrind", "--tool=callgrind", "--callgrind-out-file=/dev/null", *cmd],
                          input=stdin, capture_output=True, text=True)
    found = re.search(r"refs:\s+([\d,]+)", proc.stderr)
    if not found:
        raise RuntimeError(f"callgrind gave no count for {cmd[:3]}: {proc.stderr[-300:]}")
    return int(found.group(1).replace(",", ""))


def summarize_cpu(rows, args):
    if not rows:
        print("assist CPU: no needs-help request to measure")
        return
    print(f"\nmars assist as a command ({args.rounds} runs of each, medians; CPU = user + sys of the process)")
    print(f"{'instance':22} {'helpers':>7} {'KiB':>7} {'version':>8} {'assist':>7} {'x':>5} {'stream_us':>9}")
    for r in rows:
        print(f"{r['instance']:22} {r['helpers']:>7} {r['helper_bytes'] / 1024:>7.0f} {r['version_cpu_s'] * 1e3:>8.2f} "
              f"{r['assist_cpu_s'] * 1e3:>7.2f} {r['assist_cpu_s'] / r['version_cpu_s']:>5.2f} "
              f"{r['stream_request_cpu_s'] * 1e6:>9.0f}")
    ratios = [r["assist_cpu_s"] / r["version_cpu_s"] for r in rows]
    largest = max(rows, key=lambda r: r["helper_bytes"])
    print(f"assist: median {statistics.median(ratios):.2f}x `mars --version`, max {max(ratios):.2f}x; "
          f"largest helpers ({largest['instance']}, {largest['helper_bytes'] / 1e6:.1f} MB) "
          f"{largest['assist_cpu_s'] / largest['version_cpu_s']:.2f}x")
    within = sum(1 for r in rows if r["assist_cpu_s"] <= 1.5 * r["version_cpu_s"] + r["reported_search_cpu_s"])
    print(f"assist within 1.5x --version plus the searches it reports: {within} of {len(rows)}")
    with_ir = [r for r in rows if r.get("instructions")]
    if with_ir:
        def ir_ratio(r):
            i = r["instructions"]
            picks = [v for k, v in i.items() if k not in ("version", "stream_request")]
            return statistics.median(picks) / i["version"]
        print(f"instructions (callgrind): assist / --version median {statistics.median(ir_ratio(r) for r in with_ir):.2f}x, "
              f"max {max(ir_ratio(r) for r in with_ir):.2f}x; --stream per request median "
              f"{statistics.median(r['instructions']['stream_request'] for r in with_ir) / 1e3:.0f} k instructions")
    excess = [(r["helper_bytes"], max(1e-6, r["assist_cpu_s"] - r["version_cpu_s"])) for r in rows]
    print(f"CPU above --version against the helpers' size, log-log slope: {loglog_slope(excess):.2f}")
    q = [r["stream_request_cpu_s"] for r in rows]
    print(f"--stream per request: median {statistics.median(q) * 1e6:.0f} us, max {max(q) * 1e6:.0f} us (goal <= 200 us)")


def summarize(rows):
    by = {}
    for r in rows:
        by[r["repair"]] = by.get(r["repair"], 0) + 1
    print(f"{len(rows)} failures; repair alone: " + ", ".join(f"{k} {v}" for k, v in sorted(by.items())))
    asked = [r for r in rows if "assist" in r]
    outcome = {}
    for r in asked:
        outcome[r["assist"]] = outcome.get(r["assist"], 0) + 1
    print(f"needs-help given to mars assist: {len(asked)}: " + ", ".join(f"{k} {v}" for k, v in sorted(outcome.items())))
    partial = [r for r in asked if r.get("assist") == "helped" and not r.get("complete")]
    print(f"helped with a partial continuation (the helper keeps its own goals but does not rejoin the "
          f"plan; the asker repairs again after it): {len(partial)}")
    checked = [r for r in asked if "valid" in r]
    print(f"continuations checked with mars validate: {len(checked)}, wrong: {sum(1 for r in checked if not r['valid'])}")
    us = [t for r in asked for t in r.get("helper_us", [])]
    cpu = [t for r in asked for t in r.get("helper_cpu_us", [])]
    if us:
        print(f"time per helper in process: median {statistics.median(us):.0f} us, max {max(us):.0f} us "
              f"(wall clock); CPU median {statistics.median(cpu):.0f} us, p95 "
              f"{sorted(cpu)[int(0.95 * (len(cpu) - 1))]:.0f} us, max {max(cpu):.0f} us; over {len(us)} "
              f"helper answers; load average {os.getloadavg()[0]:.1f}")
    verdicts = {}
    for r in asked:
        for v in r.get("verdicts", []):
            verdicts[v] = verdicts.get(v, 0) + 1
    print("helper verdicts: " + ", ".join(f"{k} {v}" for k, v in sorted(verdicts.items())))


if __name__ == "__main__":
    main()
