#!/usr/bin/env python3
"""Repairs of a team acting at once, checked in the world they speak of.

For each problem (rovers, satellite, logistics00 p04-p08 by default) the team's plan is made
(`mars plan --agent-type ... --team-dir`) and every agent's T' built (`mars extend`). Then,
per seed, a world of the team acting at once: the steps before a random time of the schedule
done, and one agent ahead by a few of its own steps (when the plan's order allows it), then one
exogenous event of the domain's failure model (domains/<d>/failure-events.pddl) applied in
that world. Every agent with steps left asks `mars repair --done ...` (the steps done given,
as the execution loop gives them); every answer with actions is executed on the PDDL from the
observed world (`mars validate DOMAIN observed.pddl answer.plan`); a needs-help answer goes to
`mars assist` with the other agents' T's, and the continuation it gives is executed the same
way. An independent oracle says whether help exists: a breadth-first search (on the PDDL,
apart from mars) with each other agent's own actions for the fluents the answer asks for.

Printed per domain and in total: answers by status, answers with actions that are wrong in
the world (goal: 0), needs-help answers, how many an oracle helper exists for and how many
`mars assist` found a helper for (goal: every one the oracle finds), and how many of those
continuations hold in the world.

  python3 bench/team_repair.py                              # 5 problems x 3 domains x 10 seeds
  python3 bench/team_repair.py --mars /tmp/mars-old         # another binary, same worlds

Standard library only; the PDDL world is examples/executor/pddl_world.py (not mars's code).
"""
import argparse
import itertools
import json
import os
import random
import subprocess
import sys
import tempfile
from collections import deque
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "examples" / "executor"))
from pddl_world import World, atom_text, parse_atom, typed_list  # noqa: E402

AGENTS = {"rovers": "rover", "satellite": "satellite", "logistics00": "truck,airplane"}


def mars(args, binary, stdin=None):
    p = subprocess.run([binary, "-q", *args], capture_output=True, text=True, input=stdin)
    return p.returncode, p.stdout, p.stderr


def static_atoms(world, cond, out):
    """The positive atoms of static predicates in a conjunction (what grounding can test)."""
    if not cond:
        return
    if cond[0] == "and":
        for c in cond[1:]:
            static_atoms(world, c, out)
    elif cond[0] in world.static:
        out.append(cond)


def ground(world, action, initial):
    """The bindings of `action`'s parameters whose static preconditions hold in `initial`."""
    pairs = typed_list(action.parameters_typed)
    statics = []
    static_atoms(world, action.precondition, statics)
    names = [v for v, _ in pairs]
    candidates = []
    for var, kind in pairs:
        objs = world.objects(kind)
        for atom in statics:
            if len(atom) == 2 and atom[1] == var:
                objs = [o for o in objs if (atom[0], o) in initial]
        candidates.append(objs)
    for combo in itertools.product(*candidates):
        b = dict(zip(names, combo))
        if all((atom[0],) + tuple(b.get(x, x) for x in atom[1:]) in initial for atom in statics):
            yield b


def typed_actions(text, name):
    """Actions of a domain text with their typed parameter lists (pddl_world keeps names)."""
    from pddl_world import Action, read_sexpr
    out = []
    for part in read_sexpr(text, name)[2:]:
        if part[0] == ":action":
            a = Action(part)
            fields = dict(zip(part[2::2], part[3::2]))
            a.parameters_typed = fields.get(":parameters", [])
            out.append(a)
    return out


def grounded(world, actions):
    """Every (action, binding) that static facts allow, once per problem."""
    initial = set(world.state)
    return [(a, b) for a in actions for b in ground(world, a, initial)]


def applicable(world, ground_actions):
    """Those whose precondition holds in the world now."""
    return [(a, b) for a, b in ground_actions if world.holds(a.precondition, b)]


def apply(world, action, binding):
    adds, deletes = set(), set()
    world._effects(action.effect, binding, adds, deletes)
    world.state = (world.state - deletes) | adds


def oracle(world, ground_actions, agent, fluents, limit=4000, depth=10):
    """Whether `agent`'s own actions reach every atom of `fluents` (breadth-first, bounded)."""
    own = [(a, b) for a, b in ground_actions if agent in b.values()]
    goal = {parse_atom(f) for f in fluents}
    start = frozenset(world.state)
    seen = {start}
    queue = deque([(start, 0)])
    while queue and len(seen) < limit:
        state, d = queue.popleft()
        if goal <= state:
            return True
        if d >= depth:
            continue
        for a, b in own:
            if not world.holds(a.precondition, b, state):
                continue
            adds, deletes = set(), set()
            world._effects(a.effect, b, adds, deletes)
            nxt = frozenset((state - deletes) | adds)
            if nxt not in seen:
                seen.add(nxt)
                queue.append((nxt, d + 1))
    return False


def problem_text(world, problem_file, atoms):
    """The problem with its :init replaced by `atoms` (and the same objects and goal)."""
    text = Path(problem_file).read_text()
    start = text.lower().index("(:init")
    depth, end = 0, start
    for k in range(start, len(text)):
        if text[k] == "(":
            depth += 1
        elif text[k] == ")":
            depth -= 1
            if depth == 0:
                end = k + 1
                break
    return text[:start] + "(:init " + " ".join(sorted(atoms)) + ")" + text[end:]


def holds_in_world(binary, domain, problem, atoms, actions, workdir):
    """The actions run from `atoms` and reach the problem's goal, by mars validate."""
    obs = Path(workdir) / "observed.pddl"
    obs.write_text(problem_text(None, problem, atoms))
    plan = Path(workdir) / "answer.plan"
    plan.write_text("".join(a + "\n" for a in actions))
    code, _, _ = mars(["validate", str(domain), str(obs), str(plan)], binary)
    return code == 0


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--mars", default=str(ROOT / "build" / "cli" / "mars"))
    ap.add_argument("--checker", default=None,
                    help="the mars that validates (default --mars); keep it fixed across binaries")
    ap.add_argument("--benchmarks",
                    default=os.environ.get("MARS_BENCHMARKS_DIR", str(ROOT.parent / "shared" / "benchmarks")))
    ap.add_argument("--domains", default="rovers,satellite,logistics00")
    ap.add_argument("--problems", default="p04,p05,p06,p07,p08")
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--first-seed", type=int, default=1)
    ap.add_argument("--no-done", action="store_true",
                    help="do not tell repair which steps are done (a binary without --done)")
    ap.add_argument("--no-assist-done", action="store_true",
                    help="tell repair, not assist, which steps are done (a binary whose assist has no --done)")
    ap.add_argument("--output", default=None)
    ap.add_argument("--keep", default=None, help="copy each missed case's files under this folder")
    args = ap.parse_args()
    checker = args.checker or args.mars
    bench = Path(args.benchmarks)
    if not bench.is_dir():
        sys.exit(f"the benchmark folder {bench} is absent (set --benchmarks or MARS_BENCHMARKS_DIR)")
    totals = {}
    lines = [f"# python3 bench/team_repair.py --mars {args.mars} --domains {args.domains} "
             f"--problems {args.problems} --seeds {args.seeds} --first-seed {args.first_seed}"
             f"{' --no-done' if args.no_done else ''}{' --no-assist-done' if args.no_assist_done else ''}"]
    for dname in args.domains.split(","):
        domain = bench / dname / "domain.pddl"
        events_text = (ROOT / "domains" / dname / "failure-events.pddl").read_text()
        stats = {"answers": 0, "status": {}, "with_actions": 0, "wrong": 0, "needs_help": 0,
                 "oracle": 0, "found": 0, "found_holds": 0, "oracle_missed": 0, "worlds": 0}
        for pname in args.problems.split(","):
            problem = bench / dname / f"{pname}.pddl"
            if not problem.exists():
                continue
            with tempfile.TemporaryDirectory() as work:
                code, out, err = mars(["plan", str(domain), str(problem), "--agent-type",
                                       AGENTS[dname], "--team-dir", work, "-o",
                                       f"{work}/plan.json", "--time-limit", "60s"], args.mars)
                if code != 0:
                    lines.append(f"{dname} {pname}: no plan ({err.strip()[-200:]})")
                    continue
                plan = json.loads(Path(f"{work}/plan.json").read_text())
                agents = plan["team"]["agents"]
                for a in agents:
                    mars(["extend", f"{work}/{a}.json", "-o", f"{work}/{a}.mars"], args.mars)
                steps = plan["team"]["steps"]  # step (1-based), action, agent, time
                makespan = plan["team"]["makespan"]
                domain_text = domain.read_text()
                base = World(domain_text, problem.read_text())
                actions = grounded(base, typed_actions(domain_text, "domain"))
                events = grounded(base, typed_actions(events_text, "events"))
                for seed in range(args.first_seed, args.first_seed + args.seeds):
                    rng = random.Random(f"{dname}/{pname}/{seed}")
                    world = World(domain_text, problem.read_text())
                    cut = rng.randrange(max(1, makespan))
                    ahead = rng.choice(agents)
                    extra = rng.randint(1, 3)
                    done = [s for s in steps if s["time"] < cut]
                    own_later = [s for s in steps if s["time"] >= cut and s["agent"] == ahead]
                    done += own_later[:extra]
                    done.sort(key=lambda s: s["step"])
                    # The done steps, in plan order, in the PDDL world: one that cannot run
                    # there means the agent could not be that far ahead; drop its extras.
                    ok = True
                    for s in done:
                        changed, _ = world.run(s["action"])
                        if changed is None:
                            ok = False
                            break
                    if not ok:
                        world = World(domain_text, problem.read_text())
                        done = sorted([s for s in steps if s["time"] < cut], key=lambda s: s["step"])
                        for s in done:
                            world.run(s["action"])
                    if len(done) == len(steps):
                        continue
                    # One event of the failure model, in that world.
                    options = applicable(world, events)
                    if not options:
                        continue
                    ev, binding = rng.choice(options)
                    apply(world, ev, binding)
                    stats["worlds"] += 1
                    atoms = [atom_text(a) for a in world.state]
                    state = Path(work) / "state.json"
                    state.write_text(json.dumps({"facts": atoms}))
                    done_arg = ",".join(str(s["step"]) for s in done)
                    for a in agents:
                        left = [s for s in steps if s["agent"] == a and s not in done]
                        if not left:
                            continue
                        query = ["repair", f"{work}/{a}.mars", "--state", str(state)]
                        if done and not args.no_done:
                            query += ["--done", done_arg]
                        code, out, err = mars(query, args.mars)
                        try:
                            answer = json.loads(out)
                        except json.JSONDecodeError:
                            lines.append(f"{dname} {pname} seed {seed} {a}: no answer "
                                         f"(exit {code}: {err.strip()[-160:]})")
                            continue
                        stats["answers"] += 1
                        st = answer["status"]
                        stats["status"][st] = stats["status"].get(st, 0) + 1
                        if st in ("repaired", "repaired-online", "on-plan") and answer.get("recovery"):
                            stats["with_actions"] += 1
                            run = answer["recovery"] + answer.get("rest_of_plan", [])
                            if not holds_in_world(checker, domain, problem, atoms, run, work):
                                stats["wrong"] += 1
                                lines.append(f"wrong: {dname} {pname} seed {seed} {a}: {st}")
                        if st not in ("needs-help", "no-helper"):
                            continue
                        stats["needs_help"] += 1
                        fluents = [h["fluent"] for h in answer.get("help", [])]
                        others = [o for o in agents if o != a]
                        exists = bool(fluents) and any(
                            oracle(world, actions, o, fluents) for o in others)
                        stats["oracle"] += exists
                        if st == "no-helper" or not fluents:
                            stats["oracle_missed"] += exists
                            if exists:
                                lines.append(f"missed: {dname} {pname} seed {seed} {a}: {st} {fluents}")
                            continue
                        req = Path(work) / "need.json"
                        req.write_text(out)
                        helper_args = [x for o in others for x in ("--helper", f"{work}/{o}.mars")]
                        done_args = (["--done", done_arg] if done and not args.no_done
                                     and not args.no_assist_done else [])
                        code, aout, _ = mars(["assist", *helper_args, "--state", str(state),
                                              "--request", str(req), *done_args], args.mars)
                        try:
                            got = json.loads(aout)
                        except json.JSONDecodeError:
                            got = {}
                        if got.get("status") == "helped":
                            stats["found"] += 1
                            cont = got.get("continuation", [])
                            if got.get("continuation_complete") and holds_in_world(
                                    checker, domain, problem, atoms, cont, work):
                                stats["found_holds"] += 1
                        elif exists:
                            stats["oracle_missed"] += 1
                            lines.append(f"missed: {dname} {pname} seed {seed} {a}: assist "
                                         f"{got.get('status')} for {fluents}: "
                                         f"{[h.get('reason') for h in got.get('helpers', [])]}")
                            if args.keep:
                                keep = Path(args.keep) / f"{dname}-{pname}-{seed}-{a}"
                                keep.mkdir(parents=True, exist_ok=True)
                                for f in ["state.json", "need.json", "plan.json", *(f"{o}.mars" for o in agents)]:
                                    (keep / f).write_bytes((Path(work) / f).read_bytes())
                                (keep / "done.txt").write_text(done_arg + "\n")
        totals[dname] = stats
        lines.append(f"{dname}: {stats['worlds']} worlds, {stats['answers']} answers {stats['status']}; "
                     f"with actions {stats['with_actions']}, wrong in the world {stats['wrong']}; "
                     f"needs help {stats['needs_help']}: an oracle helper for {stats['oracle']}, "
                     f"assist found {stats['found']} ({stats['found_holds']} hold in the world), "
                     f"oracle helpers missed {stats['oracle_missed']}")
    text = "\n".join(lines)
    print(text)
    if args.output:
        Path(args.output).write_text(text + "\n")


if __name__ == "__main__":
    main()
