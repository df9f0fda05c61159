#!/usr/bin/env python3
"""The execution loop under random failures: the paper's strategy against replanning.

For each problem and seed, `mars simulate` runs twice with the same seeded random failures
(`--no-effect P --event-rate R`): `--strategy paper` (reactive planner, other agents, then
replanning) and `--strategy replan` (replanning at every failure, the PELEA-style
baseline). Reported per strategy: success rate, failures, how they were fixed, deliberation
time per failure (median, 95th percentile), and the ratio of total deliberation time of
the paper's strategy to the baseline's (goal: at most 0.1 at equal or better success).
Deliberation per failure is the time between the monitor's discrepancy and the new actions
(the summary's deliberation_s / failures, per run).

  python3 bench/simulate.py
  python3 bench/simulate.py --domains rovers --seeds 10 --no-effect 0.1 --event-rate 0.05

Standard library only; timings mean little on a loaded machine.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
AGENTS = {"rovers": ["--agent-type", "rover"], "satellite": ["--agent-type", "satellite"],
          "logistics00": ["--agent-type", "truck,airplane"], "depot": ["--agent-type", "truck,hoist"]}


def instances(bench, domains, per_domain):
    out = []
    for name in domains:
        if name == "mars":
            for p in ["p02", "p03", "team"]:
                out.append(("mars", p, ROOT / "domains/mars/domain.pddl", ROOT / f"problems/mars/{p}.pddl",
                            ["--agent-type", "rover,lander"]))
            continue
        folder = bench / name
        if not folder.is_dir():
            print(f"warning: {folder} not found, skipping {name}", file=sys.stderr)
            continue
        for p in sorted(folder.glob("p*.pddl"))[:per_domain]:
            d = folder / f"domain-{p.stem}.pddl"
            out.append((name, p.stem, d if d.exists() else folder / "domain.pddl", p, AGENTS.get(name, [])))
    return out


def pct(values, q):
    if not values:
        return float("nan")
    values = sorted(values)
    return values[min(len(values) - 1, int(q * (len(values) - 1) + 0.5))]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--mars", default=str(ROOT / "build" / "cli" / "mars"))
    ap.add_argument("--benchmarks", default=os.environ.get("MARS_BENCHMARKS_DIR", str(ROOT.parent / "shared" / "benchmarks")))
    ap.add_argument("--domains", default="mars,rovers,satellite,logistics00")
    ap.add_argument("--problems", type=int, default=3)
    ap.add_argument("--seeds", type=int, default=5)
    ap.add_argument("--no-effect", default="0.1")
    ap.add_argument("--event-rate", default="0.05")
    ap.add_argument("--json", help="write all rows here")
    args = ap.parse_args()
    rows = []
    for name, prob, domain, problem, agent_args in instances(Path(args.benchmarks), args.domains.split(","), args.problems):
        for seed in range(1, args.seeds + 1):
            for strategy in ("paper", "replan"):
                proc = subprocess.run([args.mars, "-q", "simulate", str(domain), str(problem), *agent_args,
                                       "--seed", str(seed), "--no-effect", args.no_effect,
                                       "--event-rate", args.event_rate, "--strategy", strategy,
                                       "--max-ticks", "500", "--time-limit", "120"],
                                      capture_output=True, text=True)
                try:
                    s = json.loads(proc.stdout)
                except json.JSONDecodeError:
                    print(f"{name}/{prob} seed {seed} {strategy}: exit {proc.returncode}: {proc.stderr.strip()[:200]}", file=sys.stderr)
                    continue
                rows.append({"instance": f"{name}/{prob}", "seed": seed, "strategy": strategy,
                             "reached": s["status"] == "goal-reached", "failures": s["failures"],
                             "fixed_by": s["fixed_by"], "deliberation_s": s["deliberation_total_s"],
                             "deliberation_cpu_s": s["deliberation_cpu_total_s"],
                             "failure_list": s["failure_list"],
                             "executed_cost": s["executed_cost"], "plan_cost": s["plan_cost"]})
        print(f"{name}/{prob}: {args.seeds} seeds done", file=sys.stderr)
    print(f"# python3 bench/simulate.py --domains {args.domains} --problems {args.problems} --seeds {args.seeds} "
          f"--no-effect {args.no_effect} --event-rate {args.event_rate}; load average {os.getloadavg()[0]:.1f}")
    totals, totals_cpu = {}, {}
    for strategy in ("paper", "replan"):
        rs = [r for r in rows if r["strategy"] == strategy]
        if not rs:
            continue
        failures = [f for r in rs for f in r["failure_list"]]
        per_failure = [f["deliberation_s"] for f in failures]
        per_failure_cpu = [f["deliberation_cpu_s"] for f in failures]
        fixed, seconds = {}, {}
        for f in failures:
            fixed[f["fixed_by"]] = fixed.get(f["fixed_by"], 0) + 1
            seconds[f["fixed_by"]] = seconds.get(f["fixed_by"], 0) + f["deliberation_cpu_s"]
        totals[strategy] = sum(per_failure)
        totals_cpu[strategy] = sum(per_failure_cpu)
        print(f"{strategy:7s} runs {len(rs):4d}  reached {sum(r['reached'] for r in rs):4d} "
              f"({100 * sum(r['reached'] for r in rs) / len(rs):.0f}%)  failures {len(failures):5d}  "
              f"deliberation per failure: median {1e3 * statistics.median(per_failure) if per_failure else float('nan'):.2f} ms, "
              f"p95 {1e3 * pct(per_failure, 0.95):.2f} ms (CPU median {1e3 * statistics.median(per_failure_cpu) if per_failure_cpu else float('nan'):.2f} ms)")
        print(f"        fixed by (count, CPU ms in all): " +
              ", ".join(f"{k} {v} {1e3 * seconds[k]:.1f}" for k, v in sorted(fixed.items())))
    if totals.get("replan"):
        print(f"total deliberation, paper / replan: wall {totals['paper'] / totals['replan']:.3f}, "
              f"CPU {totals_cpu['paper'] / totals_cpu['replan']:.3f} (goal <= 0.1)")
    if args.json:
        Path(args.json).write_text(json.dumps(rows, indent=1))


if __name__ == "__main__":
    main()
