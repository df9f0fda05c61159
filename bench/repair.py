#!/usr/bin/env python3
"""Repair against replanning, with every answer checked in the world.

For each problem: `mars plan` (the plan), `mars extend -o ts.mars` (T', binary). Then, for
seeded perturbed states (one and two variables changed at random plan steps, the first on
a precondition of the next action: the paper's exogenous events):
  - `mars repair ts.mars --state s.json` as a command (wall time, process start included),
    and its answer executed on the PDDL with `mars validate` from the observed state
    (`--write-problem`): checked and wrong counts;
  - replanning from the same state: `mars plan` on the task written from it (`--write-sas`);
  - the same states through one `mars repair --stream` process (per-state latency).
With --kernel-events, T' is extended again with `--events kernel` and the share of
one-variable perturbations answered from T' (no online search) is given for both.
With --load-sweep, T's of 10^3 .. 10^6 states (`--keep-unrecoverable --max-states N`) are
loaded by `mars repair` in both forms: load time against size.
With --cpu-survey (instead of the above), the T' of every shared benchmark plan: the
whole-process CPU (user + sys of the child) of `mars repair ts.mars --state s.json` from a
plan state, from a state with one precondition variable of the next action changed (the
paper's exogenous events, seeded in T') and with two variables changed (mostly outside T':
the online search), against `mars --version`, the four run in turn in each round so that the
machine's load falls on all alike; medians per T', their ratios, the median over the T's,
the largest T', and the log-log slope of load time against file size; then each T' through
one `--stream` process (per-request time). `--work DIR` keeps plans and T's for the next run.

  python3 bench/repair.py                                   # rovers, logistics00, depot, satellite, mars
  python3 bench/repair.py --domains rovers --problems 2 --perturbations 10 --seed 7
  python3 bench/repair.py --kernel-events --load-sweep
  python3 bench/repair.py --cpu-survey --work /tmp/mars-survey        # every benchmark plan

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

sys.path.insert(0, str(Path(__file__).resolve().parent))
from ts_meta import read_meta  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent


def run(cmd, stdin=None, timeout=None):
    start = time.perf_counter()
    proc = subprocess.run(cmd, capture_output=True, text=True, input=stdin, timeout=timeout)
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


def plan_states(ts_json):
    """The plan's states s_0 .. s_n, from a ts.json dict."""
    nv = ts_json["num_variables"]
    return [ts_json["states"][sid * nv:(sid + 1) * nv] for sid in ts_json["plan_states"]]


def perturb(rng, task, plan_ops, states, changes):
    """A plan state s_i with `changes` variables changed: the first among the precondition
    variables of a_{i+1} (the paper's exogenous events), the others anywhere."""
    n = len(plan_ops)
    nv = len(task["variables"])
    i = rng.randrange(n)
    state = list(states[i])
    op = task["operators"][plan_ops[i]]
    pre_vars = [v for v, _ in op["pre"] if len(task["variables"][v]["values"]) > 1]
    changed = []
    candidates = pre_vars or list(range(nv))
    while len(changed) < changes:
        pool = candidates if not changed else [v for v in range(nv) if v not in changed]
        pool = [v for v in pool if v not in changed and len(task["variables"][v]["values"]) > 1]
        if not pool:
            break
        v = rng.choice(pool)
        state[v] = rng.choice([d for d in range(len(task["variables"][v]["values"])) if d != state[v]])
        changed.append(v)
    return i, state, changed


def cpu_of(cmd, stdin=None):
    """User + sys CPU seconds of the child running `cmd` (its output discarded), and its
    exit code."""
    proc = subprocess.Popen(cmd, stdin=subprocess.PIPE if stdin else subprocess.DEVNULL,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    if stdin:
        proc.stdin.write(stdin.encode())
        proc.stdin.close()
    _, status, usage = os.wait4(proc.pid, 0)
    return usage.ru_utime + usage.ru_stime, os.waitstatus_to_exitcode(status)


def loglog_slope(points):
    import math
    points = [(math.log(x), math.log(y)) for x, y in points if x > 0 and y > 0]
    if len(points) < 3:
        return float("nan")
    mx = statistics.mean(p[0] for p in points)
    my = statistics.mean(p[1] for p in points)
    sxx = sum((p[0] - mx) ** 2 for p in points)
    return sum((p[0] - mx) * (p[1] - my) for p in points) / sxx if sxx else float("nan")


def median_wall(cmd, runs=15):
    return statistics.median(run(cmd)[1] for _ in range(runs))


def stream(mars, ts_file, lines, repeats):
    """Answers of one `--stream` process over `lines` (repeated); per-line query times."""
    text = "".join(json.dumps(line) + "\n" for line in lines) * repeats
    proc, wall = run([mars, "-q", "repair", str(ts_file), "--stream"], stdin=text)
    answers = [json.loads(l) for l in proc.stdout.splitlines() if l.strip()]
    return answers, wall


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--mars", default=str(ROOT / "build" / "cli" / "mars"))
    ap.add_argument("--benchmarks", default=os.environ.get("MARS_BENCHMARKS_DIR", str(ROOT.parent / "shared" / "benchmarks")))
    ap.add_argument("--domains", default="rovers,logistics00,depot,satellite,mars")
    ap.add_argument("--problems", type=int, default=3, help="first N problems per domain")
    ap.add_argument("--perturbations", type=int, default=10, help="per plan and per kind")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--stream-repeats", type=int, default=20)
    ap.add_argument("--extend-args", default="", help="extra arguments for mars extend")
    ap.add_argument("--plan-time-limit", default="60s")
    ap.add_argument("--kernel-events", action="store_true", help="also extend with --events kernel")
    ap.add_argument("--load-sweep", action="store_true", help="load time of T's of 10^3 .. 10^6 states")
    ap.add_argument("--json", help="write all rows here")
    ap.add_argument("--cpu-survey", action="store_true",
                    help="whole-process CPU of repair against --version on every benchmark T'")
    ap.add_argument("--rounds", type=int, default=15, help="--cpu-survey: runs of each command")
    ap.add_argument("--extend-time-limit", default="60s", help="--cpu-survey: per T'")
    ap.add_argument("--work", help="--cpu-survey: keep plans and T's here (reused when present)")
    ap.add_argument("--survey-domains", default="", help="--cpu-survey: comma-separated; default all")
    ap.add_argument("--survey-problems", default="", help="--cpu-survey: these problems (p05,p06,..); default all")
    args = ap.parse_args()
    if args.cpu_survey:
        cpu_survey(args)
        return
    mars = args.mars
    rng = random.Random(args.seed)
    rows_extend, rows_repair, rows_stream, rows_load = [], [], [], []
    version_s = median_wall([mars, "--version"], 30)
    load_start = os.getloadavg()[0]
    with tempfile.TemporaryDirectory(prefix="mars-repair-bench-") as tmp:
        tmp = Path(tmp)
        for domain_name, problem_name, domain, problem in instances(
                Path(args.benchmarks), args.domains.split(","), args.problems):
            tag = f"{domain_name}/{problem_name}"
            plan_json = tmp / "plan.json"
            proc, _ = run([mars, "-q", "plan", str(domain), str(problem), "-o", str(plan_json),
                           "--time-limit", args.plan_time_limit])
            if proc.returncode != 0:
                print(f"{tag}: mars plan exit {proc.returncode}, skipped", file=sys.stderr)
                continue
            ts_file = tmp / "ts.mars"
            proc, extend_wall = run([mars, "-q", "extend", str(plan_json), "-o", str(ts_file)]
                                    + args.extend_args.split())
            if proc.returncode != 0:
                print(f"{tag}: mars extend exit {proc.returncode}: {proc.stderr.strip()}", file=sys.stderr)
                continue
            ts_json_file = tmp / "ts.json"
            run([mars, "-q", "extend", str(plan_json), "-o", str(ts_json_file), "--seed-budget", "0",
                 "--no-first-situation"] + args.extend_args.split())
            ts_json = json.loads(ts_json_file.read_text())  # the same task and plan states
            meta = read_meta(ts_file)
            task, fig = ts_json["task"], meta["figures"]
            plan_ops = meta["plan"]["operators"]
            states = plan_states(ts_json)
            rows_extend.append({"instance": tag, "plan_length": len(plan_ops), "states": fig["states"],
                                "transitions": fig["transitions"], "extend_wall_s": extend_wall,
                                "ts_bytes": ts_file.stat().st_size,
                                "seeds": fig["seeds_no_effect"] + fig["seeds_exogenous"],
                                "seeds_connected": fig["seeds_connected"], "seeds_cut": fig["seeds_budget_hit"]})
            print(f"{tag}: plan {len(plan_ops)} steps, T' {fig['states']} states, "
                  f"{ts_file.stat().st_size / 1024:.0f} KiB, extend {extend_wall:.2f}s", file=sys.stderr)
            if not plan_ops:
                continue
            lines = []
            for changes in (1, 2):
                for _ in range(args.perturbations):
                    step, state, changed = perturb(rng, task, plan_ops, states, changes)
                    observation = state_facts(task, state)
                    lines.append(observation)
                    state_file = tmp / "state.json"
                    state_file.write_text(json.dumps(observation))
                    observed = tmp / "observed.pddl"
                    proc, repair_wall = run([mars, "-q", "repair", str(ts_file), "--state", str(state_file),
                                             "--write-problem", str(observed)])
                    if proc.returncode not in (0, 12):
                        print(f"{tag}: repair exit {proc.returncode}: {proc.stderr.strip()}", file=sys.stderr)
                        continue
                    answer = json.loads(proc.stdout)
                    checked = valid = None
                    if answer["status"] in ("on-plan", "repaired", "repaired-online", "replanned"):
                        (tmp / "answer.plan").write_text(answer_plan(answer))
                        vproc, _ = run([mars, "-q", "validate", str(domain), str(observed), str(tmp / "answer.plan")])
                        checked, valid = True, vproc.returncode == 0
                        if not valid:
                            print(f"{tag}: WRONG answer from step {step}: {vproc.stdout.strip()}", file=sys.stderr)
                    sas_file = tmp / "observed.sas"
                    run([mars, "-q", "repair", str(ts_file), "--state", str(state_file), "--write-sas", str(sas_file)])
                    replan_proc, replan_wall = run([mars, "-q", "plan", str(sas_file), "-o", str(tmp / "replan.json"),
                                                    "--time-limit", args.plan_time_limit])
                    replan = {}
                    if replan_proc.stdout.strip():
                        try:
                            replan = json.loads(replan_proc.stdout.strip().splitlines()[-1])
                        except json.JSONDecodeError:
                            replan = {}
                    rows_repair.append({
                        "instance": tag, "changes": changes, "step": step,
                        "changed": [task["variables"][v]["values"][state[v]] for v in changed],
                        "status": answer["status"], "exit": proc.returncode, "reason": answer.get("reason"),
                        "checked": checked, "valid": valid, "repair_wall_s": repair_wall,
                        "load_s": answer["timings"]["load_s"], "total_cost": answer.get("total_cost"),
                        "replan_exit": replan_proc.returncode, "replan_wall_s": replan_wall,
                        "replan_total_s": replan.get("total_time_s"), "replan_cost": replan.get("cost")})
            answers, wall = stream(mars, ts_file, lines, args.stream_repeats)
            row = {"instance": tag, "events": "preconditions", "lines": len(answers), "wall_s": wall,
                   "query_s": [a["timings"]["query_s"] for a in answers if "timings" in a],
                   "statuses": [a["status"] for a in answers[:len(lines)]],
                   "changes": [1] * args.perturbations + [2] * args.perturbations}
            rows_stream.append(row)
            if args.kernel_events:
                ts_k = tmp / "ts-kernel.mars"
                run([mars, "-q", "extend", str(plan_json), "-o", str(ts_k), "--events", "kernel"]
                    + args.extend_args.split())
                answers, wall = stream(mars, ts_k, lines, 1)
                rows_stream.append({"instance": tag, "events": "kernel", "lines": len(answers), "wall_s": wall,
                                    "query_s": [a["timings"]["query_s"] for a in answers if "timings" in a],
                                    "statuses": [a["status"] for a in answers],
                                    "changes": [1] * args.perturbations + [2] * args.perturbations})
        if args.load_sweep:
            rows_load = load_sweep(mars, Path(args.benchmarks), tmp)
    summarize(rows_extend, rows_repair, rows_stream, rows_load, version_s, load_start)
    if args.json:
        Path(args.json).write_text(json.dumps({"extend": rows_extend, "repair": rows_repair,
                                               "stream": rows_stream, "load": rows_load,
                                               "version_s": version_s}, indent=1))


def load_sweep(mars, bench, tmp):
    """T's of 10^3 .. 10^6 states from logistics00 p10 (every state the searches meet kept):
    `mars repair` load time for the binary T' and for ts.json."""
    domain, problem = bench / "logistics00" / "domain.pddl", bench / "logistics00" / "p10.pddl"
    plan = tmp / "sweep-plan.json"
    run([mars, "-q", "plan", str(domain), str(problem), "-o", str(plan)])
    state = tmp / "sweep-state.pddl"
    state.write_text(problem.read_text())
    rows = []
    for size in (1000, 10000, 100000, 1000000):
        for fmt in ("mars", "json"):
            if fmt == "json" and size > 100000:
                continue  # minutes to write and read; the point is made at 10^5
            ts = tmp / f"sweep.{fmt}"
            run([mars, "-q", "extend", str(plan), "-o", str(ts), "--keep-unrecoverable",
                 "--max-states", str(size), "--seed-budget", "1000000"])
            loads = []
            for _ in range(5):
                proc, wall = run([mars, "-q", "repair", str(ts), "--state-pddl", str(state)])
                if proc.returncode in (0, 12):
                    loads.append((json.loads(proc.stdout)["timings"]["load_s"], wall))
            meta = read_meta(ts) if fmt == "mars" else None
            states = meta["figures"]["states"] if meta else size
            rows.append({"format": fmt, "states": states, "file_bytes": ts.stat().st_size,
                         "load_s": statistics.median(l for l, _ in loads),
                         "command_s": statistics.median(w for _, w in loads)})
            if fmt == "mars":
                rows[-1].update(inside_outside(mars, ts, state, tmp))
            print(f"load sweep: {fmt} {states} states, {ts.stat().st_size / 1e6:.1f} MB, "
                  f"load {rows[-1]['load_s'] * 1e3:.1f} ms"
                  + (f"; query in T' {rows[-1]['inside_query_s'] * 1e6:.0f} us, outside "
                     f"({rows[-1]['outside_kind']}) {rows[-1]['outside_query_s'] * 1e6:.0f} us"
                     if "outside_query_s" in rows[-1] else ""), file=sys.stderr)
    return rows


# Packages moved from the initial state of logistics00 p10 (pos1 and pos2 are in two cities):
# the first variant T' does not hold is the query outside T'.
OUTSIDE_MOVES = ([("obj11", "pos1", "pos2"), ("obj21", "pos2", "pos1")],
                 [("obj11", "pos1", "pos2"), ("obj21", "pos2", "pos1"), ("obj31", "pos3", "pos1")],
                 [("obj11", "pos1", "pos3"), ("obj22", "pos2", "pos3"), ("obj33", "pos3", "pos1"),
                  ("obj41", "pos4", "pos2")])


def inside_outside(mars, ts, state, tmp):
    """`timings.query_s` (median of 5) of a query on T''s plan state s_0 and on a state T'
    does not hold (two or more packages moved): the adapted lookup and the nearest-state
    questions are probes, so the two should cost alike however many states T' holds."""
    def query_s(pddl, *extra):
        out = []
        for _ in range(5):
            proc, _ = run([mars, "-q", "repair", str(ts), "--state-pddl", str(pddl), *extra])
            if proc.returncode not in (0, 12):
                return None, None
            answer = json.loads(proc.stdout)
            out.append(answer["timings"]["query_s"])
        return statistics.median(out), answer
    inside, _ = query_s(state)
    for moves in OUTSIDE_MOVES:
        text = state.read_text()
        for obj, old, new in moves:
            text = text.replace(f"(at {obj} {old})", f"(at {obj} {new})")
        outside = tmp / "sweep-outside.pddl"
        outside.write_text(text)
        # --online-budget 0: the lookups alone (seeds by step and variable, recoveries by
        # kernel, the nearest plan state); an online search after them costs what it costs.
        seconds, answer = query_s(outside, "--online-budget", "0")
        if seconds is not None and not answer["located"]["in_ts"]:
            return {"inside_query_s": inside, "outside_query_s": seconds,
                    "outside_kind": answer["located"].get("kind", "?"), "outside_status": answer["status"],
                    "outside_expanded": answer.get("search", {}).get("expanded", 0)}
    return {"inside_query_s": inside}


def survey_instances(bench):
    out = []
    for folder in sorted(p for p in bench.iterdir() if p.is_dir()):
        for problem in sorted(folder.glob("p*.pddl")):
            d = folder / f"domain-{problem.stem}.pddl"
            out.append((folder.name, problem.stem, d if d.exists() else folder / "domain.pddl", problem))
    return out


def cpu_survey(args):
    """The T' of every benchmark plan: `mars repair` as a command against `mars --version`,
    in whole-process CPU, and `mars repair --stream` per request."""
    mars, rng = args.mars, random.Random(args.seed)
    load_start = os.getloadavg()[0]
    rows = []
    work_dir = Path(args.work) if args.work else Path(tempfile.mkdtemp(prefix="mars-cpu-survey-"))
    work_dir.mkdir(parents=True, exist_ok=True)
    wanted = set(filter(None, args.survey_domains.split(",")))
    for domain_name, problem_name, domain, problem in survey_instances(Path(args.benchmarks)):
        if wanted and domain_name not in wanted:
            continue
        if args.survey_problems and problem_name not in args.survey_problems.split(","):
            continue
        tag = f"{domain_name}/{problem_name}"
        base = work_dir / f"{domain_name}-{problem_name}"
        plan_json, ts_file, ts_json_file = (Path(f"{base}.plan.json"), Path(f"{base}.mars"),
                                            Path(f"{base}.states.json"))
        if not plan_json.exists():
            proc, _ = run([mars, "-q", "plan", str(domain), str(problem), "-o", str(plan_json),
                           "--time-limit", args.plan_time_limit])
            if proc.returncode != 0:
                print(f"{tag}: mars plan exit {proc.returncode}, skipped", file=sys.stderr)
                plan_json.unlink(missing_ok=True)
                continue
        if not ts_file.exists():
            proc, _ = run([mars, "-q", "extend", str(plan_json), "-o", str(ts_file), "--time-limit",
                           args.extend_time_limit] + args.extend_args.split())
            if proc.returncode != 0:
                print(f"{tag}: mars extend exit {proc.returncode}: {proc.stderr.strip()[:200]}", file=sys.stderr)
                continue
        if not ts_json_file.exists():  # the plan's states and the task's names, without searching
            run([mars, "-q", "extend", str(plan_json), "-o", str(ts_json_file), "--seed-budget", "0",
                 "--no-first-situation"] + args.extend_args.split())
        ts_json = json.loads(ts_json_file.read_text())
        task, states = ts_json["task"], plan_states(ts_json)
        plan_ops = ts_json["plan"]["operators"]
        if not plan_ops:
            continue
        n = len(plan_ops)
        files = {}
        files["plan"] = state_facts(task, states[n // 2])
        files["one"] = state_facts(task, perturb(rng, task, plan_ops, states, 1)[1])
        files["two"] = state_facts(task, perturb(rng, task, plan_ops, states, 2)[1])
        for kind, facts in files.items():
            Path(f"{base}.{kind}.json").write_text(json.dumps(facts))
        cmds = {"version": [mars, "--version"]}
        for kind in files:
            cmds[kind] = [mars, "-q", "repair", str(ts_file), "--state", f"{base}.{kind}.json"]
        cpu = {k: [] for k in cmds}
        for _ in range(args.rounds):
            for k, cmd in cmds.items():
                seconds, code = cpu_of(cmd)
                if k != "version" and code not in (0, 12):
                    print(f"{tag}: repair {k} exit {code}", file=sys.stderr)
                cpu[k].append(seconds)
        answers = {k: json.loads(run(cmds[k])[0].stdout) for k in files}
        lines = [files["plan"], files["one"], files["two"]] + [state_facts(task, s) for s in states]
        streamed, _ = stream(mars, ts_file, lines, max(1, 600 // len(lines)))
        meta = read_meta(ts_file)
        row = {"instance": tag, "plan_length": n, "states": meta["figures"]["states"],
               "file_bytes": ts_file.stat().st_size,
               "load_s": statistics.median(a["timings"]["load_s"] for a in answers.values()),
               "status": {k: a["status"] for k, a in answers.items()},
               "located": {k: a.get("located", {}).get("kind", "?") for k, a in answers.items()},
               "expanded": {k: a.get("search", {}).get("expanded", 0) for k, a in answers.items()},
               "stream_query_s": statistics.median(a["timings"]["query_s"] for a in streamed if "timings" in a),
               "stream_lines": len(streamed)}
        for k, values in cpu.items():
            row[f"{k}_cpu_s"] = statistics.median(values)
        rows.append(row)
        v = row["version_cpu_s"]
        print(f"{tag}: {n} steps, {row['states']} states, {row['file_bytes'] / 1024:.0f} KiB; CPU ms "
              f"version {v * 1e3:.2f}, plan {row['plan_cpu_s'] * 1e3:.2f} ({row['plan_cpu_s'] / v:.2f}x), "
              f"one {row['one_cpu_s'] * 1e3:.2f} ({row['one_cpu_s'] / v:.2f}x), two {row['two_cpu_s'] * 1e3:.2f} "
              f"({row['two_cpu_s'] / v:.2f}x); stream {row['stream_query_s'] * 1e6:.1f} us", file=sys.stderr)
    summarize_cpu(rows, load_start, args)
    if args.json:
        Path(args.json).write_text(json.dumps(rows, indent=1))


def summarize_cpu(rows, load_start, args):
    if not rows:
        print("no T' measured")
        return
    print(f"\n(load average {load_start:.2f} at start, {os.getloadavg()[0]:.2f} at end; {args.rounds} runs "
          f"of each command per T', medians; CPU = user + sys of the process)")
    print(f"{'instance':24} {'len':>5} {'states':>8} {'KiB':>7} {'version':>8} {'plan':>7} {'x':>5} "
          f"{'one':>7} {'x':>5} {'two':>7} {'x':>5} {'load_ms':>8} {'stream_us':>9}")
    for r in rows:
        v = r["version_cpu_s"]
        print(f"{r['instance']:24} {r['plan_length']:>5} {r['states']:>8} {r['file_bytes'] / 1024:>7.0f} "
              f"{v * 1e3:>8.2f} {r['plan_cpu_s'] * 1e3:>7.2f} {r['plan_cpu_s'] / v:>5.2f} "
              f"{r['one_cpu_s'] * 1e3:>7.2f} {r['one_cpu_s'] / v:>5.2f} {r['two_cpu_s'] * 1e3:>7.2f} "
              f"{r['two_cpu_s'] / v:>5.2f} {r['load_s'] * 1e3:>8.3f} {r['stream_query_s'] * 1e6:>9.1f}")
    largest = max(rows, key=lambda r: r["file_bytes"])
    # Issue 30's goals: from a plan state median <= 1.2x, the largest <= 1.5x; one event away
    # median <= 1.5x (two variables: no goal, reported).
    goals = {"plan": "(goal: median <= 1.2, largest <= 1.5)", "one": "(goal: median <= 1.5)", "two": ""}
    for kind, name in (("plan", "from a plan state"), ("one", "one precondition variable changed"),
                       ("two", "two variables changed")):
        ratios = [r[f"{kind}_cpu_s"] / r["version_cpu_s"] for r in rows]
        kinds = {}
        for r in rows:
            k = r.get("located", {}).get(kind, "?")
            kinds[k] = kinds.get(k, 0) + 1
        print(f"repair {name}: median {statistics.median(ratios):.2f}x `mars --version`, "
              f"max {max(ratios):.2f}x; on the largest T' ({largest['instance']}, "
              f"{largest['file_bytes'] / 1e6:.1f} MB) {largest[f'{kind}_cpu_s'] / largest['version_cpu_s']:.2f}x "
              f"{goals[kind]}; located: {kinds}")
    print(f"load time against file size, log-log slope: {loglog_slope([(r['file_bytes'], r['load_s']) for r in rows]):.2f} "
          f"(in-process timings.load_s; 0 = not growing)")
    excess = [(r["file_bytes"], max(1e-6, r["plan_cpu_s"] - r["version_cpu_s"])) for r in rows]
    print(f"CPU above `mars --version` from a plan state against file size, log-log slope: {loglog_slope(excess):.2f} (goal <= 0.1)")
    q = [r["stream_query_s"] for r in rows]
    print(f"--stream per request: median over the T's {statistics.median(q) * 1e6:.1f} us, max "
          f"{max(q) * 1e6:.1f} us ({largest['instance']}: {largest['stream_query_s'] * 1e6:.1f} us; goal <= 50 us)")


def med(values):
    values = [v for v in values if v is not None]
    return statistics.median(values) if values else float("nan")


def summarize(rows_extend, rows_repair, rows_stream, rows_load, version_s, load_start):
    print(f"\n(load average {load_start:.2f} at start, {os.getloadavg()[0]:.2f} at end)")
    print("\n== T' per plan")
    print(f"{'instance':22} {'len':>4} {'states':>8} {'trans':>8} {'KiB':>7} {'extend_s':>9} {'connected':>11} {'cut':>5}")
    for r in rows_extend:
        print(f"{r['instance']:22} {r['plan_length']:>4} {r['states']:>8} {r['transitions']:>8} "
              f"{r['ts_bytes'] / 1024:>7.0f} {r['extend_wall_s']:>9.2f} {r['seeds_connected']:>5}/{r['seeds']:<5} {r['seeds_cut']:>5}")
    print("\n== perturbed states (one command each)")
    print(f"{'changes':>7} {'n':>4} {'in_ts':>6} {'online':>6} {'on-plan':>7} {'help':>5} {'replan?':>7} "
          f"{'repair_ms':>9} {'replan_ms':>9} {'cmd_x':>6} {'cost_ratio':>10}")
    for changes in (1, 2):
        rows = [r for r in rows_repair if r["changes"] == changes]
        if not rows:
            continue
        count = lambda s: sum(1 for r in rows if r["status"] == s)
        cmd_ratio = [r["replan_wall_s"] / r["repair_wall_s"] for r in rows if r["replan_exit"] == 0]
        cost = [r["total_cost"] / r["replan_cost"] for r in rows
                if r["total_cost"] is not None and r["replan_cost"] and r["status"] != "on-plan"]
        print(f"{changes:>7} {len(rows):>4} {count('repaired'):>6} {count('repaired-online'):>6} "
              f"{count('on-plan'):>7} {count('needs-help'):>5} {count('needs-replan'):>7} "
              f"{med([r['repair_wall_s'] for r in rows]) * 1e3:>9.2f} "
              f"{med([r['replan_wall_s'] for r in rows]) * 1e3:>9.2f} "
              f"{med(cmd_ratio):>6.2f} {med(cost):>10.2f}")
    checked = [r for r in rows_repair if r["checked"]]
    wrong = [r for r in checked if not r["valid"]]
    print(f"\nchecked at the PDDL level (mars validate from the observed state): {len(checked)} "
          f"answers of {len(rows_repair)} ({len(rows_repair) - len(checked)} without a plan: "
          f"needs-help / needs-replan); wrong: {len(wrong)}")
    repair_ms = med([r["repair_wall_s"] for r in rows_repair]) * 1e3
    print(f"`mars repair` as a command: median {repair_ms:.2f} ms; `mars --version`: {version_s * 1e3:.2f} ms "
          f"(ratio {repair_ms / (version_s * 1e3):.2f}, goal <= 2)")
    slow = [r for r in rows_repair if r["replan_exit"] == 0 and (r["replan_total_s"] or 0) >= 0.1]
    if slow:
        print(f"  against `mars plan` where it takes >= 0.1 s ({len(slow)} states): median repair/plan "
              f"{med([r['repair_wall_s'] / r['replan_wall_s'] for r in slow]):.3f} (goal <= 0.1)")
    else:
        print("  no state here where `mars plan` takes 0.1 s or more")
    pre = [r for r in rows_stream if r["events"] == "preconditions"]
    if pre:
        q = [x for r in pre for x in r["query_s"]]
        print(f"--stream: median per-state latency {med(q) * 1e6:.1f} us over {len(q)} lines "
              f"(goal <= 50 us); wall per line {sum(r['wall_s'] for r in pre) / max(1, sum(r['lines'] for r in pre)) * 1e6:.1f} us")
    for events in ("preconditions", "kernel"):
        rows = [r for r in rows_stream if r["events"] == events]
        one = [s for r in rows for s, c in zip(r["statuses"], r["changes"]) if c == 1]
        if one:
            from_ts = sum(1 for s in one if s in ("repaired", "on-plan"))
            print(f"one-variable perturbations answered from T' without online search (--events {events}): "
                  f"{from_ts} of {len(one)} ({100 * from_ts / len(one):.0f}%)")
    if rows_load:
        print("\n== load time against size (mars repair timings.load_s, median of 5)")
        print(f"{'format':>6} {'states':>9} {'MB':>8} {'load_ms':>9} {'command_ms':>11}")
        for r in rows_load:
            print(f"{r['format']:>6} {r['states']:>9} {r['file_bytes'] / 1e6:>8.1f} {r['load_s'] * 1e3:>9.2f} {r['command_s'] * 1e3:>11.2f}")


if __name__ == "__main__":
    main()
