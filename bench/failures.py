#!/usr/bin/env python3
"""Failure models (docs/failure-models.md): T' seeded from them, and the simulated world.

For each modelled domain (mars: the paper's problem with rover A alone, and the team; rovers, logistics00,
satellite: the first --problems problems, one agent) it reports:

1. T' of the problem's plan (`mars plan`, then `mars extend` per agent): states and build
   time with the model's seeding (--failures) against today's seeding; the probability mass
   of the model's failures T' claims to answer by lookup (figures.failures.coverage); and,
   for the same failures (the model T''s seeds, weighted by probability), the share that
   today's T' answers by lookup (`mars repair --stream` on it). Also, T' alone, for the
   larger problems of --large (default p05,p10).
2. `mars simulate --failures MODEL` for --seeds seeds, --strategy paper and replan: the share
   of failures answered from T' without search (fixed by t-prime; goal at least 95%)
   against the mass T' claims, and the runs reaching the goal per strategy.
3. Every world of every run checked outside the simulator: its events log replayed with a
   fresh world against the task's mutex groups (build/tests/replay_check).

  python3 bench/failures.py
  python3 bench/failures.py --domains mars,logistics00 --problems 2 --seeds 10

Standard library only; timings mean little on a loaded machine (the header says the load).
"""
import argparse
import concurrent.futures
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from ts_meta import read_meta  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
MARS_TEAM = ["rover-a", "rover-b", "lander-l"]


def instances(bench, domains, per_domain):
    out = []
    for name in domains:
        model = ROOT / "domains" / name / "failures.json"
        if name == "mars":
            domain = ROOT / "domains/mars/domain.pddl"
            out.append(("mars/paper", domain, ROOT / "problems/mars/paper.pddl", model, ["rover-a"]))
            out.append(("mars/team", domain, ROOT / "problems/mars/team.pddl", model, MARS_TEAM))
            continue
        folder = bench / name
        if not folder.is_dir():
            print(f"warning: {folder} not found, skipping {name}", file=sys.stderr)
            continue
        for p in sorted(folder.glob("p*.pddl"))[:per_domain]:
            d = folder / f"domain-{p.stem}.pddl"
            out.append((f"{name}/{p.stem}", d if d.exists() else folder / "domain.pddl", p, model, []))
    return out


def run(args, **kw):
    return subprocess.run([str(a) for a in args], capture_output=True, text=True, **kw)


def facts_of(task, values):
    """The observed state of a T' state: the true atoms of its variables and the static atoms
    the task compiled away (those T' holds as variables by their value)."""
    held = set()
    for var, value in zip(task["variables"], values):
        name = var["values"][value]
        if name.startswith("Atom "):
            pred, _, rest = name[5:].partition("(")
            args = [a.strip() for a in rest.rstrip(")").split(",") if a.strip()]
            held.add("(" + " ".join([pred] + args) + ")")
    statics = [a for a in task.get("static_atoms", [])]
    var_atoms = set()
    for var in task["variables"]:
        if len(var["values"]) == 2 and var["values"][0].startswith("Atom "):
            pred, _, rest = var["values"][0][5:].partition("(")
            args = [a.strip() for a in rest.rstrip(")").split(",") if a.strip()]
            var_atoms.add("(" + " ".join([pred] + args) + ")")
    return sorted(held | {a for a in statics if a not in var_atoms})


def tprime(mars, plan, model, agent, folder, tag):
    """Both T' of one plan (or one agent's): today's and the model's."""
    extra = ["--agent", agent] if agent else []
    out = {}
    for kind, flags in (("today", []), ("model", ["--failures", model])):
        path = folder / f"{tag}-{kind}.json"
        p = run([mars, "-q", "extend", plan, *extra, *flags, "-o", path])
        if p.returncode != 0:
            raise RuntimeError(f"extend {kind}: exit {p.returncode}: {p.stderr.strip()[:300]}")
        meta = json.loads(path.read_text())
        out[kind] = {"path": path, "states": meta["figures"]["states"],
                     "seconds": meta["figures"]["seconds"], "meta": meta}
    # The model's failures (its seeds, by probability) looked up in today's T'.
    ts = out["model"]["meta"]
    n = ts["num_variables"]
    seeds = [(k, p) for k, (e, p) in enumerate(zip(ts["seed_event"], ts["seed_ppt"])) if e >= 0 and p > 0]
    lines = []
    for k, _ in seeds:
        lines.append(json.dumps({"facts": facts_of(ts["task"], ts["states"][k * n:(k + 1) * n])}))
    answered, total = 0.0, 0.0
    if lines:
        p = run([mars, "-q", "repair", out["today"]["path"], "--stream", "--online-budget", "0"],
                input="\n".join(lines) + "\n")
        answers = [json.loads(line) for line in p.stdout.splitlines() if line.strip()]
        for (k, ppt), a in zip(seeds, answers):
            total += ppt
            if a.get("status") in ("repaired", "on-plan") and a["search"]["expanded"] == 0:
                answered += ppt
    f = ts["figures"]["failures"]
    return {"today_states": out["today"]["states"], "today_s": out["today"]["seconds"],
            "model_states": out["model"]["states"], "model_s": out["model"]["seconds"],
            "mass": f["mass"], "covered": f["covered"], "no_effect": f["no_effect_mass"],
            "seed_mass": total * 1e-12, "today_answers": answered * 1e-12}


def sim_large(args, tmp):
    """--sim-large: the same model's worlds answered by T' seeded from the model and today's."""
    jobs = []
    for name in (args.sim_domains or args.domains).split(","):
        folder = Path(args.benchmarks) / name
        for stem in [p for p in args.sim_large.split(",") if p] if name != "mars" else []:
            problem = folder / f"{stem}.pddl"
            if not problem.exists():
                continue
            d = folder / f"domain-{stem}.pddl"
            domain = d if d.exists() else folder / "domain.pddl"
            for seed in range(1, args.sim_seeds + 1):
                for seeding in ("model", "today"):
                    jobs.append((f"{name}/{stem}", domain, problem, ROOT / "domains" / name / "failures.json",
                                 seed, seeding))

    def one(job):
        name, domain, problem, model, seed, seeding = job
        events = Path(tmp) / f"{name.replace('/', '-')}-{seed}-{seeding}.jsonl"
        extra = ["--failures-world-only"] if seeding == "today" else []
        p = run([args.mars, "-q", "simulate", domain, problem, "--failures", model, *extra, "--seed", seed,
                 "--max-ticks", args.max_ticks, "--time-limit", "120", "--events", events])
        try:
            s = json.loads(p.stdout)
        except json.JSONDecodeError:
            print(f"{name} seed {seed} {seeding}: exit {p.returncode}: {p.stderr.strip()[:200]}", file=sys.stderr)
            events.unlink(missing_ok=True)
            return None
        r = run([args.replay, domain, problem, events])
        replay = json.loads(r.stdout) if r.stdout.strip() else {"violations": ["replay failed: " + r.stderr[:200]]}
        events.unlink(missing_ok=True)
        row = {"instance": name, "seed": seed, "seeding": seeding, "reached": s["status"] == "goal-reached",
               "failures": s["failures"], "fixed_by": s["fixed_by"], "worlds": replay.get("worlds", 0),
               "model_events": replay.get("model_events", 0), "violations": replay["violations"],
               "replay_goal": replay.get("goal"), "deliberation_s": s["deliberation_total_s"]}
        print("row " + json.dumps(row), file=sys.stderr, flush=True)  # a long bench stopped early keeps its rows
        return row

    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        rows = [r for r in pool.map(one, jobs) if r]
    return rows


def print_sim_large(rows):
    print("## simulate --failures on the larger problems: failures answered from T' without search "
          "(t-prime), T' seeded from the model against today's seeding (--failures-world-only), same seeds")
    names = list(dict.fromkeys(r["instance"] for r in rows))
    totals = {"model": [0, 0, 0, 0], "today": [0, 0, 0, 0]}  # failures, t-prime, reached, runs
    for name in names:
        parts = []
        for seeding in ("model", "today"):
            rs = [r for r in rows if r["instance"] == name and r["seeding"] == seeding]
            f = sum(r["failures"] for r in rs)
            t = sum(r["fixed_by"].get("t-prime", 0) for r in rs)
            g = sum(r["reached"] for r in rs)
            for k, v in enumerate((f, t, g, len(rs))):
                totals[seeding][k] += v
            share = 100 * t / f if f else float("nan")
            parts.append(f"{seeding}: {t:3d}/{f:3d} ({share:5.1f}%) goal {g}/{len(rs)}")
        print(f"{name:18s} " + "   ".join(parts))
    for seeding, (f, t, g, n) in totals.items():
        share = 100 * t / f if f else float("nan")
        print(f"all, T' from {seeding:5s}: {f} failures, {t} answered from T' without search: {share:.1f}%; "
              f"goal reached in {g}/{n} runs")
    worlds = sum(r["worlds"] for r in rows)
    broken = [v for r in rows for v in r["violations"]]
    print(f"mutex groups: {worlds} worlds of {len(rows)} runs replayed from their events logs, {len(broken)} break one")
    for v in broken[:10]:
        print("  " + v)
    return broken


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--mars", default=str(ROOT / "build" / "cli" / "mars"))
    ap.add_argument("--replay", default=str(ROOT / "build" / "tests" / "replay_check"))
    ap.add_argument("--benchmarks", default=os.environ.get("MARS_BENCHMARKS_DIR", str(ROOT.parent / "shared" / "benchmarks")))
    ap.add_argument("--domains", default="mars,rovers,logistics00,satellite")
    ap.add_argument("--problems", type=int, default=3)
    ap.add_argument("--seeds", type=int, default=40)
    ap.add_argument("--max-ticks", type=int, default=300)
    ap.add_argument("--large", default="p05,p10", help="benchmark problems for the T' comparison only")
    ap.add_argument("--sim-large", default="",
                    help="benchmark problems (p05,p06,...) simulated with --failures for --sim-seeds seeds, "
                         "the agents' T' seeded from the model and today's (--failures-world-only)")
    ap.add_argument("--sim-seeds", type=int, default=20)
    ap.add_argument("--sim-domains", default="", help="domains for --sim-large (default --domains)")
    ap.add_argument("--jobs", type=int, default=1, help="simulate runs at once for --sim-large")
    ap.add_argument("--json", help="write all rows here")
    args = ap.parse_args()
    load = os.getloadavg()[0]
    rows, tps, large = [], {}, {}
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        for name, domain, problem, model, team in instances(Path(args.benchmarks), args.domains.split(","), args.problems):
            tag = name.replace("/", "-")
            plan = folder / f"{tag}.json"
            agents = ["--agents", ",".join(team)] if team else []
            team_dir = ["--team-dir", folder / tag] if team else []
            p = run([args.mars, "-q", "plan", domain, problem, *agents, *team_dir, "-o", plan])
            if p.returncode != 0:
                print(f"{name}: plan: exit {p.returncode}: {p.stderr.strip()[:200]}", file=sys.stderr)
                continue
            parts = [tprime(args.mars, folder / tag / f"{a}.json", model, None, folder, f"{tag}-{a}")
                     for a in team] if team else [tprime(args.mars, plan, model, None, folder, tag)]
            tps[name] = {k: sum(part[k] for part in parts) for k in parts[0]}
            for seed in range(1, args.seeds + 1):
                for strategy in ("paper", "replan"):
                    events = folder / f"{tag}-{seed}-{strategy}.jsonl"
                    p = run([args.mars, "-q", "simulate", domain, problem, *agents, "--failures", model,
                             "--seed", seed, "--strategy", strategy, "--max-ticks", args.max_ticks,
                             "--time-limit", "120", "--events", events])
                    try:
                        s = json.loads(p.stdout)
                    except json.JSONDecodeError:
                        print(f"{name} seed {seed} {strategy}: exit {p.returncode}: {p.stderr.strip()[:200]}", file=sys.stderr)
                        continue
                    r = run([args.replay, domain, problem, events])
                    replay = json.loads(r.stdout) if r.stdout.strip() else {"violations": ["replay failed: " + r.stderr[:200]]}
                    rows.append({"instance": name, "seed": seed, "strategy": strategy,
                                 "reached": s["status"] == "goal-reached", "failures": s["failures"],
                                 "fixed_by": s["fixed_by"], "worlds": replay.get("worlds", 0),
                                 "model_events": replay.get("model_events", 0),
                                 "violations": replay["violations"], "replay_goal": replay.get("goal"),
                                 "deliberation_s": s["deliberation_total_s"]})
                    events.unlink(missing_ok=True)
            print(f"{name}: {args.seeds} seeds done", file=sys.stderr)
        for name in args.domains.split(","):
            folder = Path(args.benchmarks) / name
            for stem in [p for p in args.large.split(",") if p] if name != "mars" else []:
                problem = folder / f"{stem}.pddl"
                if not problem.exists():
                    continue
                d = folder / f"domain-{stem}.pddl"
                domain = d if d.exists() else folder / "domain.pddl"
                tag = f"{name}-{stem}"
                plan = Path(tmp) / f"{tag}.json"
                p = run([args.mars, "-q", "plan", domain, problem, "--time-limit", "120", "-o", plan])
                if p.returncode != 0:
                    print(f"{name}/{stem}: plan: exit {p.returncode}", file=sys.stderr)
                    continue
                large[f"{name}/{stem}"] = tprime(args.mars, plan, ROOT / "domains" / name / "failures.json",
                                                  None, Path(tmp), tag)
                print(f"{name}/{stem}: T' done", file=sys.stderr)
        simulated = sim_large(args, tmp) if args.sim_large else []
    print(f"# python3 bench/failures.py --domains {args.domains} --problems {args.problems} "
          f"--seeds {args.seeds} --max-ticks {args.max_ticks} --large {args.large} --sim-large {args.sim_large} "
          f"--sim-seeds {args.sim_seeds}; load average {load:.1f} at start, "
          f"{os.getloadavg()[0]:.1f} at end (2 cores shared)")
    print("## T' per instance: states and build seconds, today's seeding -> the model's; the model's "
          "failure mass per tick and the share T' claims; the model's event failures today's T' "
          "answers by lookup")
    for name, t in tps.items():
        claimed = t["covered"] / t["mass"] if t["mass"] else float("nan")
        events_mass = t["seed_mass"]
        today = t["today_answers"] / events_mass if events_mass else float("nan")
        print(f"{name:18s} states {t['today_states']:7d} -> {t['model_states']:7d}  seconds "
              f"{t['today_s']:7.3f} -> {t['model_s']:7.3f}  mass {t['mass']:.4f} claimed {100 * claimed:5.1f}%  "
              f"seeded events: today's T' answers {100 * today:5.1f}%")
    for name, t in large.items():
        claimed = t["covered"] / t["mass"] if t["mass"] else float("nan")
        today = t["today_answers"] / t["seed_mass"] if t["seed_mass"] else float("nan")
        print(f"{name:18s} states {t['today_states']:7d} -> {t['model_states']:7d}  seconds "
              f"{t['today_s']:7.3f} -> {t['model_s']:7.3f}  mass {t['mass']:.4f} claimed {100 * claimed:5.1f}%  "
              f"seeded events: today's T' answers {100 * today:5.1f}%  (T' only)")
    print("## simulate --failures: per instance, paper strategy: failures, answered from T' "
          "(t-prime), the share, the share T' claims; runs reaching the goal per strategy")
    names = sorted({r["instance"] for r in rows}, key=list(tps).index)
    all_failures = all_tprime = 0
    for name in names:
        rs = [r for r in rows if r["instance"] == name and r["strategy"] == "paper"]
        failures = sum(r["failures"] for r in rs)
        by_tprime = sum(r["fixed_by"].get("t-prime", 0) for r in rs)
        all_failures += failures
        all_tprime += by_tprime
        t = tps[name]
        claimed = t["covered"] / t["mass"] if t["mass"] else float("nan")
        reached = {st: sum(r["reached"] for r in rows if r["instance"] == name and r["strategy"] == st)
                   for st in ("paper", "replan")}
        runs = {st: sum(1 for r in rows if r["instance"] == name and r["strategy"] == st) for st in ("paper", "replan")}
        fixed = {}
        for r in rs:
            for k, v in r["fixed_by"].items():
                fixed[k] = fixed.get(k, 0) + v
        share = 100 * by_tprime / failures if failures else float("nan")
        print(f"{name:18s} failures {failures:4d}  t-prime {by_tprime:4d} ({share:5.1f}%)  claimed "
              f"{100 * claimed:5.1f}%  reached paper {reached['paper']}/{runs['paper']}, replan "
              f"{reached['replan']}/{runs['replan']}  fixed by: "
              + ", ".join(f"{k} {v}" for k, v in sorted(fixed.items()) if v))
    share = 100 * all_tprime / all_failures if all_failures else float("nan")
    print(f"all: {all_failures} failures, {all_tprime} answered from T' without search: {share:.1f}% (goal >= 95%)")
    worlds = sum(r["worlds"] for r in rows)
    broken = [v for r in rows for v in r["violations"]]
    mismatched = sum(1 for r in rows if r["replay_goal"] is not None and r["replay_goal"] != r["reached"])
    print(f"mutex groups: {worlds} worlds of {len(rows)} runs replayed from their events logs, "
          f"{len(broken)} break one; the replay's goal disagrees with the run's in {mismatched} runs")
    for v in broken[:10]:
        print("  " + v)
    broken += print_sim_large(simulated) if simulated else []
    if args.json:
        Path(args.json).write_text(json.dumps({"tprime": tps, "large": large, "runs": rows,
                                               "sim_large": simulated}, indent=1))
    return 0 if not broken else 1


if __name__ == "__main__":
    sys.exit(main())
