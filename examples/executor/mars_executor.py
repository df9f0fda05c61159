#!/usr/bin/env python3
"""A reference executor for `mars run`: copy it for your robot.

mars dispatches each action to an executor and takes its outcome and what it senses
(docs/messages.md, "Executors outside mars", protocol version 1). This one keeps a world of
its own (pddl_world.py, a small PDDL simulator: not mars's code) and runs in it the actions
it is sent; on a robot, Robot.run would drive the robot and Robot.sense read its sensors.
It fails on command (a scenario, flags) and speaks both carriers:

  JSON lines on stdin/stdout:  mars run ... --executor-cmd "python3 mars_executor.py"
  MQTT (python3-paho-mqtt):    python3 mars_executor.py --broker mqtt://HOST:1883 --agent rover-a
                               with  mars run ... --executor-broker mqtt://HOST:1883

What it reports: when it runs every agent of the team, the whole world it sees ("world");
when it runs only some (one robot among several), the atoms of its agents (those naming
an agent or an object bound to it by a static two-place atom, like its store), the atoms
its actions and its scenario changed, and as false what mars believes of its agents that
is not so. The rest of the world it takes from what mars believes ("believed" in each
sense request): a robot knows itself, not the others.

Failures on command (each the first time it applies, or the first "times" times):
  --scenario FILE        mars's scenario format ({"events": [{"tick": 0, "no_effect": A},
                         {"tick": 0, "no_effect": A, "times": 3},
                         {"tick": 1, "set": ATOM, "value": false}, {"tick": 2, "remove": ATOM}]})
                         plus {"tick": T, "fail": A}, {"tick": T, "late": true},
                         {"tick": T, "malformed": true} and {"tick": T, "die": true}
  --no-effect A / --fail A          the first run of action A does nothing / fails
  --no-effect-rate P --seed N       each action does nothing with probability P
  --stale-world                     each outcome reports the whole world as it was before the
                                    action ran (a snapshot taken at dispatch)
  --late-at-tick T --late-by S      the first dispatch at or after tick T is answered S
                                    seconds after its deadline (the action runs)
  --malformed-at-tick T             ... gets an answer that is not JSON (the action does not run)
  --die-at-tick T                   ... is not answered: the process exits (code 3)
At the end (mars's stop, or the end of its input) --world-out FILE gets its world as JSON.
"""

import argparse
import json
import os
import queue
import random
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from pddl_world import PddlError, World, atom_text, parse_atom  # noqa: E402

PROTOCOL_VERSION = 1


def log(text):
    print(f"[executor] {text}", file=sys.stderr, flush=True)


class Failures:
    """What goes wrong on command, each kind at most once per event or flag."""

    def __init__(self, args):
        self.events = []
        if args.scenario:
            data = json.loads(Path(args.scenario).read_text())
            for e in data.get("events", []):
                self.events.append(dict(e))
        for a in args.no_effect:
            self.events.append({"tick": 0, "no_effect": a})
        for a in args.fail:
            self.events.append({"tick": 0, "fail": a})
        for flag, kind in ((args.late_at_tick, "late"), (args.malformed_at_tick, "malformed"),
                           (args.die_at_tick, "die")):
            if flag is not None:
                self.events.append({"tick": flag, kind: True})
        self.rng = random.Random(args.seed)
        self.rate = args.no_effect_rate

    def world_changes(self, tick):
        """The scenario's atoms set at or before `tick`, not yet applied."""
        out = []
        for e in self.events:
            if e.get("used") or e["tick"] > tick:
                continue
            if "set" in e or "remove" in e:
                e["used"] = True
                out.append((parse_atom(e.get("set", e.get("remove"))),
                            "set" in e and bool(e.get("value", False))))
        return out

    def take(self, kind, tick, action):
        """Whether a `kind` failure applies to `action` dispatched at `tick` (used up if so)."""
        for e in self.events:
            if e.get("used") or kind not in e or e["tick"] > tick:
                continue
            if e[kind] is True or parse_atom(e[kind]) == parse_atom(action):
                # {"times": N}: the first N runs from the tick on (a broken actuator).
                e["times"] = e.get("times", 1) - 1
                e["used"] = e["times"] <= 0
                return e
        return None

    def random_no_effect(self):
        return self.rate > 0 and self.rng.random() < self.rate


class Robot:
    """The robots this process runs, in a world of their own."""

    def __init__(self, args, hello):
        domain = Path(args.domain or hello["domain"])
        problem = Path(args.problem or hello["problem"])
        self.world = World(domain.read_text(), problem.read_text(), str(domain), str(problem))
        self.agents = [] if args.sensor else (args.agent or list(hello.get("agents", [])))
        team = hello.get("team", self.agents)
        whole = set(team) <= set(self.agents) and not args.sensor
        self.whole = args.sense == "world" or (args.sense is None and whole)
        # An agent's objects: itself and what a static two-place atom binds to it (its store,
        # its camera).
        self.mine = set(self.agents)
        for atom in self.world.state:
            if atom[0] in self.world.static and len(atom) == 3 and (set(atom[1:]) & set(self.agents)):
                self.mine |= set(atom[1:])
        self.changed = set()  # atoms changed here since the last report
        # Its agents' atoms that were ever true here: mars may believe any of them still, so
        # each report says which are false now (an earlier report may have come too late).
        self.seen_true = {a for a in self.world.state if self.owned(a)}

    def owned(self, atom):
        return bool(self.mine.intersection(atom[1:]))

    def take_believed(self, believed):
        """The part of the world it does not sense itself, as mars believes it."""
        if self.whole:
            return
        others = {parse_atom(a) for a in believed}
        self.world.state = {a for a in self.world.state if self.owned(a)} | {
            a for a in others if not self.owned(a)}

    def set_atom(self, atom, value):
        if (atom in self.world.state) != value:
            self.changed.add(atom)
        self.world.set_atom(atom, value)

    def run(self, action):
        """Runs `action` (on a robot: drive it, wait until done). (changed, None) or (None, why)."""
        changed, why = self.world.run(action)
        if changed is not None:
            self.changed |= changed
        return changed, why

    def sense(self, believed=()):
        """What it reports: the whole world, or its own part and what changed."""
        state = self.world.state
        if self.whole:
            self.changed.clear()
            return {"world": sorted(atom_text(a) for a in state)}
        own = {a for a in state if self.owned(a)}
        self.seen_true |= own
        true = own | {a for a in self.changed if a in state}
        false = {a for a in self.changed if a not in state} | (self.seen_true - state)
        false |= {parse_atom(a) for a in believed if self.owned(parse_atom(a))} - state
        self.changed.clear()
        return {"true": sorted(atom_text(a) for a in true),
                "false": sorted(atom_text(a) for a in false)}


class Executor:
    """The protocol: one answer per request, failures on command on the way."""

    def __init__(self, args):
        self.args = args
        self.failures = Failures(args)
        self.robot = None

    def handle(self, message):
        """The answer to `message` as (answer, trouble): trouble is None, 'late', 'malformed'
        or 'die'; answer None when there is none to give."""
        kind = message.get("type")
        if kind == "hello":
            if self.robot is None:
                self.robot = Robot(self.args, message)
            log(f"ready for {', '.join(self.robot.agents) or 'no agent (a sensor)'}"
                f" ({'the whole world' if self.robot.whole else 'its own atoms'})")
            return {"type": "ready", "version": PROTOCOL_VERSION, "agents": self.robot.agents}, None
        if self.robot is None:
            return None, None
        tick = message.get("tick", 0)
        if kind == "sense":
            believed = message.get("believed", [])
            self.robot.take_believed(believed)
            for atom, value in self.failures.world_changes(tick):
                log(f"tick {tick}: {atom_text(atom)} becomes {'true' if value else 'false'}")
                self.robot.set_atom(atom, value)
            return {"type": "sensed", "id": message["id"], **self.robot.sense(believed)}, None
        if kind == "dispatch":
            return self.dispatch(message, tick)
        return None, None

    def dispatch(self, message, tick):
        action = message["action"]
        answer = {"type": "outcome", "id": message["id"], "agent": message["agent"],
                  "action": action}
        if self.failures.take("die", tick, action):
            return None, "die"
        if self.failures.take("malformed", tick, action):
            return None, "malformed"
        late = self.failures.take("late", tick, action)
        # --stale-world: the whole world as it was when the action began (what a robot that
        # reports a snapshot taken at dispatch would say; the protocol allows it).
        before = self.robot.sense() if self.args.stale_world and self.robot.whole else None
        if self.failures.take("no_effect", tick, action) or self.failures.random_no_effect():
            answer.update(outcome="no-effect", reason="it did nothing (on command)")
        elif (failed := self.failures.take("fail", tick, action)) is not None:
            answer.update(outcome="failed", reason=failed.get("reason", "it failed (on command)"))
        else:
            changed, why = self.robot.run(action)
            if changed is None:
                answer.update(outcome="failed", reason=why)
            else:
                answer.update(outcome="done")
        answer.update(before if before is not None else self.robot.sense())
        log(f"tick {tick}: {action}: {answer['outcome']}")
        return answer, ("late" if late else None)

    def write_world(self):
        if not self.args.world_out or self.robot is None:
            return
        out = {"agents": self.robot.agents,
               "atoms": sorted(atom_text(a) for a in self.robot.world.state),
               "goal_holds": self.robot.world.goal_holds()}
        tmp = Path(self.args.world_out + ".tmp")
        tmp.write_text(json.dumps(out, indent=1) + "\n")
        tmp.replace(self.args.world_out)


def serve(executor, receive, send):
    """Answers requests until mars stops the run or the input ends."""
    while True:
        message = receive()
        if message is None:
            return
        if message.get("type") == "stop":
            # The world first: whoever reads "stop" in the log finds the world written.
            executor.write_world()
            log(f"stop: {message.get('status')}")
            return
        answer, trouble = executor.handle(message)
        if trouble == "die":
            log(f"dies at tick {message.get('tick')}, on command")
            executor.write_world()
            os._exit(3)
        if trouble == "malformed":
            log(f"tick {message.get('tick')}: a malformed answer, on command")
            send(None, message)
            continue
        if trouble == "late":
            wait = message.get("deadline_s", 1) + executor.args.late_by
            log(f"tick {message.get('tick')}: answers {wait:g} s late, on command")
            time.sleep(wait)
        if answer is not None:
            send(answer, message)


def serve_stdio(executor):
    def receive():
        while True:
            line = sys.stdin.readline()
            if not line:
                return None
            if line.strip():
                return json.loads(line)

    def send(answer, _request):
        text = json.dumps(answer) if answer is not None else "this is not JSON {"
        sys.stdout.write(text + "\n")
        sys.stdout.flush()

    serve(executor, receive, send)


def serve_mqtt(executor, url, team, agents):
    import paho.mqtt.client as mqtt  # Debian: python3-paho-mqtt

    host, _, port = url.removeprefix("mqtt://").partition(":")
    inbox = queue.Queue()
    clients = {}

    def topic(agent, leaf):
        return f"mars/{team}/executor/{agent}/{leaf}"

    def make_client(agent):
        # One client per agent: each has its own last will, "down" on its presence topic.
        kwargs = {"client_id": f"mars-executor-{team}-{agent}-{os.getpid()}", "clean_session": True}
        if hasattr(mqtt, "CallbackAPIVersion"):  # paho 2
            client = mqtt.Client(mqtt.CallbackAPIVersion.VERSION1, **kwargs)
        else:
            client = mqtt.Client(**kwargs)
        client.will_set(topic(agent, "presence"), json.dumps({"status": "down"}), qos=1, retain=True)

        def on_connect(c, _userdata, _flags, rc):
            if rc == 0:
                c.subscribe(topic(agent, "in"), qos=1)

        def on_subscribe(c, *_):
            # Subscribed: whoever sees it up can send to it.
            c.publish(topic(agent, "presence"), json.dumps({"status": "up"}), qos=1, retain=True)

        def on_message(_c, _userdata, msg):
            try:
                inbox.put((agent, json.loads(msg.payload)))
            except ValueError:
                log(f"ignored a message that is not JSON on {msg.topic}")

        client.on_connect, client.on_subscribe, client.on_message = on_connect, on_subscribe, on_message
        client.connect(host, int(port or 1883), keepalive=5)
        client.loop_start()
        return client

    for agent in agents:
        clients[agent] = make_client(agent)

    # A request came on one agent's topic; its answer goes back on that agent's.
    came_on = [agents[0]]

    def receive():
        agent, message = inbox.get()
        came_on[0] = agent
        return message

    def send(answer, _request):
        text = json.dumps(answer) if answer is not None else "this is not JSON {"
        clients[came_on[0]].publish(topic(came_on[0], "out"), text, qos=1).wait_for_publish()

    try:
        serve(executor, receive, send)
    finally:
        for agent, client in clients.items():
            client.publish(topic(agent, "presence"), json.dumps({"status": "down"}), qos=1,
                           retain=True).wait_for_publish()
            client.disconnect()
            client.loop_stop()


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--agent", action="append", default=[],
                        help="an agent it runs actions for (repeat, or a,b); default: those mars names")
    parser.add_argument("--sensor", action="store_true", help="runs no action: only senses")
    parser.add_argument("--domain", help="the PDDL domain (default: the one mars names)")
    parser.add_argument("--problem", help="the PDDL problem (default: the one mars names)")
    parser.add_argument("--sense", choices=["own", "world"],
                        help="report its own atoms or the whole world (default: world when it "
                             "runs every agent of the team)")
    parser.add_argument("--scenario", help="failures on command (JSON, see above)")
    parser.add_argument("--no-effect", action="append", default=[], metavar="ACTION")
    parser.add_argument("--fail", action="append", default=[], metavar="ACTION")
    parser.add_argument("--no-effect-rate", type=float, default=0.0)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--stale-world", action="store_true",
                        help="report in each outcome the whole world as it was before the action")
    parser.add_argument("--late-at-tick", type=int)
    parser.add_argument("--late-by", type=float, default=1.0)
    parser.add_argument("--malformed-at-tick", type=int)
    parser.add_argument("--die-at-tick", type=int)
    parser.add_argument("--world-out", help="write its world here at the end (JSON)")
    parser.add_argument("--broker", help="mqtt://HOST:PORT: MQTT instead of stdin/stdout")
    parser.add_argument("--team", default="mars", help="the team's topic name (default mars)")
    args = parser.parse_args()
    args.agent = [a for group in args.agent for a in group.split(",") if a]
    executor = Executor(args)
    try:
        if args.broker:
            if not args.agent:
                parser.error("--broker needs --agent (the topics it listens on)")
            serve_mqtt(executor, args.broker, args.team, args.agent)
        else:
            serve_stdio(executor)
    except (PddlError, OSError, ValueError, KeyError) as e:
        log(f"error: {e}")
        executor.write_world()
        return 2
    executor.write_world()
    return 0


if __name__ == "__main__":
    sys.exit(main())
