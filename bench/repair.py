#!/usr/bin/env python3
"""Benchmarks the reactive planner against replanning.

For each problem: `mars plan` (the plan), `mars extend` (T': time, states, transitions,
ts.json size, against plan length). Then, for perturbed states (one and two variables
changed at random plan steps, seeded): `mars repair` as a command and its in-process query
time (`--time-queries`), against replanning from the same state with `mars plan` on the
task written from that state (`mars repair --write-sas`), and the cost of recovery + rest
of the plan against the replanned cost.

  python3 bench/repair.py                                   # rovers, logistics00, depot, satellite, mars
  python3 bench/repair.py --domains rovers --problems 2 --perturbations 10 --seed 7

Standard library only. One process at a time; timings mean little on a loaded machine.
"""
import argparse
import json
import os
import random
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def run(cmd, timeout=None):
    start = time.perf_counter()
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    return proc, time.perf_counter() - start


def value_to_atom(name):
    """"Atom at(r, w)" -> "(at r w)"; None for NegatedAtom / <none of those>."""
    if not name.startswith("Atom "):
        return None
    body = name[5:]
    pred, _, args = body.partition("(")
    args = [a.strip() for a in args.rstrip(")").split(",") if a.strip()]
    return "(" + " ".join([pred] + args) + ")"


def state_facts(task, state):
    """The observation a user would give for a SAS+ state of T': its fluent atoms under
    "facts"; the static atoms T' keeps as variables that are false under "false" (listing
    true static atoms would, by the observation rule, make the unlisted ones false)."""
    static = set(task.get("static_predicates", []))
    facts, false = [], []
    for var, value in enumerate(state):
        values = task["variables"][var]["values"]
        atom = value_to_atom(values[value])
        predicate = (value_to_atom(values[0]) or "( ").split()[0][1:].rstrip(")")
        if predicate in static:
            if atom is None:
                false.append(value_to_atom(values[0]))
            continue
        if atom:
            facts.append(atom)
    # Fluent atoms whose variable the translator found constant ("(available rover0)") are
    # true in every state; a user lists them like any true fluent.
    for atom in task.get("static_atoms", []):
        if atom[1:].split()[0].rstrip(")") not in static:
            facts.append(atom)
    return {"facts": facts, "false": false}


def answer_plan(answer):
    return "\n".join(answer.get("recovery", []) + answer.get("rest_of_plan", [])) + "\n"


def instances(bench_dir, domains, per_domain):
    out = []
    for name in domains:
        if name == "mars":
            problems = sorted((ROOT / "problems" / "mars").glob("p*.pddl"))
            domain = ROOT / "domains" / "mars" / "domain.pddl"
            out += [(name, p.stem, domain, p) for p in problems[:per_domain]]
            continue
        folder = bench_dir / name
        if not folder.is_dir():
            print(f"warning: {folder} not found, skipping {name}", file=sys.stderr)
            continue
        problems = sorted(folder.glob("p*.pddl"))[:per_domain]
        for p in problems:
            d = folder / f"domain-{p.stem}.pddl"
            out.append((name, p.stem, d if d.exists() else folder / "domain.pddl", p))
    return out


def perturb(rng, task, ts, changes):
    """A plan state s_i with `changes` variables changed: the first among the precondition
    variables of a_{i+1} (the paper's exogenous events), the others anywhere."""
    n = len(ts["plan"]["operators"])
    nv = ts["num_variables"]
    i = rng.randrange(n)
    sid = ts["plan_states"][i]
    state = ts["states"][sid * nv:(sid + 1) * nv]
    op = task["operators"][ts["plan"]["operators"][i]]
    pre_vars = [v for v, _ in op["pre"] if len(task["variables"][v]["values"]) > 1]
    changed = []
    candidates = pre_vars or list(range(nv))
    while len(changed) < changes:
        pool = candidates if not changed else [v for v in range(nv) if v not in changed]
        pool = [v for v in pool if v not in changed and len(task["variables"][v]["values"]) > 1]
        if not pool:
            break
        v = rng.choice(pool)
        values = [d for d in range(len(task["variables"][v]["values"])) if d != state[v]]
        state[v] = rng.choice(values)
        changed.append(v)
    return i, state, changed


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--mars", default=str(ROOT / "build" / "cli" / "mars"))
    ap.add_argument("--benchmarks", default=str(ROOT.parent / "shared" / "benchmarks"))
    ap.add_argument("--domains", default="rovers,logistics00,depot,satellite,mars")
    ap.add_argument("--problems", type=int, default=3, help="first N problems per domain")
    ap.add_argument("--perturbations", type=int, default=10, help="per plan and per kind")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--time-queries", type=int, default=20)
    ap.add_argument("--extend-args", default="", help="extra arguments for mars extend")
    ap.add_argument("--plan-time-limit", default="60s")
    ap.add_argument("--json", help="write all rows here")
    args = ap.parse_args()
    mars = args.mars
    rng = random.Random(args.seed)
    rows_extend, rows_repair = [], []
    with tempfile.TemporaryDirectory(prefix="mars-repair-bench-") as tmp:
        tmp = Path(tmp)
        for domain_name, problem_name, domain, problem in instances(
                Path(args.benchmarks), args.domains.split(","), args.problems):
            tag = f"{domain_name}/{problem_name}"
            plan_json = tmp / f"{domain_name}-{problem_name}.plan.json"
            proc, _ = run([mars, "-q", "plan", str(domain), str(problem), "-o", str(plan_json),
                           "--time-limit", args.plan_time_limit])
            if proc.returncode != 0:
                print(f"{tag}: mars plan exit {proc.returncode}, skipped", file=sys.stderr)
                continue
            ts_json = tmp / f"{domain_name}-{problem_name}.ts.json"
            proc, extend_wall = run([mars, "-q", "extend", str(plan_json), "-o", str(ts_json)]
                                    + args.extend_args.split())
            if proc.returncode != 0:
                print(f"{tag}: mars extend exit {proc.returncode}: {proc.stderr.strip()}", file=sys.stderr)
                continue
            ts = json.loads(ts_json.read_text())
            task = ts["task"]
            fig = ts["figures"]
            row = {"instance": tag, "plan_length": len(ts["plan"]["operators"]),
                   "states": fig["states"], "transitions": fig["transitions"],
                   "extend_s": fig["seconds"], "extend_wall_s": extend_wall,
                   "ts_bytes": ts_json.stat().st_size,
                   "seeds_connected": fig["seeds_connected"],
                   "seeds": fig["seeds_no_effect"] + fig["seeds_exogenous"]}
            rows_extend.append(row)
            print(f"{tag}: plan {row['plan_length']} steps, T' {row['states']} states "
                  f"{row['transitions']} transitions, {row['ts_bytes'] / 1024:.0f} KiB, "
                  f"extend {row['extend_s']:.3f}s", file=sys.stderr)
            if row["plan_length"] == 0:
                continue
            for changes in (1, 2):
                for k in range(args.perturbations):
                    step, state, changed = perturb(rng, task, ts, changes)
                    state_file = tmp / "state.json"
                    state_file.write_text(json.dumps(state_facts(task, state)))
                    observed_problem = tmp / "observed.pddl"
                    proc, repair_wall = run([mars, "-q", "repair", str(ts_json), "--state", str(state_file),
                                             "--time-queries", str(args.time_queries),
                                             "--write-problem", str(observed_problem)])
                    if proc.returncode not in (0, 12):
                        print(f"{tag}: repair exit {proc.returncode}: {proc.stderr.strip()}", file=sys.stderr)
                        continue
                    answer = json.loads(proc.stdout)
                    # Checked in the world: the answer executed on the PDDL from the state.
                    checked = valid = None
                    if answer["status"] in ("on-plan", "repaired", "repaired-online", "replanned"):
                        plan_file = tmp / "answer.plan"
                        plan_file.write_text(answer_plan(answer))
                        vproc, _ = run([mars, "-q", "validate", str(domain), str(observed_problem),
                                        str(plan_file)])
                        checked, valid = True, vproc.returncode == 0
                        if not valid:
                            print(f"{tag}: WRONG answer from step {step}: {vproc.stdout.strip()}",
                                  file=sys.stderr)
                    sas_file = tmp / "observed.sas"
                    run([mars, "-q", "repair", str(ts_json), "--state", str(state_file),
                         "--write-sas", str(sas_file)])
                    replan_proc, replan_wall = run([mars, "-q", "plan", str(sas_file), "-o",
                                                    str(tmp / "replan.json"), "--time-limit",
                                                    args.plan_time_limit])
                    replan = {}
                    if replan_proc.stdout.strip():
                        try:
                            replan = json.loads(replan_proc.stdout.strip().splitlines()[-1])
                        except json.JSONDecodeError:
                            replan = {}
                    rows_repair.append({
                        "instance": tag, "changes": changes, "step": step,
                        "checked": checked, "valid": valid,
                        "changed": [task["variables"][v]["values"][state[v]] for v in changed],
                        "reason": answer.get("reason"),
                        "status": answer["status"], "exit": proc.returncode,
                        "repair_wall_s": repair_wall,
                        "query_median_s": answer["timings"].get("query_median_s"),
                        "load_s": answer["timings"]["load_s"],
                        "total_cost": answer.get("total_cost"),
                        "replan_exit": replan_proc.returncode, "replan_wall_s": replan_wall,
                        "replan_total_s": replan.get("total_time_s"),
                        "replan_cost": replan.get("cost")})
    summarize(rows_extend, rows_repair)
    if args.json:
        Path(args.json).write_text(json.dumps({"extend": rows_extend, "repair": rows_repair}, indent=1))


def med(values):
    values = [v for v in values if v is not None]
    return statistics.median(values) if values else float("nan")


def summarize(rows_extend, rows_repair):
    print("\n== T' per plan")
    print(f"{'instance':22} {'len':>4} {'states':>8} {'trans':>8} {'KiB':>7} {'extend_s':>9} {'connected':>10}")
    for r in rows_extend:
        print(f"{r['instance']:22} {r['plan_length']:>4} {r['states']:>8} {r['transitions']:>8} "
              f"{r['ts_bytes'] / 1024:>7.0f} {r['extend_s']:>9.3f} {r['seeds_connected']:>5}/{r['seeds']}")
    print("\n== perturbed states")
    print(f"{'changes':>7} {'n':>4} {'in_ts':>6} {'online':>6} {'on-plan':>7} {'help':>5} "
          f"{'repair_ms':>9} {'query_us':>9} {'replan_ms':>9} {'cmd_x':>6} {'inproc_x':>8} {'cost_ratio':>10}")
    for changes in (1, 2):
        rows = [r for r in rows_repair if r["changes"] == changes]
        if not rows:
            continue
        count = lambda s: sum(1 for r in rows if r["status"] == s)
        cmd_ratio = [r["replan_wall_s"] / r["repair_wall_s"] for r in rows if r["replan_exit"] == 0]
        inproc = [r["replan_total_s"] / r["query_median_s"] for r in rows
                  if r["replan_exit"] == 0 and r["replan_total_s"] and r["query_median_s"]]
        cost = [r["total_cost"] / r["replan_cost"] for r in rows
                if r["total_cost"] is not None and r["replan_cost"] and r["status"] != "on-plan"]
        print(f"{changes:>7} {len(rows):>4} {count('repaired'):>6} {count('repaired-online'):>6} "
              f"{count('on-plan'):>7} {count('needs-help'):>5} "
              f"{med([r['repair_wall_s'] for r in rows]) * 1e3:>9.2f} "
              f"{med([r['query_median_s'] for r in rows]) * 1e6:>9.1f} "
              f"{med([r['replan_wall_s'] for r in rows]) * 1e3:>9.2f} "
              f"{med(cmd_ratio):>6.1f} {med(inproc):>8.0f} {med(cost):>10.2f}")
    checked = [r for r in rows_repair if r["checked"]]
    wrong = [r for r in checked if not r["valid"]]
    print(f"\nchecked at the PDDL level (mars validate from the observed state): {len(checked)} "
          f"answers of {len(rows_repair)} ({len(rows_repair) - len(checked)} without a plan: "
          f"needs-help / needs-replan); wrong: {len(wrong)}")
    print("\nrepair_ms / replan_ms: medians of wall time per command (process start included);")
    print("query_us: median in-process query (mars repair --time-queries); inproc_x: replanning's")
    print("in-process time (mars plan total_time_s on the .sas) / query; cost_ratio: median of")
    print("(recovery + rest of plan) / replanned cost, over states not on the plan.")


if __name__ == "__main__":
    main()
