#!/usr/bin/env python3
"""Runs `mars plan` over the temporal benchmarks (PDDL 2.1 durative actions), validates every
plan with VAL (`Validate -t EPSILON`), writes bench/results/temporal-mars-<T>s.tsv in the
columns of ../shared/reference/popf-temporal.tsv and compares with POPF's figures there:
coverage, and the makespan ratio mars/POPF (median) where both solve.

  python3 bench/temporal.py                             # 60 s and 4G a problem
  python3 bench/temporal.py --domains matchcellar,tms --time-limit 30
  python3 bench/temporal.py --popf /work/tools/popf/bin/popf --popf-only \\
      --problems p01,p02 --time-limit 30              # POPF itself, to check the reference

The benchmark folder is --benchmarks (default $MARS_TEMPORAL_BENCHMARKS_DIR, else
benchmarks-temporal beside $MARS_BENCHMARKS_DIR, else ../shared/benchmarks-temporal beside the
source tree); when it is absent the script says so and exits 2. VAL's Validate is found with
--val, else in /work/tools/VAL (see /work/tools/README.md); without it every plan is checked
with `mars validate` instead, and the output says so.

Columns: domain, problem, solved, makespan, actions, wall_s, val, exit as the reference
(exit: mars's exit code, or "timeout" when the watchdog had to kill the run), then
cpu_s (the process's user+system time) and found_by (the phase that found the plan).

Standard library only. One instance at a time (the machine is shared: run it with nice).
"""
import argparse
import csv
import json
import os
import resource
import signal
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
COLUMNS = ["domain", "problem", "solved", "makespan", "actions", "wall_s", "val", "exit",
           "cpu_s", "found_by"]
VAL_CANDIDATES = ["/work/tools/VAL/bin/Validate", "/work/tools/VAL/Validate",
                  "/work/tools/VAL/build/bin/Validate"]


def default_benchmarks():
    """$MARS_TEMPORAL_BENCHMARKS_DIR; else benchmarks-temporal beside $MARS_BENCHMARKS_DIR;
    else ../shared/benchmarks-temporal beside the source tree."""
    if os.environ.get("MARS_TEMPORAL_BENCHMARKS_DIR"):
        return os.environ["MARS_TEMPORAL_BENCHMARKS_DIR"]
    if os.environ.get("MARS_BENCHMARKS_DIR"):
        return str(Path(os.environ["MARS_BENCHMARKS_DIR"]).parent / "benchmarks-temporal")
    return str(ROOT.parent / "shared" / "benchmarks-temporal")


def instances(bench_dir, domains, problems):
    out = []
    for domain_dir in sorted(p for p in bench_dir.iterdir() if p.is_dir()):
        if domains and domain_dir.name not in domains:
            continue
        for problem in sorted(domain_dir.glob("p*.pddl")):
            if problems and problem.stem not in problems:
                continue
            domain = domain_dir / f"domain-{problem.stem}.pddl"
            if not domain.exists():
                domain = domain_dir / "domain.pddl"
            out.append((domain_dir.name, problem.stem, domain, problem))
    return out


def run(cmd, limit_s):
    """Runs cmd in its own process group; kills the group after limit_s. Returns
    (exit code or None when killed, stdout, stderr, wall seconds, cpu seconds)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.monotonic()
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            start_new_session=True)
    try:
        out, err = proc.communicate(timeout=limit_s)
        code = proc.returncode
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        out, err = proc.communicate()
        code = None
    wall = time.monotonic() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return code, out, err, wall, cpu


def find_val(given):
    if given:
        return given if Path(given).exists() else None
    for c in VAL_CANDIDATES:
        if Path(c).exists():
            return c
    return None


def validate(args, val, domain, problem, plan_file):
    """'valid', 'invalid' or 'error' (VAL, else mars validate)."""
    if val:
        code, out, err, _, _ = run([val, "-t", str(args.epsilon), str(domain), str(problem),
                                    str(plan_file)], 120)
        if code == 0 and "Plan valid" in out:
            return "valid"
        return "invalid" if code is not None else "error"
    code, _, _, _, _ = run([args.mars, "validate", str(domain), str(problem), str(plan_file),
                            "-q"], 120)
    return {0: "valid", 1: "invalid"}.get(code, "error")


def run_mars(args, val, domain_name, problem_name, domain, problem, tmp):
    plan_json = Path(tmp) / "plan.json"
    plan_ipc = Path(tmp) / "plan.ipc"
    for f in (plan_json, plan_ipc):
        if f.exists():
            f.unlink()
    cmd = [args.mars, "plan", str(domain), str(problem), "--time-limit", f"{args.time_limit}s",
           "--memory-limit", args.memory_limit, "-o", str(plan_json), "--ipc", str(plan_ipc),
           "--epsilon", str(args.epsilon), "-q"] + args.mars_args
    code, out, err, wall, cpu = run(cmd, args.time_limit + 30)
    row = {"domain": domain_name, "problem": problem_name, "solved": "no", "makespan": "",
           "actions": "", "wall_s": f"{wall:.2f}", "val": "",
           "exit": "timeout" if code is None else str(code), "cpu_s": f"{cpu:.2f}",
           "found_by": ""}
    if code == 0 and plan_ipc.exists():
        summary = json.loads(out.strip().splitlines()[-1])
        row.update(solved="yes", makespan=f"{summary['makespan']:.3f}",
                   actions=str(summary["length"]), found_by=summary.get("found_by", ""))
        row["val"] = validate(args, val, domain, problem, plan_ipc)
    elif code not in (0, 12, 23, 22, 24, None):
        row["val"] = err.strip().splitlines()[-1][:120] if err.strip() else ""
    return row


def run_popf(args, val, domain_name, problem_name, domain, problem, tmp):
    code, out, err, wall, cpu = run([args.popf, str(domain), str(problem)], args.time_limit)
    row = {"domain": domain_name, "problem": problem_name, "solved": "no", "makespan": "",
           "actions": "", "wall_s": f"{wall:.2f}", "val": "",
           "exit": "timeout" if code is None else str(code), "cpu_s": f"{cpu:.2f}",
           "found_by": "popf"}
    if code == 0 and ";;;; Solution Found" in out:
        lines = [l for l in out.split(";;;; Solution Found", 1)[1].splitlines()
                 if ":" in l and "(" in l and not l.startswith(";")]
        plan_ipc = Path(tmp) / "popf.ipc"
        plan_ipc.write_text("\n".join(lines) + "\n")
        makespan = 0.0
        for l in lines:
            t = float(l.split(":", 1)[0])
            d = float(l.rsplit("[", 1)[1].split("]")[0]) if "[" in l else 0.0
            makespan = max(makespan, t + d)
        row.update(solved="yes", makespan=f"{makespan:.3f}", actions=str(len(lines)))
        row["val"] = validate(args, val, domain, problem, plan_ipc)
    return row


def read_tsv(path):
    with open(path, newline="") as f:
        return {(r["domain"], r["problem"]): r for r in csv.DictReader(f, delimiter="\t")}


def compare(rows, reference, label):
    """Coverage and makespan ratios against the reference rows; returns the report text."""
    lines = []
    domains = sorted({r["domain"] for r in rows})
    total_ours = total_ref = 0
    ratios_all = []
    lines.append(f"{'domain':18} {label:>6} {'popf':>6} {'median ratio':>13} {'both':>5}")
    for d in domains:
        ours = [r for r in rows if r["domain"] == d]
        ref = [reference.get((d, r["problem"])) for r in ours]
        solved = sum(1 for r in ours if r["solved"] == "yes" and r["val"] == "valid")
        ref_solved = sum(1 for r in ref if r and r["solved"] == "yes")
        ratios = [float(r["makespan"]) / float(p["makespan"]) for r, p in zip(ours, ref)
                  if p and r["solved"] == "yes" and r["val"] == "valid" and p["solved"] == "yes"
                  and float(p["makespan"]) > 0]
        ratios_all += ratios
        total_ours += solved
        total_ref += ref_solved
        med = f"{statistics.median(ratios):.3f}" if ratios else "-"
        lines.append(f"{d:18} {solved:6} {ref_solved:6} {med:>13} {len(ratios):5}")
    med = f"{statistics.median(ratios_all):.3f}" if ratios_all else "-"
    lines.append(f"{'total':18} {total_ours:6} {total_ref:6} {med:>13} {len(ratios_all):5}")
    invalid = [f"{r['domain']}/{r['problem']}" for r in rows
               if r["solved"] == "yes" and r["val"] != "valid"]
    lines.append(f"plans not valid: {len(invalid)} {' '.join(invalid)}")
    better = sum(1 for x in ratios_all if x < 1 - 1e-9)
    worse = sum(1 for x in ratios_all if x > 1 + 1e-9)
    lines.append(f"makespan mars/POPF where both solve: {len(ratios_all)} problems, median {med},"
                 f" shorter in {better}, longer in {worse}")
    return "\n".join(lines)


def main():
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--benchmarks", default=default_benchmarks())
    p.add_argument("--reference", default="",
                   help="POPF's figures (default: reference/popf-temporal.tsv beside the "
                        "benchmark folder)")
    p.add_argument("--mars", default=str(ROOT / "build" / "cli" / "mars"))
    p.add_argument("--val", default="", help="VAL's Validate (default: looked for in /work/tools)")
    p.add_argument("--popf", default="", help="POPF's binary, for --popf-only")
    p.add_argument("--popf-only", action="store_true", help="run POPF instead of mars")
    p.add_argument("--time-limit", type=float, default=60)
    p.add_argument("--memory-limit", default="4G")
    p.add_argument("--epsilon", type=float, default=0.001)
    p.add_argument("--domains", default="")
    p.add_argument("--problems", default="")
    p.add_argument("--out", default="", help="TSV to write (default bench/results/temporal-...)")
    p.add_argument("mars_args", nargs="*", help="extra arguments for mars plan (after --)")
    args = p.parse_args()

    bench = Path(args.benchmarks)
    if not bench.is_dir():
        print(f"temporal benchmarks not found at {bench} (give --benchmarks DIR)", file=sys.stderr)
        return 2
    val = find_val(args.val)
    if val:
        print(f"validating with VAL: {val} -t {args.epsilon}", file=sys.stderr)
    else:
        print("VAL not found (--val, /work/tools/VAL): validating with `mars validate` instead",
              file=sys.stderr)
    domains = [d for d in args.domains.split(",") if d]
    problems = [x for x in args.problems.split(",") if x]
    todo = instances(bench, domains, problems)
    label = "popf" if args.popf_only else "mars"
    limit = f"{args.time_limit:g}s"
    out = Path(args.out) if args.out else ROOT / "bench" / "results" / f"temporal-{label}-{limit}.tsv"
    out.parent.mkdir(parents=True, exist_ok=True)
    rows = []
    with tempfile.TemporaryDirectory() as tmp, open(out, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=COLUMNS, delimiter="\t", lineterminator="\n")
        writer.writeheader()
        for domain_name, problem_name, domain, problem in todo:
            runner = run_popf if args.popf_only else run_mars
            row = runner(args, val, domain_name, problem_name, domain, problem, tmp)
            rows.append(row)
            writer.writerow(row)
            f.flush()
            print("\t".join(row[c] for c in COLUMNS), file=sys.stderr)
    if not args.reference:
        args.reference = str(bench.parent / "reference" / "popf-temporal.tsv")
    reference = read_tsv(args.reference) if Path(args.reference).exists() else {}
    if not reference:
        print(f"no reference at {args.reference}: no comparison", file=sys.stderr)
        return 0
    report = compare(rows, reference, label)
    validator = f"VAL ({val})" if val else "mars validate (VAL not found)"
    header = (f"# {label} on {bench}, {limit} and {args.memory_limit} a problem, plans checked"
              f" by {validator}; reference {args.reference} (POPF, 30 s a problem)\n"
              f"# command: {' '.join(sys.argv)}\n")
    text = header + report + "\n"
    out.with_suffix(".txt").write_text(text)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
