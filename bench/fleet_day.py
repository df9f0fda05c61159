#!/usr/bin/env python3
"""A long day of a fleet: 16 rovers and a lander as `mars agent` processes over a real
mosquitto for 10 minutes of simulated time (--minutes; a tick is one step of the team's
schedule, in which every agent whose next step is free acts, and lasts --tick-seconds, 5 s by
default, on Control's clock: the 64-goal plan has a makespan of 103 ticks), with random failures
(--no-effect, --event-rate), and faults at these simulated seconds of a 10-minute day:

   60 s  rover-03 killed (SIGKILL);   20 s later (wall) started again (a new life)
  150 s  the broker restarted (SIGTERM: it saves its state, persistence on)
  240 s  rover-07 cut off for --partition-seconds: a TCP proxy between it and the broker
         stops passing bytes both ways (a network that goes silent, sockets open)
  330 s  rover-11 stopped (SIGTERM: a clean leave); 15 s later started again
  420 s  a second rover-05 started while rover-05 runs (must be refused, exit 37)
  480 s  the broker killed (SIGKILL: what it did not save is lost) and started again
  540 s  rover-01 (the first party, the lead of the first plan) killed; 15 s later again

The problem is generated (seeded) like bench/fleet.py's, with --goals goals so that the
team's plan lasts about the day. Reported: messages sent and received per party (each
agent's own count when it stops, and what an observer of our own saw on the wire: every
message of the team, with its session), second copies, gaps (ids of a life never seen on
the wire), the resident memory of every process over time (/proc/PID/status), how each
fault was handled (Control's log, the events file, the agents' stderr), and whether the
goal was reached. Figures go to bench/results/fleet_day.{txt,json} and fleet_day_rss.tsv.

  python3 bench/fleet_day.py                       # about 12 minutes
  python3 bench/fleet_day.py --tick-seconds 2      # the same faults at the same ticks, faster

A bench, not a test: it reports what it sees and says which goals are not met.
Standard library only (tests/fuzz/mqtt_lite.py for the observer).
"""
import argparse
import collections
import json
import os
import random
import re
import shutil
import signal
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tests" / "fuzz"))
import mqtt_lite  # noqa: E402

DOMAIN = ROOT / "domains/mars/domain.pddl"
TEAM = "day"


def rover_names(n):
    return [f"rover-{i + 1:02d}" for i in range(n)]


def day_problem(n, goals, seed):
    """bench/fleet.py's map (a random spanning tree of 2n+2 waypoints plus n roads, three
    waypoints see each landing site), with `goals` rock and soil samples to report."""
    rng = random.Random(seed * 7919 + n)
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
    k = min(len(w), (goals + 1) // 2)
    rocks, soils = rng.sample(w, k), rng.sample(w, k)
    wanted = sorted(rng.sample([("rock", p) for p in rocks] + [("soil", p) for p in soils], goals))
    r = rover_names(n)
    lines = [f"; bench/fleet_day.py: {n} rovers, {len(w)} waypoints, {goals} goals, seed {seed}.",
             f"(define (problem mars-day-{n})", "  (:domain mars)", "  (:objects",
             "    " + " ".join(r) + " - rover", "    " + " ".join(f"{x}-store" for x in r) + " - store",
             "    lander-l - lander", "    dust-storm - storm", "    " + " ".join(w) + " - waypoint)",
             "  (:init"]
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


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def rss_kb(pid):
    try:
        for line in Path(f"/proc/{pid}/status").read_text().splitlines():
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    except OSError:
        return None
    return None


class Broker:
    """mosquitto on a free loopback port with persistence in `folder`: restart() keeps what
    it saved, kill() loses what it had not saved yet."""

    def __init__(self, binary, folder):
        self.binary, self.folder, self.port = binary, folder, free_port()
        text = (f"listener {self.port} 127.0.0.1\nallow_anonymous true\nset_tcp_nodelay true\n"
                f"persistence true\npersistence_location {folder}/\nmax_queued_messages 10000\n"
                "persistent_client_expiration 1h\n")
        if os.geteuid() == 0:
            text += "user root\n"
        (folder / "mosquitto.conf").write_text(text)
        self.log = open(folder / "mosquitto.log", "a")
        self.url = f"mqtt://127.0.0.1:{self.port}"
        self.start()

    def start(self):
        self.proc = subprocess.Popen([self.binary, "-c", str(self.folder / "mosquitto.conf")],
                                     stdout=self.log, stderr=self.log)
        deadline = time.monotonic() + 5
        while True:
            try:
                socket.create_connection(("127.0.0.1", self.port), timeout=0.2).close()
                return
            except OSError:
                if self.proc.poll() is not None or time.monotonic() > deadline:
                    raise SystemExit(f"mosquitto did not start: {self.folder / 'mosquitto.log'}")
                time.sleep(0.02)

    def stop(self, sig=signal.SIGTERM):
        self.proc.send_signal(sig)
        try:
            self.proc.wait(10)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()


class Proxy:
    """A TCP proxy on a free port to the broker. While `cut` is set it passes nothing either
    way and reads nothing (the bytes wait in the kernel, as on a network that went silent);
    a side that closes closes the other once the cut is over."""

    def __init__(self, target_port):
        self.target = target_port
        self.cut = threading.Event()
        self.server = socket.socket()
        self.server.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        self.server.bind(("127.0.0.1", 0))
        self.server.listen(16)
        self.port = self.server.getsockname()[1]
        self.connections = 0
        threading.Thread(target=self._accept, daemon=True).start()

    def _accept(self):
        while True:
            try:
                client, _ = self.server.accept()
            except OSError:
                return
            try:
                upstream = socket.create_connection(("127.0.0.1", self.target), timeout=5)
            except OSError:
                client.close()
                continue
            self.connections += 1
            for a, b in ((client, upstream), (upstream, client)):
                threading.Thread(target=self._pump, args=(a, b), daemon=True).start()

    def _pump(self, src, dst):
        src.settimeout(0.2)
        while True:
            if self.cut.is_set():
                time.sleep(0.05)
                continue
            try:
                data = src.recv(65536)
            except socket.timeout:
                continue
            except OSError:
                data = b""
            if not data:
                for s in (src, dst):
                    try:
                        s.shutdown(socket.SHUT_RDWR)
                    except OSError:
                        pass
                    s.close()
                return
            try:
                dst.sendall(data)
            except OSError:
                return


class Observer(threading.Thread):
    """Every message of the team as the broker delivers it, with its session: a lite MQTT
    client with a persistent session (the broker queues for it while it reconnects). When the
    connection goes (a broker restart) it connects and subscribes again, and notes the window
    it was away: what a SIGKILLed broker had queued for it is lost with the broker, and the
    report counts ids unseen in such a window apart from gaps."""

    def __init__(self, port):
        super().__init__(daemon=True)
        self.port = port
        self.lock = threading.Lock()
        self.records = []   # (monotonic, topic, payload dict or None)
        self.tick = -1      # the last tick Control announced
        self.reconnects = 0  # connected and subscribed again after a loss
        self.away = []      # (monotonic from, monotonic to) while not subscribed
        self.away_since = None
        self.subscribed = threading.Event()
        self.stop_flag = False

    def run(self):
        while not self.stop_flag:
            try:
                c = mqtt_lite.Client(self.port, "bench-observer", clean=False)
                c.subscribe(f"mars/{TEAM}/#")
                with self.lock:
                    if self.away_since is not None:
                        self.away.append((self.away_since, time.monotonic()))
                        self.away_since = None
                        self.reconnects += 1
                self.subscribed.set()
                for topic, payload in c.messages(1e9, stop=lambda: self.stop_flag):
                    try:
                        body = json.loads(payload)
                    except ValueError:
                        body = None
                    with self.lock:
                        self.records.append((time.monotonic(), topic, body))
                        if isinstance(body, dict) and body.get("kind") == "tick" and "/to/" in topic:
                            self.tick = max(self.tick, body.get("tick", -1))
                c.close()
            except (OSError, ConnectionError):
                with self.lock:
                    if self.away_since is None:
                        self.away_since = time.monotonic()
                self.subscribed.clear()
                time.sleep(0.2)

    def is_away(self):
        return not self.subscribed.is_set()


class Party:
    """One `mars agent` life: its process, its stderr file."""

    def __init__(self, mars, name, url, agents, problem, folder, life):
        self.name, self.life = name, life
        self.err_path = folder / f"{name}.{life}.err"
        self.err = open(self.err_path, "w")
        self.proc = subprocess.Popen(
            [mars, "agent", "--broker", url, "--team", TEAM, "--name", name, f"--agents={agents}",
             "--help-timeout", "5", str(DOMAIN), str(problem)],
            stdout=subprocess.DEVNULL, stderr=self.err)
        self.started = time.monotonic()


def summarize_wire(records, away=()):
    """Per sender and life: messages seen, copies, gaps; per party: what reached it. An id
    never seen whose neighbours on the wire came on either side of a window in which the
    observer was away (`away`: (from, to)) is counted as `unseen_while_away`, not as a gap:
    the observer cannot tell it from a message queued for it by a broker that was then
    SIGKILLed."""
    per_life = collections.defaultdict(list)   # (from, session) -> [(n, monotonic)]
    to_party = collections.Counter()
    heartbeats = collections.defaultdict(list)  # name -> [monotonic]
    for at, topic, body in records:
        levels = topic.split("/")
        if len(levels) == 5 and levels[4] == "alive":
            heartbeats[levels[3]].append(at)
        if not isinstance(body, dict) or len(levels) != 6 or levels[4] != "to":
            continue
        m = re.fullmatch(r"(.+)#(\d+)", str(body.get("id", "")))
        if not m:
            continue
        per_life[(body.get("from"), body.get("session"))].append((int(m.group(2)), at))
        to_party[levels[5]] += 1
    lives = {}
    for (sender, session), seen_at in per_life.items():
        seen = collections.Counter(n for n, _ in seen_at)
        first_at = {}
        for n, at in seen_at:
            first_at.setdefault(n, at)
        highest = max(seen)
        gaps, unseen_away = [], []
        for k in range(1, highest + 1):
            if k in seen:
                continue
            before = max((first_at[n] for n in first_at if n < k), default=float("-inf"))
            after_ = min((first_at[n] for n in first_at if n > k), default=float("inf"))
            if any(a < after_ and b > before for a, b in away):
                unseen_away.append(k)
            else:
                gaps.append(k)
        lives[f"{sender}@{session}"] = {"sender": sender, "messages": len(seen), "highest": highest,
                                        "copies": sum(v - 1 for v in seen.values()),
                                        "gaps": len(gaps), "missing": gaps[:20],
                                        "unseen_while_away": len(unseen_away),
                                        "unseen_ids": unseen_away[:20]}
    return lives, to_party, heartbeats


def silences(times, bound=3.0):
    """Stretches longer than `bound` seconds without a heartbeat: (start, length)."""
    out = []
    for a, b in zip(times, times[1:]):
        if b - a > bound:
            out.append((a, b - a))
    return out


def parse_counts(text):
    m = re.search(r"messages: sent (\d+), received (\d+), second copies dropped (\d+), ignored: "
                  r"(\d+) forged, (\d+) from strangers, (\d+) malformed; reconnected (\d+) times", text)
    if not m:
        return None
    keys = ["sent", "received", "duplicates", "forged", "outsiders", "malformed", "reconnects"]
    return dict(zip(keys, map(int, m.groups())))


def slope_kb_per_min(samples):
    """Least squares over the samples after the first fifth (the plan and T' are built)."""
    if len(samples) < 5:
        return None
    xs = samples[len(samples) // 5:]
    t = [x[0] / 60 for x in xs]
    v = [x[1] for x in xs]
    mt, mv = sum(t) / len(t), sum(v) / len(v)
    den = sum((a - mt) ** 2 for a in t)
    return sum((a - mt) * (b - mv) for a, b in zip(t, v)) / den if den else None


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--mars", default=str(ROOT / "build" / "cli" / "mars"))
    ap.add_argument("--mosquitto", default=shutil.which("mosquitto") or "/usr/sbin/mosquitto")
    ap.add_argument("--rovers", type=int, default=16)
    ap.add_argument("--goals", type=int, default=64, help="about 5 actions each")
    ap.add_argument("--minutes", type=float, default=10, help="simulated time of the day")
    ap.add_argument("--tick-seconds", type=float, default=5.0, help="simulated (and wall) seconds a tick")
    ap.add_argument("--partition-seconds", type=float, default=25)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--no-effect", type=float, default=0.03)
    ap.add_argument("--event-rate", type=float, default=0.03)
    ap.add_argument("--keep", type=Path, default=None, help="keep the run's files here")
    ap.add_argument("--output", type=Path, default=ROOT / "bench" / "results" / "fleet_day")
    args = ap.parse_args()
    folder = args.keep or Path(f"/tmp/mars-fleet-day-{os.getpid()}")
    shutil.rmtree(folder, ignore_errors=True)
    folder.mkdir(parents=True)
    ticks = int(args.minutes * 60 / args.tick_seconds)
    rovers = rover_names(args.rovers)
    names = rovers + ["lander-l"]
    agents = ",".join(names)
    problem = folder / "day.pddl"
    problem.write_text(day_problem(args.rovers, args.goals, args.seed))
    plan = subprocess.run([args.mars, "-q", "plan", str(DOMAIN), str(problem), "-o", str(folder / "plan.json")],
                          capture_output=True, text=True)
    plan_steps = len(json.loads((folder / "plan.json").read_text())["plan"]) if plan.returncode == 0 else None
    load_start = os.getloadavg()

    broker = Broker(args.mosquitto, folder)
    proxy = Proxy(broker.port)
    observer = Observer(broker.port)
    observer.start()
    if not observer.subscribed.wait(10):
        raise SystemExit("the observer could not subscribe to the broker")
    partitioned = rovers[6 % len(rovers)]
    url_of = {n: (f"mqtt://127.0.0.1:{proxy.port}" if n == partitioned else broker.url) for n in names}
    parties, lives = {}, collections.Counter()

    def start_party(name):
        lives[name] += 1
        parties.setdefault(name, []).append(
            Party(args.mars, name, url_of[name], agents, problem, folder, lives[name]))

    for n in names:
        start_party(n)
    control_err = open(folder / "control.err", "w")
    control_out = folder / "control.out"
    control = subprocess.Popen(
        [args.mars, "simulate", str(DOMAIN), str(problem), f"--agents={agents}", "--broker", broker.url,
         "--team", TEAM, "--tick-seconds", str(args.tick_seconds), "--max-ticks", str(ticks * 3),
         "--seed", str(args.seed), "--no-effect", str(args.no_effect), "--event-rate", str(args.event_rate),
         "--events", str(folder / "events.jsonl"), "--wait-agents", "120", "--reply-timeout", "120",
         "--help-timeout", "5"],
        stdout=open(control_out, "w"), stderr=control_err)
    start = time.monotonic()

    faults = []  # what was done, when (tick, wall seconds since start), and what followed
    rss = []     # (seconds, process label, kB)
    duplicate = {}

    def fault(tick, what):
        faults.append({"tick": tick, "at_s": round(time.monotonic() - start, 1), "what": what})
        print(f"[{time.monotonic() - start:7.1f} s, tick {tick}] {what}", file=sys.stderr, flush=True)

    # The faults at the same fractions of any day (the docstring's seconds are for 10
    # minutes), as ticks; on rovers picked by position so that a smaller fleet has them too.
    at = lambda second: int(second * args.minutes / 10 / args.tick_seconds)  # noqa: E731
    pick = lambda k: rovers[k % len(rovers)]  # noqa: E731
    killed, stopped, doubled, lead = pick(2), pick(10), pick(4), rovers[0]
    # A restart comes a while after its kill on the wall clock, as a supervisor's would: not
    # at a tick (Control, with no plan without the gone party, waits for it: no tick comes).
    later = []  # (wall time, what, act)

    def after(seconds, what, act):
        return lambda: later.append((time.monotonic() + seconds * args.minutes / 10, what, act))

    timeline = [
        (at(60), f"kill {killed} (SIGKILL)", lambda: (parties[killed][-1].proc.kill(),
                                                      after(20, f"start {killed} again",
                                                            lambda: start_party(killed))())),
        (at(150), "restart the broker (SIGTERM, then start)", lambda: (broker.stop(), broker.start())),
        (at(240), f"cut {partitioned} off for {args.partition_seconds:.0f} s (proxy)", lambda: proxy.cut.set()),
        (at(330), f"stop {stopped} (SIGTERM: a clean leave)",
         lambda: (parties[stopped][-1].proc.terminate(),
                  after(15, f"start {stopped} again", lambda: start_party(stopped))())),
        (at(420), f"start a second {doubled}", lambda: duplicate.update(
            party=Party(args.mars, doubled, broker.url, agents, problem, folder, "duplicate"))),
        (at(480), "kill the broker (SIGKILL), then start it", lambda: (broker.stop(signal.SIGKILL), broker.start())),
        (at(540), f"kill {lead} (SIGKILL)", lambda: (parties[lead][-1].proc.kill(),
                                                     after(15, f"start {lead} again",
                                                           lambda: start_party(lead))())),
    ]
    next_fault, heal_at, last_tick, last_progress, hang = 0, None, -1, time.monotonic(), None
    next_sample = 0.0
    while control.poll() is None:
        time.sleep(0.1)
        now = time.monotonic() - start
        tick = observer.tick
        # Progress is a new tick on the wire; while the observer is away it sees none, which
        # says nothing about Control: the watchdog counts only time the observer is there.
        if tick != last_tick or observer.is_away():
            last_tick, last_progress = tick, time.monotonic()
        if time.monotonic() - last_progress > 180:
            hang = f"no tick on the wire for 180 s after tick {tick} (the observer subscribed all along)"
            control.send_signal(signal.SIGTERM)
            break
        while next_fault < len(timeline) and tick >= timeline[next_fault][0]:
            t, what, act = timeline[next_fault]
            fault(tick, what)
            act()
            if what.startswith(f"cut {partitioned}"):
                heal_at = time.monotonic() + args.partition_seconds
            next_fault += 1
        for due in [d for d in later if time.monotonic() >= d[0]]:
            later.remove(due)
            fault(tick, due[1])
            due[2]()
        if heal_at and time.monotonic() >= heal_at:
            proxy.cut.clear()
            heal_at = None
            fault(tick, f"{partitioned}'s network back (proxy passes again)")
        if now >= next_sample:
            next_sample = now + 5
            procs = [("control", control.pid), ("broker", broker.proc.pid)]
            for n, ls in parties.items():
                for p in ls:
                    if p.proc.poll() is None:
                        procs.append((f"{n}#{p.life}", p.proc.pid))
            for label, pid in procs:
                kb = rss_kb(pid)
                if kb is not None:
                    rss.append((round(now, 1), label, kb))
        if "party" in duplicate and duplicate["party"].proc.poll() is not None and "exit" not in duplicate:
            duplicate["exit"] = duplicate["party"].proc.returncode
            duplicate["after_s"] = round(time.monotonic() - duplicate["party"].started, 1)
            fault(tick, f"the second {doubled} exited {duplicate['exit']} after {duplicate['after_s']} s")
    try:
        control.wait(60)
    except subprocess.TimeoutExpired:
        control.kill()
    wall = time.monotonic() - start
    for ls in parties.values():
        for p in ls:
            if p.proc.poll() is None:
                try:
                    p.proc.wait(15)
                except subprocess.TimeoutExpired:
                    p.proc.terminate()
                    p.proc.wait(10)
    time.sleep(1)
    observer.stop_flag = True
    broker.stop()
    load_end = os.getloadavg()

    # --- what happened ---
    summary = {}
    try:
        summary = json.loads(control_out.read_text())
    except ValueError:
        pass
    control_log = (folder / "control.err").read_text(errors="replace")
    with observer.lock:
        records = list(observer.records)
        away = list(observer.away)
    wire_lives, to_party, heartbeats = summarize_wire(records, away)
    events = []
    if (folder / "events.jsonl").exists():
        events = [json.loads(l) for l in (folder / "events.jsonl").read_text().splitlines() if l.strip()]
    # Control's requests for a plan because the team changed: a party lost ("lost"), back
    # or restarted ("rejoin"); docs/messages.md, "Restarts".
    replans = [{"tick": m["tick"], "to": m["to"],
                "reason": f'{m["body"].get("reason")}: {m["body"].get("what", "")}'} for m in events
               if m["kind"] == "replan-request" and m["from"] == "control"
               and m["body"].get("reason") in ("lost", "rejoin")]
    per_party = {}
    for n, ls in sorted(parties.items()):
        per_party[n] = []
        for p in ls:
            text = p.err_path.read_text(errors="replace")
            per_party[n].append({"life": p.life, "exit": p.proc.returncode, "counts": parse_counts(text),
                                 "cut_off": text.count("(cut off?)"), "back": text.count("in touch with"),
                                 "lost_broker": text.count("lost the MQTT broker")})
    if "party" in duplicate:
        duplicate["message"] = next((l for l in duplicate["party"].err_path.read_text(errors="replace")
                                     .splitlines() if "taken" in l), "")
    rss_by = collections.defaultdict(list)
    for at, label, kb in rss:
        rss_by[label].append((at, kb))
    memory = {}
    for label, samples in sorted(rss_by.items()):
        memory[label] = {"first_kb": samples[0][1], "max_kb": max(s[1] for s in samples),
                         "last_kb": samples[-1][1], "samples": len(samples),
                         "slope_kb_per_min": slope_kb_per_min(samples)}
    partition_silence = [s for s in silences(heartbeats.get(partitioned, [])) if s[1] > 3]
    result = {"args": vars(args) | {"keep": str(args.keep), "output": str(args.output)},
              "plan_steps_at_start": plan_steps, "wall_s": round(wall, 1), "hang": hang,
              "control_exit": control.returncode, "status": summary.get("status"),
              "reason": summary.get("reason"), "ticks": summary.get("ticks"),
              "failures": summary.get("failures"), "fixed_by": summary.get("fixed_by"),
              "plans_made": summary.get("plans_made"), "control_messages": summary.get("broker_messages"),
              "faults": faults, "replans_for_the_team": replans, "duplicate": {k: v for k, v in duplicate.items() if k != "party"},
              "parties": per_party, "wire": {"lives": wire_lives, "to": dict(to_party),
                                             "observer_reconnects": observer.reconnects,
                                             "observer_away_s": [[round(a - start, 1), round(b - a, 2)]
                                                                 for a, b in away]},
              "partition_heartbeat_silences_s": [round(s[1], 1) for s in partition_silence],
              "memory": memory, "control_log": [l for l in control_log.splitlines() if "control:" in l][:200],
              "load": {"start": load_start, "end": load_end}}

    # --- the report ---
    out = [f"# python3 bench/fleet_day.py {' '.join(sys.argv[1:])}".rstrip(),
           f"# finished {time.strftime('%Y-%m-%d %H:%M')}, {os.cpu_count()} CPUs, load average at start "
           f"{load_start[0]:.1f} {load_start[1]:.1f} {load_start[2]:.1f}, at end {load_end[0]:.1f} "
           f"{load_end[1]:.1f} {load_end[2]:.1f}",
           f"# {args.rovers} rovers and a lander, {args.goals} goals (first plan: {plan_steps} steps), "
           f"{args.minutes} simulated minutes ({ticks} ticks of {args.tick_seconds} s), seed {args.seed}, "
           f"--no-effect {args.no_effect}, "
           f"--event-rate {args.event_rate}",
           "",
           f"outcome: {summary.get('status')} after {summary.get('ticks')} ticks, {wall:.0f} s wall; "
           f"control exit {control.returncode}{'; HANG: ' + hang if hang else ''}",
           f"reason: {summary.get('reason', '-')}",
           f"failures: {summary.get('failures')} fixed by {json.dumps(summary.get('fixed_by'))}; plans made "
           f"{summary.get('plans_made')}",
           f"Control's transport: {json.dumps(summary.get('broker_messages'))}",
           "", "## faults and what followed", ""]
    for f in faults:
        out.append(f"- tick {f['tick']} ({f['at_s']} s): {f['what']}")
    out.append("")
    for r in replans:
        out.append(f"- Control asked {r['to']} for a new plan at tick {r['tick']}: {r['reason']}")
    for line in result["control_log"]:
        if "is gone at tick" in line or "late" in line or "is back" in line or "restarted" in line:
            out.append(f"- {line.strip()}")
    if duplicate:
        out.append(f"- the second {doubled}: exit {duplicate.get('exit')} after {duplicate.get('after_s')} s: "
                   f"{duplicate.get('message', '').strip()}")
    out.append(f"- {partitioned}'s heartbeats, as the observer saw them: silent for "
               f"{result['partition_heartbeat_silences_s']} s")
    out += ["", "## messages per party (its own count when it stopped; killed lives have none)", "",
            "| party | life | exit | sent | received | copies dropped | forged | strangers | malformed | reconnects |",
            "|---|---|---|---|---|---|---|---|---|---|"]
    for n, ls in per_party.items():
        for p in ls:
            c = p["counts"] or {}
            out.append(f"| {n} | {p['life']} | {p['exit']} | {c.get('sent', '-')} | {c.get('received', '-')} "
                       f"| {c.get('duplicates', '-')} | {c.get('forged', '-')} | {c.get('outsiders', '-')} "
                       f"| {c.get('malformed', '-')} | {c.get('reconnects', '-')} |")
    total_gaps = sum(v["gaps"] for v in wire_lives.values())
    total_copies = sum(v["copies"] for v in wire_lives.values())
    total_away = sum(v["unseen_while_away"] for v in wire_lives.values())
    windows = ", ".join(f"{w[1]} s at {w[0]} s" for w in result["wire"]["observer_away_s"]) or "none"
    out += ["", f"## on the wire (the observer: {sum(v['messages'] for v in wire_lives.values())} messages of "
            f"{len(wire_lives)} lives, reconnected {observer.reconnects} times)", "",
            f"the observer was away (not subscribed) for: {windows}",
            f"second copies on the wire: {total_copies}; ids never seen (gaps): {total_gaps}; ids unseen "
            f"while the observer was away (not counted as gaps: it cannot tell them from what a killed "
            f"broker had queued for it): {total_away}", ""]
    for key, v in sorted(wire_lives.items()):
        if v["gaps"] or v["copies"] or v["unseen_while_away"]:
            out.append(f"- {key}: {v['messages']} messages up to #{v['highest']}, {v['copies']} copies, "
                       f"{v['gaps']} gaps {v['missing']}, {v['unseen_while_away']} unseen while away "
                       f"{v['unseen_ids']}")
    out += ["", "## resident memory (kB; slope over the last four fifths)", "",
            "| process | first | max | last | kB/min | samples |", "|---|---|---|---|---|---|"]
    for label, m in memory.items():
        slope = m["slope_kb_per_min"]
        out.append(f"| {label} | {m['first_kb']} | {m['max_kb']} | {m['last_kb']} | "
                   f"{'-' if slope is None else f'{slope:.0f}'} | {m['samples']} |")
    text = "\n".join(out) + "\n"
    print(text, end="")
    args.output.parent.mkdir(parents=True, exist_ok=True)
    args.output.with_suffix(".txt").write_text(text)
    args.output.with_suffix(".json").write_text(json.dumps(result, indent=1) + "\n")
    with open(args.output.parent / (args.output.name + "_rss.tsv"), "w") as f:
        f.write("seconds\tprocess\trss_kb\n")
        for at, label, kb in rss:
            f.write(f"{at}\t{label}\t{kb}\n")
    return 0 if summary.get("status") == "goal-reached" and not hang else 1


if __name__ == "__main__":
    sys.exit(main())
