#!/usr/bin/env python3
"""Hostile input through every command: the real `mars` on mutated inputs of every kind it
reads (PDDL, output.sas, plan.json, IPC plans, ts.mars and ts.json, observed states,
--stream lines, help requests, scenarios, a run's events log for `mars validate --events`,
and messages over a broker).

The libFuzzer targets (tests/fuzz/*_fuzz.cpp) fuzz each reader; this drives whole commands,
so what goes wrong after reading (a name the JSON writer refuses, an output half written,
a search that never stops) is seen too. A case fails on:
  - exit 32 (internal error), an exit code the README does not list, or a signal;
  - a hang: no exit within --timeout (every command is given a --time-limit far below it);
  - a sanitizer report on stderr (run it on the ASan + UBSan build, as CI does);
  - an error exit (31, 34, 36) without a message, or 31 without the place (a file name);
  - an output that is half there: a declared output present after exit 31/34/36, a staged
    `.NAME.tmp.*` file left behind, a JSON output or JSON stdout that does not parse, a
    ts.mars `mars show` cannot read, an output.sas whose sections do not close.

Cases are numbered; case K of seed S always mutates the same way, so a finding replays
with --replay K (its files are kept under OUT/findings/). CI runs a fixed seed for a short
budget (.ci/run); a longer run:

  python3 tests/fuzz/commands.py --mars build/cli/mars --seed $RANDOM --seconds 3600
  python3 tests/fuzz/commands.py --mars build/cli/mars --seed 1 --replay 417

Standard library only. With --broker-cases (and mosquitto installed) messages are mutated
and published to a `mars agent` and to Control (tests/fuzz/message_cases.py).
"""
import argparse
import collections
import concurrent.futures
import json
import os
import random
import re
import shutil
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import mutate  # noqa: E402

SRC = Path(__file__).resolve().parent.parent.parent
DOCUMENTED_EXITS = {0, 1, 10, 11, 12, 22, 23, 24, 31, 34, 35, 36}
ERROR_EXITS = {31, 34, 36}  # the input or the command line was refused: nothing written
SANITIZER = re.compile(rb"AddressSanitizer|LeakSanitizer|UndefinedBehaviorSanitizer|runtime error:")
TEAM = "rover-a,rover-b,lander-l"
# "FILE:LINE:COL: error:" or "FILE: error: key 'K'": the PDDL that a plan.json or a T'
# carries is named by the file it was read from, not by the JSON file that carries it.
LOCATED = re.compile(r"\S+:\d+:\d+: error: |\S+: error: key '|the observed state: error: ")


def run(argv, cwd=None, timeout=120, stdin=None, check=True):
    p = subprocess.run(argv, cwd=cwd, input=stdin, capture_output=True, timeout=timeout)
    if check and p.returncode not in (0, 12):
        raise SystemExit(f"setting up: {' '.join(map(str, argv))} exited {p.returncode}:\n"
                         f"{p.stderr.decode(errors='replace')}")
    return p


def make_base(mars, base, benchmarks):
    """The good inputs every case starts from, made by mars itself where mars makes them."""
    base.mkdir(parents=True, exist_ok=True)
    m = SRC / "problems/mars"
    files = {"mars.domain": SRC / "domains/mars/domain.pddl", "paper": m / "paper.pddl",
             "team": m / "team.pddl", "p01": m / "p01.pddl",
             "good.domain": SRC / "tests/data/good/domain.pddl",
             "good.problem": SRC / "tests/data/good/problem.pddl",
             "blocked": m / "blocked.json", "team-blocked": m / "team-blocked.json",
             "team-blocked-moved": m / "team-blocked-moved.json",
             "team-scenario": m / "team-scenario.json"}
    for f in sorted((m / "scenarios").glob("*.json")):
        files["scenario-" + f.stem] = f
    # The temporal Mars example (PDDL 2.1 durative actions) and its plan, as IPC lines and as
    # a temporal plan.json.
    files["mt.domain"] = SRC / "domains/mars-temporal/domain.pddl"
    files["mt.paper"] = SRC / "problems/mars-temporal/paper.pddl"
    files["mt.ipc"] = SRC / "problems/mars-temporal/paper.plan"
    if benchmarks and (benchmarks / "gripper/p01.pddl").exists():
        files["gripper.domain"] = benchmarks / "gripper/domain.pddl"
        files["gripper"] = benchmarks / "gripper/p01.pddl"
    out = {}
    for key, path in files.items():
        target = base / (key + path.suffix)
        shutil.copyfile(path, target)
        out[key] = target
    d = str(out["mars.domain"])
    for p in ("paper", "p01"):
        run([mars, "-q", "translate", d, out[p], "-o", base / f"{p}.sas"])
        run([mars, "-q", "plan", d, out[p], "-o", base / f"{p}.plan.json", "--ipc", base / f"{p}.ipc"])
        run([mars, "-q", "extend", base / f"{p}.plan.json", "--agent", "rover-a", "-o",
             base / f"{p}.ts.mars"])
        run([mars, "-q", "extend", base / f"{p}.plan.json", "--agent", "rover-a", "-o",
             base / f"{p}.ts.json"])
        for ext in ("sas", "plan.json", "ipc", "ts.mars", "ts.json"):
            out[f"{p}.{ext}"] = base / f"{p}.{ext}"
    team = base / "team"
    run([mars, "-q", "plan", d, out["team"], "--agents", TEAM, "--team-dir", team, "-o",
         team / "plan.json"])
    out["team.plan.json"] = team / "plan.json"
    for a in TEAM.split(","):
        run([mars, "-q", "extend", team / f"{a}.json", "-o", team / f"{a}.mars"])
        out[f"team.{a}.mars"] = team / f"{a}.mars"
    need = run([mars, "-q", "repair", team / "rover-a.mars", "--state", out["team-blocked"]])
    (base / "need.json").write_bytes(need.stdout)
    out["need"] = base / "need.json"
    # A run's events log (main's `mars validate --events`): the team scenario's.
    run([mars, "-q", "simulate", d, out["team"], "--agents", TEAM, "--scenario",
         out["team-scenario"], "--events", base / "run.jsonl"])
    out["run"] = base / "run.jsonl"
    steps = []
    for line in out["mt.ipc"].read_text().splitlines():
        m_step = re.match(r"([\d.]+): (\(.*\)) \[([\d.]+)\]", line)
        if m_step:
            steps.append({"step": len(steps), "action": m_step.group(2),
                          "start": float(m_step.group(1)), "duration": float(m_step.group(3))})
    (base / "mt.plan.json").write_text(json.dumps(
        {"format": "mars-plan", "version": 1, "temporal": True, "epsilon": 0.001,
         "makespan": max(x["start"] + x["duration"] for x in steps), "plan": steps}))
    out["mt.plan.json"] = base / "mt.plan.json"
    run([mars, "-q", "translate", out["mt.domain"], out["mt.paper"], "-o", base / "mt.task.json"])
    out["mt.task.json"] = base / "mt.task.json"
    state = json.loads(out["blocked"].read_text())
    (base / "stream.jsonl").write_text("\n".join(json.dumps(state) for _ in range(3)) + "\n")
    out["stream"] = base / "stream.jsonl"
    if benchmarks and "gripper" in out:
        run([mars, "-q", "plan", out["gripper.domain"], out["gripper"], "-o", base / "gripper.plan.json",
             "--ipc", base / "gripper.ipc"])
        out["gripper.plan.json"] = base / "gripper.plan.json"
        out["gripper.ipc"] = base / "gripper.ipc"
    return out


# --- the recipes: one command line each, its inputs (one of them mutated) and its outputs ---

Recipe = collections.namedtuple("Recipe", "name weight build")


def pddl_pair(base, rng, temporal=True):
    pairs = [("mars.domain", "paper"), ("mars.domain", "team"), ("mars.domain", "p01"),
             ("good.domain", "good.problem")]
    if temporal:
        pairs.append(("mt.domain", "mt.paper"))
    if "gripper" in base:
        pairs.append(("gripper.domain", "gripper"))
    return rng.choice(pairs)


def r_check(base, rng):
    d, p = pddl_pair(base, rng)
    return ["check", "{in:pddl:%s}" % d, "{in:pddl:%s}" % p] + rng.choice([[], ["--json"], ["-v"]])


def r_translate(base, rng):
    d, p = pddl_pair(base, rng)
    # A temporal task goes to JSON (output.sas is refused for it, exit 34, nothing written).
    out = rng.choice(["{out:task.sas}", "{out:task.json}"]) if d != "mt.domain" else \
        rng.choice(["{out:task.json}", "{out:task.json}", "{out:task.sas}"])
    return ["translate", "{in:pddl:%s}" % d, "{in:pddl:%s}" % p, "-o", out, "--time-limit", "10"]


def r_plan(base, rng):
    d, p = pddl_pair(base, rng, temporal=False)  # temporal planning: planner/temporal
    extra = rng.choice([[], [], ["--optimal"], ["--search", "gbfs", "--heuristic", "ff"]])
    return ["plan", "{in:pddl:%s}" % d, "{in:pddl:%s}" % p, "-o", "{out:plan.json}", "--ipc",
            "{out:plan.ipc}", "--time-limit", "5"] + extra


def r_plan_sas(base, rng):
    s = rng.choice(["paper.sas", "p01.sas"])
    return ["plan", "{in:sas:%s}" % s, "-o", "{out:plan.json}", "--time-limit", "5"]


def r_plan_team(base, rng):
    return ["plan", "{in:pddl:mars.domain}", "{in:pddl:team}", "--agents", TEAM, "--team-dir",
            "{out:team}", "-o", "{out:plan.json}", "--time-limit", "5"]


def r_validate(base, rng):
    p = rng.choice(["paper", "p01", "mt"] + (["gripper"] if "gripper" in base else []))
    if p == "mt":  # a temporal plan: IPC lines with times and durations, or plan.json
        plan = rng.choice(["{in:ipc:mt.ipc}", "{in:json:mt.plan.json}"])
        return ["validate", "{in:pddl:mt.domain}", "{in:pddl:mt.paper}", plan] + \
            rng.choice([[], ["--json"], ["--epsilon", "0.01"], ["--json", "--epsilon", "0.0001"]])
    d = "gripper.domain" if p == "gripper" else "mars.domain"
    plan = rng.choice([f"{{in:ipc:{p}.ipc}}", f"{{in:json:{p}.plan.json}}"])
    return ["validate", "{in:pddl:%s}" % d, "{in:pddl:%s}" % p, plan] + rng.choice([[], ["--json"]])


def r_validate_run(base, rng):
    return ["validate", "{in:pddl:mars.domain}", "{in:pddl:team}", "--events",
            "{in:lines:run}"] + rng.choice([[], ["--json"]])


def r_extend(base, rng):
    p = rng.choice(["paper.plan.json", "p01.plan.json", "team.plan.json"])
    out = rng.choice(["ts.mars", "ts.json"])
    extra = rng.choice([[], ["--agent", "rover-a"], ["--match", "exact"], ["--events", "kernel"],
                        ["--static-events", "all"]])
    return ["extend", "{in:json:%s}" % p, "-o", "{out:%s}" % out, "--time-limit", "10"] + extra


def _ts(rng):
    p = rng.choice(["paper", "p01"])
    return p, rng.choice([f"{{in:binary:{p}.ts.mars}}", f"{{in:json:{p}.ts.json}}"])


def r_repair(base, rng):
    p, ts = _ts(rng)
    how = rng.randrange(4)
    if how == 0:
        state = ["--state", "{in:json:blocked}"]
    elif how == 1:
        state = ["--state-pddl", "{in:pddl:%s}" % p]
    elif how == 2:
        state = ["--state", "{in:json:blocked}", "--replan", "--write-problem", "{out:problem.pddl}"]
    else:
        state = ["--state", "{in:json:blocked}", "--failed-step", str(rng.randrange(-1, 5))]
    return ["repair", ts] + state + ["--time-limit", "5"]


def r_repair_stream(base, rng):
    p, ts = _ts(rng)
    return ["repair", ts, "--stream", "--time-limit", "5", "{stdin:lines:stream}"]


def r_show(base, rng):
    p, ts = _ts(rng)
    return ["show", ts, "--format", rng.choice(["dot", "text"]), "-o", "{out:ts.out}"]


def r_agents(base, rng):
    d, p = pddl_pair(base, rng, temporal=False)
    agents = rng.choice([["--agents", TEAM], ["--agent-type", "rover"], []])
    return ["agents", "{in:pddl:%s}" % d, "{in:pddl:%s}" % p] + agents


def r_assist(base, rng):
    helpers = ["--helper", "{in:binary:team.rover-b.mars}", "--helper", "{in:binary:team.lander-l.mars}"]
    state = rng.choice(["team-blocked", "team-blocked-moved"])
    request = rng.choice([["--request", "{in:json:need}"],
                          ["--from", "rover-a", "--fluent", "(at-lander lander-l w5)"]])
    return (["assist"] + helpers + ["--state", "{in:json:%s}" % state] + request +
            ["--time-limit", "5"] + rng.choice([[], ["--replan"]]))


def r_simulate(base, rng):
    scenarios = ["team-scenario"] + [k for k in base if k.startswith("scenario-")]
    which = rng.randrange(3)
    if which == 0:
        problem = ["{in:pddl:mars.domain}", "{in:pddl:team}", "--agents", TEAM]
    else:
        problem = ["{in:pddl:mars.domain}", "{in:pddl:team}", "--agents", TEAM, "--scenario",
                   "{in:json:%s}" % rng.choice(scenarios)]
    return (["simulate"] + problem + ["--events", "{out:events.jsonl}", "--max-ticks", "80",
                                      "--time-limit", "20", "--help-timeout", "2"] +
            rng.choice([[], ["--composition", "one-monitor"], ["--strategy", "replan"],
                        ["--seed", "3", "--no-effect", "0.2", "--event-rate", "0.1"]]))


RECIPES = [Recipe("check", 3, r_check), Recipe("translate", 3, r_translate),
           Recipe("plan", 4, r_plan), Recipe("plan-sas", 3, r_plan_sas),
           Recipe("plan-team", 2, r_plan_team), Recipe("validate", 3, r_validate),
           Recipe("validate-run", 2, r_validate_run),
           Recipe("extend", 3, r_extend), Recipe("repair", 4, r_repair),
           Recipe("repair-stream", 2, r_repair_stream), Recipe("show", 2, r_show),
           Recipe("agents", 2, r_agents), Recipe("assist", 3, r_assist),
           Recipe("simulate", 2, r_simulate)]

PLACEHOLDER = re.compile(r"\{(in|out|stdin):([^}]*)\}")


def instantiate(template, base, case_dir, rng):
    """The argv of a case: its inputs copied into case_dir, one of them mutated."""
    inputs = []  # (argv index, kind, key)
    outputs = []
    stdin = None
    argv = []
    for word in template:
        m = PLACEHOLDER.fullmatch(word)
        if not m:
            argv.append(word)
            continue
        what, spec = m.groups()
        if what == "out":
            path = case_dir / "out" / spec
            outputs.append(path)
            argv.append(str(path))
            continue
        kind, key = spec.split(":", 1)
        inputs.append((len(argv) if what == "in" else None, kind, key))
        argv.append(None if what == "in" else "")
    # Mutate one input (now and then two); the others stay as made.
    chosen = set(rng.sample(range(len(inputs)), min(len(inputs), 1 if rng.random() < 0.85 else 2)))
    done = {}
    for n, (index, kind, key) in enumerate(inputs):
        data = base[key].read_bytes()
        if n in chosen:
            data, done[key] = mutate.mutate(kind, data, rng)
        name = base[key].name if index is not None else "stdin" + base[key].suffix
        path = case_dir / "in" / f"{n}-{name}"
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_bytes(data)
        if index is None:
            stdin = data
        else:
            argv[index] = str(path)
    argv = [a for a in argv if a != ""]
    return argv, outputs, stdin, done


# --- the checks ---

def sas_is_whole(text):
    opened = collections.Counter(re.findall(rb"^begin_(\w+)\r?$", text, re.M))
    closed = collections.Counter(re.findall(rb"^end_(\w+)\r?$", text, re.M))
    return text.startswith(b"begin_version") and opened == closed and b"end_goal" in text


def output_problems(mars, outputs, code, timeout):
    """What is wrong with the outputs of a run that exited `code`."""
    problems = []
    for out in outputs:
        leftovers = [p.name for p in out.parent.glob(f".{out.name}.tmp.*")] if out.parent.exists() else []
        if leftovers:
            problems.append(f"staged file left behind: {leftovers}")
        if not out.exists():
            continue
        if code in ERROR_EXITS:
            problems.append(f"{out.name} written although the command exited {code}")
        files = sorted(out.rglob("*")) if out.is_dir() else [out]
        for f in files:
            if f.is_dir():
                continue
            data = f.read_bytes()
            try:
                if f.suffix == ".json":
                    json.loads(data)
                elif f.suffix == ".jsonl":
                    for line in data.splitlines():
                        json.loads(line)
                elif f.suffix == ".sas" and not sas_is_whole(data):
                    problems.append(f"{f.name}: output.sas sections do not close")
                elif f.suffix in (".mars",) or f.name == "ts.mars":
                    p = subprocess.run([mars, "-q", "show", str(f), "--format", "text"],
                                       capture_output=True, timeout=timeout)
                    if p.returncode != 0:
                        problems.append(f"{f.name}: `mars show` cannot read it (exit {p.returncode})")
            except ValueError as e:
                problems.append(f"{f.name}: not whole JSON: {e}")
    return problems


JSON_STDOUT = {"check": "--json", "plan": None, "repair": None, "assist": None, "simulate": None,
               "validate": "--json", "agents": None}


def stdout_is_json(data):
    try:
        json.loads(data)
        return True
    except ValueError:
        pass
    try:
        for line in data.splitlines():
            if line.strip():
                json.loads(line)
        return True
    except ValueError:
        return False


def check_run(mars, argv, inputs, outputs, p, timeout):
    """The problems of one finished run (empty: it behaved)."""
    problems = []
    code = p.returncode
    if code < 0:
        problems.append(f"signal {signal.Signals(-code).name}")
    elif code == 32:
        problems.append("exit 32 (internal error)")
    elif code not in DOCUMENTED_EXITS:
        problems.append(f"exit {code}, not a documented code")
    if SANITIZER.search(p.stderr):
        problems.append("sanitizer report")
    if code in ERROR_EXITS:
        text = p.stderr.decode("utf-8", "replace")
        if not text.strip():
            problems.append(f"exit {code} without a message")
        elif code == 31 and not any(Path(i).name in text for i in inputs) and \
                not LOCATED.search(text):
            problems.append("exit 31 without naming the input or a place")
    command = argv[2]
    flag = JSON_STDOUT.get(command, "")
    if p.stdout and flag != "" and (flag is None or flag in argv) and not stdout_is_json(p.stdout):
        problems.append("stdout is not JSON (one document, or one per line)")
    problems += output_problems(mars, outputs, code, timeout)
    return problems


def run_case(mars, base, work, seed, case, timeout, keep):
    rng = random.Random(f"{seed}:{case}")
    recipe = rng.choices(RECIPES, weights=[r.weight for r in RECIPES])[0]
    case_dir = work / f"case-{case}"
    shutil.rmtree(case_dir, ignore_errors=True)
    (case_dir / "out").mkdir(parents=True)
    template = recipe.build(base, rng)
    argv, outputs, stdin, done = instantiate(template, base, case_dir, rng)
    argv = [str(mars), "-q"] + argv
    inputs = [a for a in argv if "/in/" in a]
    start = time.monotonic()
    try:
        p = subprocess.run(argv, input=stdin, capture_output=True, timeout=timeout, cwd=case_dir)
        problems = check_run(mars, argv, inputs, outputs, p, timeout)
        code, stderr = p.returncode, p.stderr
    except subprocess.TimeoutExpired as e:
        problems, code, stderr = [f"hang: no exit within {timeout} s"], None, e.stderr or b""
    result = {"case": case, "recipe": recipe.name, "exit": code, "seconds": time.monotonic() - start,
              "mutated": done, "problems": problems}
    if problems:
        keep_dir = keep / f"case-{case}"
        shutil.rmtree(keep_dir, ignore_errors=True)
        shutil.copytree(case_dir, keep_dir)
        (keep_dir / "command").write_text(" ".join(f"'{a}'" for a in argv) + "\n")
        (keep_dir / "stderr").write_bytes(stderr)
        result["stderr"] = stderr.decode("utf-8", "replace")[-2000:]
    shutil.rmtree(case_dir, ignore_errors=True)
    return result


def is_message_case(case):
    """With --broker-cases, every 25th case mutates messages over the broker."""
    return case % 25 == 24


def signature(result):
    first = next((l for l in result.get("stderr", "").splitlines() if "error" in l), "")
    first = re.sub(r"\d+", "N", re.sub(r"/\S+/", "", first))[:160]
    return (result["recipe"], tuple(result["problems"])[:1], first)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--mars", required=True, type=Path)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--seconds", type=float, default=120, help="stop starting cases after this")
    ap.add_argument("--cases", type=int, default=None, help="stop after this many cases")
    ap.add_argument("--replay", type=int, default=None, help="run this one case, verbosely")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--timeout", type=float, default=60, help="a run slower than this is a hang")
    ap.add_argument("--out", type=Path, default=Path("build/fuzz-commands"))
    ap.add_argument("--broker-cases", action="store_true",
                    help="also mutate messages over a broker of our own (needs mosquitto)")
    ap.add_argument("--benchmarks", type=Path,
                    default=Path(os.environ.get("MARS_BENCHMARKS_DIR", SRC.parent / "shared/benchmarks")))
    args = ap.parse_args()
    mars = args.mars.resolve()
    out = args.out.resolve()
    work, keep = out / "work", out / "findings"
    shutil.rmtree(work, ignore_errors=True)
    base = make_base(mars, out / "base", args.benchmarks if args.benchmarks.is_dir() else None)

    broker = None
    if args.broker_cases:
        import message_cases
        broker = message_cases.Session(mars, base, out / "broker")

    if args.replay is not None:
        if broker and is_message_case(args.replay):
            r = broker.run_case(args.seed, args.replay, args.timeout, keep)
            broker.close()
        else:
            r = run_case(mars, base, work, args.seed, args.replay, args.timeout, keep)
        print(json.dumps(r, indent=1))
        return 1 if r["problems"] else 0
    started = time.monotonic()
    deadline = started + args.seconds
    counts = collections.defaultdict(collections.Counter)
    findings = collections.OrderedDict()
    lock = threading.Lock()
    next_case = [0]

    def worker():
        while True:
            with lock:
                case = next_case[0]
                if time.monotonic() > deadline or (args.cases is not None and case >= args.cases):
                    return
                next_case[0] += 1
            if broker and is_message_case(case):
                r = broker.run_case(args.seed, case, args.timeout, keep)
            else:
                r = run_case(mars, base, work, args.seed, case, args.timeout, keep)
            with lock:
                counts[r["recipe"]][r["exit"]] += 1
                if r["problems"]:
                    sig = signature(r)
                    if sig not in findings:
                        print(f"FINDING case {r['case']} ({r['recipe']}): {'; '.join(r['problems'])}\n"
                              f"  {r.get('stderr', '').strip().splitlines()[-1:] or ''}", flush=True)
                    findings.setdefault(sig, []).append(r["case"])

    with concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
        for f in [pool.submit(worker) for _ in range(args.jobs)]:
            f.result()
    if broker:
        broker.close()
    total = sum(sum(c.values()) for c in counts.values())
    print(f"{total} cases in {time.monotonic() - started:.0f} s, seed {args.seed}, "
          f"{len(findings)} distinct finding(s)")
    for name in sorted(counts):
        exits = ", ".join(f"{k if k is not None else 'hang'}: {v}" for k, v in
                          sorted(counts[name].items(), key=lambda kv: (kv[0] is None, kv[0] or 0)))
        print(f"  {name:14} {sum(counts[name].values()):6}  exits {exits}")
    for sig, cases in findings.items():
        print(f"finding {sig[0]}: {sig[1][0] if sig[1] else ''} {sig[2]!r}: cases {cases[:8]}"
              f"{' ...' if len(cases) > 8 else ''} (kept in {keep})")
    return 1 if findings else 0


if __name__ == "__main__":
    sys.exit(main())
