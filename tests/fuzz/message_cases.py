"""Hostile messages for the whole-command harness (tests/fuzz/commands.py --broker-cases).

A broker of our own; for each case either
  - a `mars agent` is started and sent the messages of a real run (Control's events file
    of `mars simulate` on the team problem), those addressed to it, in their order, some
    of them mutated, then the run's `stop`; or
  - `mars simulate --broker --spawn` runs the team while mutated copies of the run's
    messages are published to Control and to all.
Each process must end with a documented exit code (the agent after the stop, or SIGTERM),
never 32, a signal, a sanitizer report or a hang.
"""
import json
import os
import random
import signal
import socket
import subprocess
import tempfile
import time
from pathlib import Path

import mqtt_lite
import mutate

TEAM = "rover-a,rover-b,lander-l"


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Session:
    def __init__(self, mars, base, folder):
        self.mars = str(mars)
        self.base = base
        self.folder = Path(folder)
        self.folder.mkdir(parents=True, exist_ok=True)
        events = self.folder / "events.jsonl"
        subprocess.run([self.mars, "-q", "simulate", str(base["mars.domain"]), str(base["team"]),
                        "--agents", TEAM, "--scenario", str(base["team-scenario"]), "--events",
                        str(events)], check=True, capture_output=True, timeout=300)
        self.events = [json.loads(line) for line in events.read_text().splitlines()]
        for m in self.events:
            m.get("body", {}).pop("time", None)
        self.port = free_port()
        cfg = self.folder / "mosquitto.conf"
        text = f"listener {self.port} 127.0.0.1\nallow_anonymous true\nset_tcp_nodelay true\n"
        if os.geteuid() == 0:
            text += "user root\n"
        cfg.write_text(text)
        self.log = open(self.folder / "mosquitto.log", "w")
        binary = "mosquitto" if subprocess.run(["which", "mosquitto"], capture_output=True).returncode == 0 \
            else "/usr/sbin/mosquitto"
        self.broker = subprocess.Popen([binary, "-c", str(cfg)], stdout=self.log, stderr=self.log)
        deadline = time.monotonic() + 5
        while True:
            try:
                socket.create_connection(("127.0.0.1", self.port), timeout=0.2).close()
                break
            except OSError:
                if time.monotonic() > deadline:
                    raise SystemExit("mosquitto did not start")
                time.sleep(0.02)
        self.url = f"mqtt://127.0.0.1:{self.port}"

    def close(self):
        self.broker.terminate()
        self.broker.wait(10)
        self.log.close()

    def _payload(self, message, rng):
        message = dict(message, session="f" * 16)  # one life of each sender: the replayed run's
        data = json.dumps(message).encode()
        if rng.random() < 0.35:
            data, _ = mutate.mutate("json", data, rng)
        return data

    def _publish(self, client, team, message, rng):
        to = message.get("to", "all")
        if rng.random() < 0.05:
            to = rng.choice(["all", "rover-a", "rover-b", "lander-l", "control", "nobody"])
        # Under the sender's name (the broker's ACL would bind it; this one takes anyone),
        # now and then under another's: a forgery the receiving transport must drop.
        sender = message.get("from", "x")
        sender = "control" if sender == "world" else sender
        if rng.random() < 0.05:
            sender = rng.choice(["control", "rover-a", "rover-b", "lander-l", "eve"])
        topic = f"mars/{team}/from/{sender}/to/{to}"
        if rng.random() < 0.02:
            topic = f"mars/{team}/from/{sender}/" + rng.choice(["presence", "alive"])
        client.publish(topic, self._payload(message, rng), retain=False)

    def _finish(self, proc, stderr_file, case, what, keep, timeout, deadline_s):
        problems = []
        try:
            code = proc.wait(deadline_s)
        except subprocess.TimeoutExpired:
            proc.send_signal(signal.SIGTERM)
            try:
                code = proc.wait(min(timeout, 20))
            except subprocess.TimeoutExpired:
                proc.kill()
                code = proc.wait()
                problems.append("hang: no exit within 20 s of SIGTERM")
        stderr = Path(stderr_file).read_bytes()
        if code < 0 and not problems:
            problems.append(f"signal {signal.Signals(-code).name}")
        elif code == 32:
            problems.append("exit 32 (internal error)")
        elif code not in (0, 12, 31, 35):
            problems.append(f"exit {code}")
        if b"Sanitizer" in stderr or b"runtime error:" in stderr:
            problems.append("sanitizer report")
        r = {"case": case, "recipe": what, "exit": code, "problems": problems, "mutated": {}}
        if problems:
            d = keep / f"case-{case}"
            d.mkdir(parents=True, exist_ok=True)
            (d / "stderr").write_bytes(stderr)
            r["stderr"] = stderr.decode("utf-8", "replace")[-2000:]
        return r

    def run_case(self, seed, case, timeout, keep):
        rng = random.Random(f"{seed}:{case}:messages")
        team = f"fz{seed}-{case}"
        d = str(self.base["mars.domain"]), str(self.base["team"])
        with tempfile.TemporaryDirectory() as tmp:
            stderr_file = Path(tmp) / "stderr"
            client = mqtt_lite.Client(self.port, f"fuzz-{team}")
            try:
                if rng.random() < 0.7:
                    return self._agent_case(rng, case, team, d, client, stderr_file, keep, timeout)
                return self._control_case(rng, case, team, d, client, stderr_file, keep, timeout, tmp)
            finally:
                client.close()

    def _agent_case(self, rng, case, team, d, client, stderr_file, keep, timeout):
        name = rng.choice(TEAM.split(","))
        with open(stderr_file, "wb") as err:
            proc = subprocess.Popen([self.mars, "agent", "--broker", self.url, "--team", team, "--name",
                                     name, "--agents", TEAM, "--help-timeout", "1", *d],
                                    stdout=subprocess.DEVNULL, stderr=err)
        client.subscribe(f"mars/{team}/from/{name}/presence")
        up = any(b'"up"' in payload for _, payload in client.messages(15))
        if up:
            for m in self.events:
                if m.get("from") != name and m.get("to") in (name, "all"):
                    self._publish(client, team, m, rng)
                    time.sleep(0.01)
        return self._finish(proc, stderr_file, case, "agent-messages", keep, timeout, 15)

    def _control_case(self, rng, case, team, d, client, stderr_file, keep, timeout, tmp):
        with open(stderr_file, "wb") as err:
            proc = subprocess.Popen([self.mars, "simulate", *d, "--agents", TEAM, "--scenario",
                                     str(self.base["team-scenario"]), "--broker", self.url, "--team",
                                     team, "--spawn", "--help-timeout", "1", "--reply-timeout", "10",
                                     "--wait-agents", "20", "--events", str(Path(tmp) / "e.jsonl")],
                                    stdout=subprocess.DEVNULL, stderr=err)
        to_control = [m for m in self.events if m.get("to") in ("control", "all")]
        deadline = time.monotonic() + 20
        while proc.poll() is None and time.monotonic() < deadline:
            self._publish(client, team, rng.choice(to_control), rng)
            time.sleep(0.05)
        return self._finish(proc, stderr_file, case, "control-messages", keep, timeout, timeout)
