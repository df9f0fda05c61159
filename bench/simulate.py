#!/usr/bin/env python3
"""The execution loop under random failures: the paper's strategy against replanning.

For each problem and seed, `mars simulate` runs twice with the same seeded random failures
(`--no-effect P --event-rate R`): `--strategy paper` (retry, the reactive planner on T' and
its bounded online search, the other agents, then replanning) and `--strategy replan`
(replanning at every failure, the PELEA-style baseline). Every run that says it reached the
goal is replayed from its events log apart from mars's simulator (`mars validate --events`).

Printed per domain and in total, per strategy: runs reaching the goal, failures by how they
were fixed, total deliberation CPU (the failing agent's thread: its reactive searches, the
helpers' answers and the help-finding, and the planner; in one process the helpers' CPU is
the asker's), the ratio paper / replan (goal: at most 0.1), the T's rebuilt and the tasks
grounded while plans run (not deliberation, shown beside it), executed cost (median, and
the median of paper / replan per run), and ticks against the first plan's makespan and
length.

  python3 bench/simulate.py                                   # the issue's set, 10 seeds
  python3 bench/simulate.py --sets rovers --problems p04,p05 --seeds 3

Standard library only; CPU seconds are what a loaded machine inflates least.
"""
import argparse
import concurrent.futures
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
AGENTS = {"rovers": ["--agent-type", "rover"], "satellite": ["--agent-type", "satellite"],
          "logistics00": ["--agent-type", "truck,airplane"]}
CODMAP = ["rovers", "satellites", "logistics00", "depot"]


def instances(bench, sets, problems):
    out = []
    for name in sets:
        if name == "mars":
            for p in ["p02", "p03", "team"]:
                out.append(("mars", p, ROOT / "domains/mars/domain.pddl",
                            ROOT / f"problems/mars/{p}.pddl", ["--agent-type", "rover,lander"]))
        elif name == "codmap":
            ma = bench.parent / "benchmarks-ma"
            if not ma.is_dir():
                print(f"warning: {ma} not found, skipping the CoDMAP teams", file=sys.stderr)
                continue
            for d in CODMAP:
                for p in ["p01", "p02", "p03"]:
                    out.append((f"codmap-{d}", p, ma / d / "domain.pddl", ma / d / f"{p}.pddl", []))
        else:
            folder = bench / name
            if not folder.is_dir():
                print(f"warning: {folder} not found, skipping {name}", file=sys.stderr)
                continue
            for p in problems:
                if (folder / f"{p}.pddl").exists():
                    out.append((name, p, folder / "domain.pddl", folder / f"{p}.pddl", AGENTS.get(name, [])))
    return out


def one_run(args, name, prob, domain, problem, agent_args, seed, strategy, workdir):
    events = Path(workdir) / f"{name}-{prob}-{seed}-{strategy}.jsonl"
    model = ROOT / "domains" / name / "failures.json"
    failures = (["--failures", str(model)] if args.failures else
                ["--no-effect", args.no_effect, "--event-rate", args.event_rate])
    if args.failures and not model.exists():
        return {"instance": f"{name}/{prob}", "domain": name, "seed": seed, "strategy": strategy,
                "error": f"no failure model {model}"}
    proc = subprocess.run([args.mars, "-q", "simulate", str(domain), str(problem), *agent_args,
                           "--seed", str(seed), *failures, "--strategy", strategy,
                           "--max-ticks", str(args.max_ticks), "--time-limit", str(args.time_limit),
                           "--events", str(events), *args.agent_flags], capture_output=True, text=True)
    try:
        s = json.loads(proc.stdout)
    except json.JSONDecodeError:
        return {"instance": f"{name}/{prob}", "domain": name, "seed": seed, "strategy": strategy,
                "error": f"exit {proc.returncode}: {proc.stderr.strip()[-300:]}"}
    reached = s["status"] == "goal-reached"
    replayed = None
    if reached:
        check = subprocess.run([args.mars, "-q", "validate", str(domain), str(problem), "--events",
                                str(events)], capture_output=True, text=True)
        replayed = check.returncode == 0
    events.unlink(missing_ok=True)
    rebuild_wall = sum(a.get("rebuild_s", 0) + a.get("translate_s", 0) for a in s["agents"].values())
    return {"instance": f"{name}/{prob}", "domain": name, "seed": seed, "strategy": strategy,
            "reached": reached, "replayed": replayed, "failures": s["failures"],
            "fixed_by": s["fixed_by"], "failure_list": s["failure_list"],
            "deliberation_cpu_s": s["deliberation_cpu_total_s"],
            "deliberation_s": s["deliberation_total_s"], "rebuild_s": rebuild_wall,
            "preparation_cpu_s": s.get("preparation_cpu_s", 0), "rebuild_cpu_s": s.get("rebuild_cpu_s", 0),
            "tprime_builds": sum(a.get("tprime_builds", 0) for a in s["agents"].values()),
            "executed_cost": s["executed_cost"], "plan_cost": s["plan_cost"], "ticks": s["ticks"],
            "makespan": s.get("makespan", 0), "reason": s.get("reason", "")}


def commit():
    p = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--short", "HEAD"], capture_output=True, text=True)
    dirty = subprocess.run(["git", "-C", str(ROOT), "status", "--porcelain", "--untracked-files=no"],
                           capture_output=True, text=True).stdout.strip()
    return (p.stdout.strip() or "?") + ("+changes" if dirty else "") + " " + time.strftime("%Y-%m-%d %H:%M")


def median(values):
    return statistics.median(values) if values else float("nan")


def total_cpu(rows):
    """Preparation (the first T's) + rebuild (T's and tasks of later plans) + deliberation."""
    return sum(r["preparation_cpu_s"] + r["rebuild_cpu_s"] + r["deliberation_cpu_s"] for r in rows)


def report(rows, label):
    by = {st: [r for r in rows if r["strategy"] == st and "error" not in r] for st in ("paper", "replan")}
    out = []
    for st in ("paper", "replan"):
        rs = by[st]
        if not rs:
            continue
        failures = [f for r in rs for f in r["failure_list"]]
        fixed = {}
        for f in failures:
            fixed[f["fixed_by"]] = fixed.get(f["fixed_by"], 0) + 1
        reached = [r for r in rs if r["reached"]]
        not_retry = len(failures) - fixed.get("retry", 0)
        out.append(f"  {st:6s} reached {len(reached):3d}/{len(rs):3d}  failures {len(failures):4d} ("
                   + ", ".join(f"{k} {v}" for k, v in sorted(fixed.items()))
                   + f"; t-prime of those a retry does not fix: {fixed.get('t-prime', 0)}/{not_retry}"
                   + (f" = {100 * fixed.get('t-prime', 0) / not_retry:.1f}%" if not_retry else "") + ")")
        out.append(f"         CPU s: preparation {sum(r['preparation_cpu_s'] for r in rs):7.3f}"
                   f"  rebuild {sum(r['rebuild_cpu_s'] for r in rs):7.3f}"
                   f"  deliberation {sum(r['deliberation_cpu_s'] for r in rs):7.3f}"
                   f"  total {total_cpu(rs):7.3f}  (T' builds {sum(r['tprime_builds'] for r in rs)})"
                   f"  executed cost median {median([r['executed_cost'] for r in reached]):.0f}"
                   f"  ticks/makespan median {median([r['ticks'] / r['makespan'] for r in reached if r['makespan']]):.2f}")
    paper, replan = by["paper"], by["replan"]
    if paper and replan:
        tp, tr = total_cpu(paper), total_cpu(replan)
        out.append(f"  CPU paper / replan: preparation + rebuild + deliberation {tp / tr if tr else float('nan'):.2f}"
                   " (goal <= 3, at best <= 1)")
        dp = sum(r["deliberation_cpu_s"] for r in paper)
        dr = sum(r["deliberation_cpu_s"] for r in replan)
        pairs = {(r["instance"], r["seed"]): r for r in replan if r["reached"]}
        ratios = [r["executed_cost"] / pairs[(r["instance"], r["seed"])]["executed_cost"]
                  for r in paper if r["reached"] and (r["instance"], r["seed"]) in pairs
                  and pairs[(r["instance"], r["seed"])]["executed_cost"] > 0]
        out.append(f"  deliberation CPU paper / replan: {dp / dr if dr else float('nan'):.3f} (goal <= 0.1)"
                   f"   executed cost paper / replan, median per run: {median(ratios):.3f} (goal <= 1.05)")
    return [f"{label}:"] + out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--mars", default=str(ROOT / "build" / "cli" / "mars"))
    ap.add_argument("--benchmarks", default=os.environ.get("MARS_BENCHMARKS_DIR", str(ROOT.parent / "shared" / "benchmarks")))
    ap.add_argument("--sets", default="mars,rovers,satellite,logistics00,codmap")
    ap.add_argument("--problems", default="p04,p05,p06,p07,p08,p09,p10")
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--first-seed", type=int, default=1)
    ap.add_argument("--failures", action="store_true",
                    help="the shipped failure models (domains/<set>/failures.json) instead of --no-effect/--event-rate")
    ap.add_argument("--no-effect", default="0.1")
    ap.add_argument("--event-rate", default="0.05")
    ap.add_argument("--max-ticks", type=int, default=500)
    ap.add_argument("--time-limit", type=int, default=120)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--tprime-budget", help="mars simulate --tprime-budget K (0: every seed; default: mars's)")
    ap.add_argument("--json", help="write all rows here")
    ap.add_argument("--output", default=str(ROOT / "bench" / "results" / "simulate.txt"))
    args = ap.parse_args()
    args.agent_flags = ["--tprime-budget", args.tprime_budget] if args.tprime_budget else []
    bench = Path(args.benchmarks)
    if not bench.is_dir():
        sys.exit(f"the benchmark folder {bench} is absent (set --benchmarks or MARS_BENCHMARKS_DIR)")
    todo = [(i, seed, st) for i in instances(bench, args.sets.split(","), args.problems.split(","))
            for seed in range(args.first_seed, args.first_seed + args.seeds) for st in ("paper", "replan")]
    load_start = os.getloadavg()[0]
    rows = []
    with tempfile.TemporaryDirectory() as workdir, \
            concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
        futures = [pool.submit(one_run, args, *inst, seed, st, workdir) for inst, seed, st in todo]
        for k, f in enumerate(concurrent.futures.as_completed(futures)):
            rows.append(f.result())
            if (k + 1) % 20 == 0:
                print(f"{k + 1}/{len(todo)} runs", file=sys.stderr)
    rows.sort(key=lambda r: (r["instance"], r["seed"], r["strategy"]))
    lines = [f"# python3 bench/simulate.py --sets {args.sets} --problems {args.problems} --seeds {args.seeds}"
             f" --first-seed {args.first_seed}"
             + (" --failures" if args.failures else f" --no-effect {args.no_effect} --event-rate {args.event_rate}")
             + (f" --tprime-budget {args.tprime_budget}" if args.tprime_budget else "")
             + f" at {commit()};"
             f" load average {load_start:.1f} -> {os.getloadavg()[0]:.1f}"]
    for r in rows:
        if "error" in r:
            lines.append(f"error: {r['instance']} seed {r['seed']} {r['strategy']}: {r['error']}")
    for domain in sorted({r["domain"] for r in rows}):
        lines += report([r for r in rows if r["domain"] == domain], domain)
    lines += report(rows, "total")
    bad = [r for r in rows if r.get("replayed") is False]
    lines.append(f"replayed apart from the simulator: {sum(1 for r in rows if r.get('replayed'))} runs reach the goal, "
                 f"{len(bad)} do not" + "".join(f"\n  {r['instance']} seed {r['seed']} {r['strategy']}" for r in bad))
    unreached = [r for r in rows if "error" not in r and not r["reached"]]
    for r in unreached:
        lines.append(f"not reached: {r['instance']} seed {r['seed']} {r['strategy']}: {r['reason'][:160]}")
    text = "\n".join(lines)
    print(text)
    if args.output:
        Path(args.output).write_text(text + "\n")
    if args.json:
        Path(args.json).write_text(json.dumps(rows, indent=1))


if __name__ == "__main__":
    main()
