#!/usr/bin/env python3
"""Agreement of `mars validate` with VAL (`Validate -t EPSILON`) on temporal plans, valid and broken.

For every problem of benchmarks-temporal that POPF solves (the reference table says which, and
how long it took) and the shipped temporal Mars example, a valid plan is made by POPF (or
taken from --plans when it is there already), and for the problems POPF does not solve a plan
of --extra-plans (another planner's) when there is one; then broken plans are made from each,
with a fixed seed: a start shifted (earlier or later, onto another happening's time, or a fraction of epsilon
beside it), an action dropped, a duration shortened or lengthened (by more and by less than
epsilon), two dependent happenings put at one time (epsilon 0), two actions' start times
swapped; one round of these per seed. Each plan goes to both validators; a case agrees when both say
valid or both say not valid. Writes one row per plan (TSV) and prints the counts per kind of
plan and the cases that disagree. Python 3 standard library only.

  python3 bench/validate_temporal.py --val /work/tools/VAL/bin/Validate --popf /work/tools/popf/bin/popf
"""
import argparse
import csv
import os
import random
import re
import subprocess
import sys
import tempfile

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
STEP = re.compile(r"^\s*(\d+(?:\.\d+)?)\s*:\s*(\([^)]*\))\s*(?:\[\s*(\d+(?:\.\d+)?)\s*\])?")


def read_steps(text):
    """[(time, action, duration or None)] of an IPC temporal plan."""
    steps = []
    for line in text.splitlines():
        line = line.split(";")[0]
        m = STEP.match(line)
        if m:
            steps.append([float(m.group(1)), m.group(2).lower(),
                          float(m.group(3)) if m.group(3) else None])
    return steps


def number(x):
    """Three decimals, more when the time has more (the near-happening shifts)."""
    text = "%.3f" % x
    return text if abs(float(text) - x) < 1e-9 else ("%.6f" % x).rstrip("0")


def write_steps(steps):
    out = []
    for t, action, d in steps:
        out.append("%s: %s" % (number(t), action) + (" [%s]" % number(d) if d is not None else ""))
    return "\n".join(out) + "\n"


def popf_plan(popf, domain, problem, limit):
    """The last plan POPF prints, or None."""
    try:
        run = subprocess.run(["nice", popf, domain, problem], capture_output=True, text=True,
                             timeout=limit)
    except subprocess.TimeoutExpired as e:
        out = e.stdout.decode() if isinstance(e.stdout, bytes) else (e.stdout or "")
    else:
        out = run.stdout
    if ";;;; Solution Found" not in out:
        return None
    steps = read_steps(out.rsplit(";;;; Solution Found", 1)[1])
    return steps or None


def mutants(steps, rng, epsilon):
    """(kind, steps) broken versions of a valid plan."""
    out = []
    n = len(steps)
    if n == 0:
        return out
    copy = lambda: [list(s) for s in steps]
    ends = sorted({round(t + (d or 0), 6) for t, _, d in steps} | {t for t, _, _ in steps})
    for _ in range(2):
        k = rng.randrange(n)
        s = copy()
        s[k][0] = max(0.0, s[k][0] + rng.choice([-1.0, -0.5, 1.0, 2.5]))
        out.append(("shift-start", s))
    # onto another happening's time (two happenings at once)
    k = rng.randrange(n)
    s = copy()
    s[k][0] = rng.choice(ends)
    out.append(("shift-onto-happening", s))
    for _ in range(2):
        k = rng.randrange(n)
        s = copy()
        del s[k]
        out.append(("drop-action", s))
    durative = [i for i in range(n) if steps[i][2]]
    if durative:
        k = rng.choice(durative)
        s = copy()
        s[k][2] = round(s[k][2] * 0.5, 3)
        out.append(("shorten-duration", s))
        k = rng.choice(durative)
        s = copy()
        s[k][2] = round(max(0.0, s[k][2] - 5 * epsilon), 3)
        out.append(("shorten-duration-slightly", s))
    # near another happening: a tenth of epsilon apart is one happening for VAL, more is not
    k = rng.randrange(n)
    s = copy()
    s[k][0] = max(0.0, rng.choice(ends) + rng.choice([-0.8, -0.2, -0.05, 0.05, 0.2, 0.8]) * epsilon)
    out.append(("shift-near-happening", s))
    if durative:
        k = rng.choice(durative)
        s = copy()
        s[k][2] = round(s[k][2] + rng.choice([0.0004, 0.0015, 1.0]), 4)
        out.append(("lengthen-duration", s))
    # epsilon 0: a step that starts just after another happening starts at it
    close = []
    for i, (ti, _, _) in enumerate(steps):
        for j, (tj, _, dj) in enumerate(steps):
            for h in (tj, tj + (dj or 0)):
                if i != j and 0 < ti - h <= 2.5 * epsilon:
                    close.append((i, h))
    if close:
        i, h = rng.choice(close)
        s = copy()
        s[i][0] = h
        out.append(("epsilon-zero", s))
    if n >= 2:
        i, j = rng.sample(range(n), 2)
        s = copy()
        s[i][0], s[j][0] = s[j][0], s[i][0]
        out.append(("swap-starts", s))
    return out


def val_valid(val, domain, problem, plan, epsilon):
    run = subprocess.run([val, "-t", str(epsilon), domain, problem, plan], capture_output=True,
                         text=True, timeout=300)
    return run.returncode == 0 and "Plan valid" in run.stdout


def mars_valid(mars, domain, problem, plan, epsilon):
    run = subprocess.run([mars, "-q", "validate", domain, problem, plan, "--epsilon", str(epsilon)],
                         capture_output=True, text=True, timeout=300)
    if run.returncode not in (0, 1):
        raise RuntimeError("mars validate exit %d on %s: %s" % (run.returncode, plan, run.stderr))
    return run.returncode == 0, run.stdout.strip().splitlines()[0] if run.stdout else ""


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--benchmarks", default=None,
                   help="benchmarks-temporal (default: beside MARS_BENCHMARKS_DIR or ../shared)")
    p.add_argument("--reference", default=os.path.join(REPO, "..", "shared", "reference",
                                                       "popf-temporal.tsv"))
    p.add_argument("--mars", default=os.environ.get("MARS_BINARY",
                                                    os.path.join(REPO, "build", "cli", "mars")))
    p.add_argument("--val", default="/work/tools/VAL/bin/Validate")
    p.add_argument("--popf", default="/work/tools/popf/bin/popf")
    p.add_argument("--plans", default=os.path.join(tempfile.gettempdir(), "mars-popf-plans"),
                   help="where POPF's plans are kept between runs")
    p.add_argument("--extra-plans", default=None,
                   help="a folder of DOMAIN-PROBLEM.plan files (IPC temporal) for problems POPF "
                        "does not solve, e.g. from another planner: checked and broken the same way")
    p.add_argument("--epsilon", type=float, default=0.001)
    p.add_argument("--seeds", default="1", help="comma-separated: one round of broken plans each")
    p.add_argument("--output", default=os.path.join(REPO, "bench", "results",
                                                    "validate-temporal.tsv"))
    args = p.parse_args()
    bench = args.benchmarks
    if bench is None:
        base = os.environ.get("MARS_BENCHMARKS_DIR", os.path.join(REPO, "..", "shared", "benchmarks"))
        bench = os.path.join(os.path.dirname(os.path.normpath(base)), "benchmarks-temporal")
    solved = {}
    with open(args.reference) as f:
        for row in csv.DictReader(f, delimiter="\t"):
            if row["solved"] == "yes":
                solved[(row["domain"], row["problem"])] = float(row["wall_s"] or 1)
    cases = []
    for (domain, problem), wall in sorted(solved.items()):
        d = os.path.join(bench, domain, "domain-%s.pddl" % problem)
        if not os.path.exists(d):
            d = os.path.join(bench, domain, "domain.pddl")
        cases.append((domain, problem, d, os.path.join(bench, domain, problem + ".pddl"), wall))
    if args.extra_plans:
        for name in sorted(os.listdir(args.extra_plans)):
            m = re.fullmatch(r"(.+)-(p\d+)\.plan", name)
            if not m or (m.group(1), m.group(2)) in solved:
                continue
            domain, problem = m.groups()
            d = os.path.join(bench, domain, "domain-%s.pddl" % problem)
            if not os.path.exists(d):
                d = os.path.join(bench, domain, "domain.pddl")
            cases.append((domain, problem, d, os.path.join(bench, domain, problem + ".pddl"),
                          os.path.join(args.extra_plans, name)))
    mars_domain = os.path.join(REPO, "domains", "mars-temporal", "domain.pddl")
    cases.append(("mars-temporal", "paper", mars_domain,
                  os.path.join(REPO, "problems", "mars-temporal", "paper.pddl"), 1.0))
    os.makedirs(args.plans, exist_ok=True)
    seeds = [int(x) for x in args.seeds.split(",")]
    rows = []
    counts = {}
    disagreements = []
    with tempfile.TemporaryDirectory() as tmp:
        for domain, problem, dfile, pfile, wall in cases:
            cached = os.path.join(args.plans, "%s-%s.plan" % (domain, problem))
            if isinstance(wall, str):  # a plan of --extra-plans
                cached = wall
            if os.path.exists(cached):
                steps = read_steps(open(cached).read())
            else:
                steps = popf_plan(args.popf, dfile, pfile, max(60, 5 * wall))
                if steps is None:
                    print("%s %s: POPF found no plan here, skipped" % (domain, problem),
                          file=sys.stderr)
                    continue
                with open(cached, "w") as f:
                    f.write(write_steps(steps))
            variants = [("popf" if not isinstance(wall, str) else "extra", steps)]
            for seed in seeds:
                variants += mutants(steps, random.Random("%d %s %s" % (seed, domain, problem)),
                                    args.epsilon)
            for index, (kind, s) in enumerate(variants):
                path = os.path.join(tmp, "%s-%s-%d.plan" % (domain, problem, index))
                with open(path, "w") as f:
                    f.write(write_steps(s))
                v = val_valid(args.val, dfile, pfile, path, args.epsilon)
                m, first_line = mars_valid(args.mars, dfile, pfile, path, args.epsilon)
                agree = v == m
                c = counts.setdefault(kind, [0, 0, 0])
                c[0] += 1
                c[1] += agree
                c[2] += v
                rows.append([domain, problem, kind, len(s), "valid" if v else "invalid",
                             "valid" if m else "invalid", "yes" if agree else "no", first_line])
                if not agree:
                    keep = os.path.join(args.plans, "disagree-%s-%s-%d.plan" % (domain, problem, index))
                    with open(keep, "w") as f:
                        f.write(write_steps(s))
                    disagreements.append("%s %s %s: VAL %s, mars %s (%s) [%s]" % (
                        domain, problem, kind, "valid" if v else "invalid",
                        "valid" if m else "invalid", first_line, keep))
            print("%s %s: %d plans" % (domain, problem, len(variants)), file=sys.stderr)
    os.makedirs(os.path.dirname(args.output), exist_ok=True)
    with open(args.output, "w") as f:
        f.write("# bench/validate_temporal.py --seeds %s --epsilon %g: mars validate against %s -t\n"
                % (args.seeds, args.epsilon, args.val))
        f.write("domain\tproblem\tplan\tsteps\tval\tmars\tagree\tmars_says\n")
        for r in rows:
            f.write("\t".join(str(x) for x in r) + "\n")
    total = sum(c[0] for c in counts.values())
    agree = sum(c[1] for c in counts.values())
    print("kind\tplans\tagree\tVAL valid")
    for kind, (n, a, v) in sorted(counts.items()):
        print("%s\t%d\t%d\t%d" % (kind, n, a, v))
    print("all\t%d\t%d\t%d" % (total, agree, sum(c[2] for c in counts.values())))
    for d in disagreements:
        print("DISAGREE " + d)
    return 0 if agree == total else 1


if __name__ == "__main__":
    sys.exit(main())
