#!/usr/bin/env python3
"""The team over an MQTT broker against the same team in process, as the team grows.

For N = 2, 4, 8, 16 rovers (and one lander) a Mars problem is generated (seeded; about
2N+2 waypoints and N goals, written to a temporary directory) with a scenario that makes
agents ask each other for help: the stores of about a quarter of the rovers that sample in
the team's plan (`mars plan`, the planner the lead agent runs) break at tick 0
(`{"tick": 0, "remove": "(store-of R-store R)"}`), on top of seeded random `--no-effect`
failures. Each problem runs with `--agents` = every rover and the lander, twice: in process,
and over a broker of our own (`mosquitto -c CFG` on a free loopback port) with `--spawn`
(every agent a `mars agent` process). Reported per N and transport: goal reached, ticks,
messages, message latency (logged_us - sent_us of every message: Control's log against the
sender's clock, both CLOCK_MONOTONIC on this machine), time to an agreed help answer (from
the first help-request of a failure to the sender's `other-agent` recovery that follows it,
both on the asking agent's clock), wall time of the whole command, and the wall-time ratio
broker / in process. Also whether the events without body.time are equal between the two.

  python3 bench/fleet.py
  python3 bench/fleet.py --sizes 2,4 --seed 3 --no-effect 0.05

Standard library only; timings mean little on a loaded machine (the load is recorded).
"""
import argparse
import json
import os
import random
import shutil
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
DOMAIN = ROOT / "domains/mars/domain.pddl"


def rover_names(n):
    return [f"rover-{i + 1:02d}" for i in range(n)]


def problem(n, seed):
    """A connected road map of 2n+2 waypoints (a random spanning tree plus n extra roads,
    both directions), n rock and n soil sites, n goals; every landing site is seen from
    three waypoints. As problems/mars/generate.py, sized by the number of rovers."""
    rng = random.Random(seed * 1000 + n)
    w = [f"w{i + 1}" for i in range(2 * n + 2)]
    edges = set()
    for i in range(1, len(w)):
        edges.add((w[i], w[rng.randrange(i)]))
    for _ in range(n):
        a, b = rng.sample(w, 2)
        edges.add((a, b))
    paths = sorted(edges | {(b, a) for a, b in edges})
    lander_at = rng.choice(w)
    sites = sorted(set(rng.sample(w, 3)) | {lander_at})
    visible = sorted({(x, s) for s in sites for x in rng.sample([x for x in w if x != s], 3)})
    rocks, soils = rng.sample(w, n), rng.sample(w, n)
    wanted = sorted(rng.sample([("rock", p) for p in rocks] + [("soil", p) for p in soils], n))
    r = rover_names(n)
    lines = [f"; bench/fleet.py: {n} rovers, {len(w)} waypoints, {n} goals, seed {seed}.",
             f"(define (problem mars-fleet-{n})", "  (:domain mars)", "  (:objects",
             "    " + " ".join(r) + " - rover",
             "    " + " ".join(f"{x}-store" for x in r) + " - store",
             "    lander-l - lander", "    dust-storm - storm",
             "    " + " ".join(w) + " - waypoint)", "  (:init"]
    for x in r:
        lines.append(f"    (at {x} {rng.choice(w)}) (store-of {x}-store {x}) (empty {x}-store)")
    lines.append(f"    (at-lander lander-l {lander_at})")
    lines.append("    " + " ".join(f"(landing-site {s})" for s in sites))
    lines += [f"    (path {a} {b})" for a, b in paths]
    lines += [f"    (visible {a} {b})" for a, b in visible]
    lines.append("    " + " ".join(f"(rock-at {p})" for p in sorted(rocks)))
    lines.append("    " + " ".join(f"(soil-at {p})" for p in sorted(soils)) + ")")
    lines.append("  (:goal (and")
    lines += [f"    (communicated-{kind}-data {p})" for kind, p in wanted]
    lines.append("  )))")
    return "\n".join(lines) + "\n"


def scenario(mars, problem_path, n, seed, folder):
    """Breaks the stores of max(1, n/4) rovers that sample in the team's plan: each finds it
    cannot sample when it gets there and asks the others (a rover the plan does not use for
    sampling would never notice)."""
    plan_file = folder / "plan.json"
    subprocess.run([mars, "-q", "plan", str(DOMAIN), str(problem_path), "-o", str(plan_file)],
                   check=True, capture_output=True)
    steps = json.loads(plan_file.read_text())["plan"]
    samplers = sorted({s["action"].split()[1] for s in steps if s["action"].startswith("(sample-")})
    broken = sorted(random.Random(seed * 1000 + n).sample(samplers, min(len(samplers), max(1, n // 4))))
    return {"events": [{"tick": 0, "remove": f"(store-of {x}-store {x})"} for x in broken]}


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Broker:
    """mosquitto on a free loopback port, its config and log in `folder`."""

    def __init__(self, binary, folder):
        self.port = free_port()
        cfg = folder / "mosquitto.conf"
        text = f"listener {self.port} 127.0.0.1\nallow_anonymous true\nset_tcp_nodelay true\n"
        if os.geteuid() == 0:  # else it switches to the user `mosquitto`
            text += "user root\n"
        cfg.write_text(text)
        self.log = open(folder / "mosquitto.log", "w")
        self.proc = subprocess.Popen([binary, "-c", str(cfg)], stdout=self.log, stderr=self.log)
        deadline = time.monotonic() + 5
        while True:
            try:
                socket.create_connection(("127.0.0.1", self.port), timeout=0.2).close()
                break
            except OSError:
                if self.proc.poll() is not None or time.monotonic() > deadline:
                    raise SystemExit(f"mosquitto did not start: see {folder / 'mosquitto.log'}")
                time.sleep(0.02)
        self.url = f"mqtt://127.0.0.1:{self.port}"

    def stop(self):
        self.proc.terminate()
        try:
            self.proc.wait(5)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
        self.log.close()


def pct(values, q):
    if not values:
        return float("nan")
    values = sorted(values)
    return values[min(len(values) - 1, int(q * (len(values) - 1) + 0.5))]


def read_events(path):
    return [json.loads(line) for line in Path(path).read_text().splitlines()]


def without_timings(events):
    out = []
    for m in events:
        m = json.loads(json.dumps(m))
        m.get("body", {}).pop("time", None)
        out.append(json.dumps(m, sort_keys=True))
    return out


def help_times_ms(events):
    """Per failure that another agent fixed: from the asking agent's first help-request to
    its `other-agent` recovery, in ms (both stamps from the asker's clock)."""
    first_ask, out = {}, []
    for m in events:
        sent = m.get("body", {}).get("time", {}).get("sent_us")
        if m["kind"] == "help-request" and sent is not None:
            first_ask.setdefault(m["from"], sent)
        elif m["kind"] == "recovery" and m["from"] in first_ask:
            start = first_ask.pop(m["from"])
            if m["body"].get("by") == "other-agent" and sent is not None:
                out.append((sent - start) / 1e3)
    return out


def run_one(args, folder, name, problem_path, scenario_path, agents, broker):
    events = folder / f"{name}.jsonl"
    cmd = [args.mars, "-q", "simulate", str(DOMAIN), str(problem_path), f"--agents={agents}",
           "--scenario", str(scenario_path), "--seed", str(args.seed), "--no-effect",
           str(args.no_effect), "--max-ticks", "500", "--events", str(events)]
    if broker:
        cmd += ["--broker", broker.url, "--team", f"fleet-{os.getpid()}-{name}", "--spawn"]
    start = time.perf_counter()
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=args.timeout)
    wall = time.perf_counter() - start
    try:
        summary = json.loads(proc.stdout)
    except json.JSONDecodeError:
        print(f"{name}: exit {proc.returncode}: {proc.stderr.strip()[-400:]}", file=sys.stderr)
        return None
    ev = read_events(events) if events.exists() else []
    latency = [(m["body"]["time"]["logged_us"] - m["body"]["time"]["sent_us"]) / 1e3
               for m in ev if "sent_us" in m.get("body", {}).get("time", {})]
    return {"exit": proc.returncode, "reached": summary["status"] == "goal-reached",
            "reason": summary.get("reason", ""),
            "ticks": summary["ticks"], "failures": summary["failures"],
            "fixed_by": summary["fixed_by"], "messages": len(ev), "latency_ms": latency,
            "help_ms": help_times_ms(ev), "asked": sum(m["kind"] == "help-request" for m in ev),
            "prepare_s": summary.get("preparation_s", 0), "deliberation_s": summary.get("deliberation_total_s", 0),
            "wall_s": wall, "events": without_timings(ev)}


def fmt_ms(values, q):
    return f"{pct(values, q):.2f}" if values else "-"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--mars", default=str(ROOT / "build" / "cli" / "mars"))
    ap.add_argument("--mosquitto", default=shutil.which("mosquitto") or "/usr/sbin/mosquitto")
    ap.add_argument("--sizes", default="2,4,8,16", help="numbers of rovers")
    ap.add_argument("--seed", type=int, default=1, help="problems, broken stores and --no-effect")
    ap.add_argument("--no-effect", type=float, default=0.1)
    ap.add_argument("--timeout", type=float, default=600, help="seconds per run")
    ap.add_argument("--output", default=str(ROOT / "bench" / "results" / "fleet.txt"))
    args = ap.parse_args()
    if not Path(args.mosquitto).exists():
        raise SystemExit(f"no mosquitto at {args.mosquitto} (apt-get install mosquitto, or --mosquitto)")
    load_start = os.getloadavg()
    rows, equal = [], {}
    with tempfile.TemporaryDirectory(prefix="mars-fleet-") as tmp:
        folder = Path(tmp)
        broker = Broker(args.mosquitto, folder)
        try:
            for n in [int(x) for x in args.sizes.split(",")]:
                problem_path, scenario_path = folder / f"fleet-{n}.pddl", folder / f"fleet-{n}.json"
                problem_path.write_text(problem(n, args.seed))
                scenario_path.write_text(json.dumps(scenario(args.mars, problem_path, n, args.seed, folder)))
                agents = ",".join(rover_names(n) + ["lander-l"])
                local = run_one(args, folder, f"n{n}-local", problem_path, scenario_path, agents, None)
                remote = run_one(args, folder, f"n{n}-broker", problem_path, scenario_path, agents, broker)
                for transport, r in (("in-process", local), ("broker", remote)):
                    if r:
                        rows.append({"n": n, "transport": transport, **r})
                equal[n] = bool(local and remote and local["events"] == remote["events"])
                print(f"N={n}: done", file=sys.stderr)
        finally:
            broker.stop()
    load_end = os.getloadavg()

    wall = {(r["n"], r["transport"]): r["wall_s"] for r in rows}
    out = [f"# python3 bench/fleet.py {' '.join(sys.argv[1:])}".rstrip(),
           f"# finished {time.strftime('%Y-%m-%d %H:%M')}, {os.cpu_count()} CPUs, load average (1, 5, 15 min) "
           f"at start {load_start[0]:.1f} {load_start[1]:.1f} {load_start[2]:.1f}, "
           f"at end {load_end[0]:.1f} {load_end[1]:.1f} {load_end[2]:.1f}",
           f"# seed {args.seed}, --no-effect {args.no_effect}; latency = logged_us - sent_us per "
           "message; help = first help-request to the other-agent recovery",
           "",
           "| N | transport | goal | ticks | failures | fixed by (t'/online/other/replan/not) | messages "
           "| latency median ms | p95 ms | help requests | helped | help median ms | p95 ms | prepare s | deliberation s "
           "| wall s | wall broker/in-process |",
           "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        f = r["fixed_by"]
        ratio = ""
        if r["transport"] == "broker" and (r["n"], "in-process") in wall:
            ratio = f"{r['wall_s'] / wall[(r['n'], 'in-process')]:.1f}"
        out.append(f"| {r['n']} | {r['transport']} | {'yes' if r['reached'] else 'no'} | {r['ticks']} "
                   f"| {r['failures']} | {f['t-prime']}/{f['online']}/{f['other-agent']}/{f['replan']}/{f['not-fixed']} "
                   f"| {r['messages']} | {fmt_ms(r['latency_ms'], 0.5)} | {fmt_ms(r['latency_ms'], 0.95)} "
                   f"| {r['asked']} | {len(r['help_ms'])} | {fmt_ms(r['help_ms'], 0.5)} | {fmt_ms(r['help_ms'], 0.95)} "
                   f"| {r['prepare_s']:.2f} | {r['deliberation_s']:.2f} | {r['wall_s']:.2f} | {ratio} |")
    out.append("")
    for r in rows:
        if not r["reached"]:
            out.append(f"N={r['n']} {r['transport']}: exit {r['exit']}: {r['reason']}")
    for n, same in equal.items():
        out.append(f"N={n}: events without body.time equal between in process and broker: {'yes' if same else 'NO'}")
    text = "\n".join(out) + "\n"
    print(text, end="")
    Path(args.output).parent.mkdir(parents=True, exist_ok=True)
    Path(args.output).write_text(text)
    return 0 if all(equal.values()) and all(r["reached"] for r in rows) else 1


if __name__ == "__main__":
    sys.exit(main())
