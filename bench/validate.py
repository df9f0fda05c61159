#!/usr/bin/env python3
"""Times `mars validate` on long plans: 2000 steps on visitall p10, 2001 on miconic-fulladl p10.

The plans are the ones tests/validate/long_plans_test.cpp checks for correctness (a snake
through visitall's 16 x 16 grid then back and forth; up/down moves and a final stop that
fails). Each whole command is run several times; the best wall time and the least cpu time
(user + sys) are kept, with the load average beside them. Python 3 standard library only.
"""
import argparse
import os
import resource
import subprocess
import sys
import tempfile
import time

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def visitall_plan(length):
    cell = lambda x, y: "loc-x%d-y%d" % (x, y)
    steps, pos = [], [8, 8]

    def move(nx, ny):
        steps.append("(move %s %s)" % (cell(*pos), cell(nx, ny)))
        pos[:] = [nx, ny]

    while pos[0] > 0:
        move(pos[0] - 1, pos[1])
    while pos[1] > 0:
        move(pos[0], pos[1] - 1)
    for column in range(16):
        if column > 0:
            move(column, pos[1])
        target = 15 if column % 2 == 0 else 0
        while pos[1] != target:
            move(pos[0], pos[1] + 1 if pos[1] < target else pos[1] - 1)
    while len(steps) < length:
        move(pos[0], 1 if pos[1] == 0 else pos[1] - 1)
    return "\n".join(steps) + "\n"


def miconic_plan():
    return "(up f0 f1)\n(down f1 f0)\n" * 1000 + "(stop f0)\n"


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--benchmarks", default=os.environ.get(
        "MARS_BENCHMARKS_DIR", os.path.join(REPO, "..", "shared", "benchmarks")))
    p.add_argument("--mars", default=os.environ.get(
        "MARS_BINARY", os.path.join(REPO, "build", "cli", "mars")))
    p.add_argument("--runs", type=int, default=5)
    p.add_argument("--output", default=os.path.join(REPO, "bench", "results", "validate.tsv"))
    args = p.parse_args()
    cases = [("visitall", "p10", visitall_plan(2000)), ("miconic-fulladl", "p10", miconic_plan())]
    load_start = os.getloadavg()
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for domain, problem, plan in cases:
            folder = os.path.join(args.benchmarks, domain)
            plan_file = os.path.join(tmp, domain + ".plan")
            with open(plan_file, "w") as f:
                f.write(plan)
            best_wall, best_cpu, code = None, None, None
            for _ in range(args.runs):
                before = resource.getrusage(resource.RUSAGE_CHILDREN)
                t = time.perf_counter()
                r = subprocess.run([args.mars, "-q", "validate", os.path.join(folder, "domain.pddl"),
                                    os.path.join(folder, problem + ".pddl"), plan_file],
                                   stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
                wall = time.perf_counter() - t
                after = resource.getrusage(resource.RUSAGE_CHILDREN)
                cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
                best_wall = wall if best_wall is None else min(best_wall, wall)
                best_cpu = cpu if best_cpu is None else min(best_cpu, cpu)
                code = r.returncode
            rows.append((domain, problem, plan.count("\n"), code, best_wall, best_cpu))
    load_end = os.getloadavg()
    with open(args.output, "w") as f:
        f.write("# mars validate, best of %d runs of the whole command (wall clock; cpu_time_s ="
                " least user+sys); load average at start %.2f %.2f %.2f, at end %.2f %.2f %.2f;"
                " %d CPUs; binary %s\n" % ((args.runs,) + load_start + load_end +
                                           (os.cpu_count(), args.mars)))
        f.write("domain\tproblem\tsteps\texit_code\tvalidate_time_s\tcpu_time_s\n")
        for row in rows:
            f.write("%s\t%s\t%d\t%d\t%.4f\t%.4f\n" % row)
    for row in rows:
        print("%s %s: %d steps, exit %d, %.1f ms wall, %.1f ms cpu" %
              (row[0], row[1], row[2], row[3], row[4] * 1e3, row[5] * 1e3))


if __name__ == "__main__":
    sys.exit(main())
