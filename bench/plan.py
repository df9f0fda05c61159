#!/usr/bin/env python3
"""Runs `mars plan` (default configuration and --optimal) over the benchmark folder, validates
every plan with `mars validate`, writes TSVs in the columns of ../shared/reference/*.tsv and
prints coverage and median time ratios against Fast Downward's reference figures.

  python3 bench/plan.py                       # both configs, 300 s / 8G per run
  python3 bench/plan.py --configs default --time-limit 60 --domains blocks,rovers
  python3 bench/plan.py --benchmarks ../shared/benchmarks-hard --configs default

A benchmark folder named *-hard is compared with the reference's *-hard.tsv file. Besides the
reference's columns the TSV has cpu_time_s (the mars process's user+system time, which a
loaded machine inflates far less than wall-clock time).

Standard library only. One instance at a time (timings mean little on a loaded machine).
"""
import argparse
import csv
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
COLUMNS = ["domain", "problem", "config", "solved", "status", "plan_length", "plan_cost",
           "total_time_s", "translate_time_s", "search_time_s", "expanded", "peak_memory_kb",
           "sas_variables", "sas_operators", "exit_code", "cpu_time_s"]
CONFIGS = {
    "default": {"name": "mars-default", "args": [], "reference": "fd-lama-first.tsv"},
    "optimal": {"name": "mars-optimal", "args": ["--optimal"], "reference": "fd-astar-lmcut.tsv"},
    # For comparisons: the searches behind the default, by name.
    "lazy-ff": {"name": "mars-lazy-ff", "args": ["--search", "lazy-gbfs"],
                "reference": "fd-lama-first.tsv"},
    "lama": {"name": "mars-lama", "args": ["--search", "lama"], "reference": "fd-lama-first.tsv"},
    "no-fallback": {"name": "mars-no-fallback", "args": ["--no-fallback"],
                    "reference": "fd-lama-first.tsv"},
    "lm-preferred": {"name": "mars-lm-preferred", "args": ["--landmark-preferred"],
                     "reference": "fd-lama-first.tsv"},
}
STATUS = {0: "solved", 10: "unsolvable", 11: "unsolvable", 12: "incomplete", 22: "memout",
          23: "timeout", 24: "timeout", 31: "bad-input", 32: "error", 34: "unsupported",
          36: "usage-error"}


def instances(bench_dir, domains):
    out = []
    for domain_dir in sorted(p for p in bench_dir.iterdir() if p.is_dir()):
        if domains and domain_dir.name not in domains:
            continue
        for problem in sorted(domain_dir.glob("p*.pddl")):
            domain = domain_dir / f"domain-{problem.stem}.pddl"
            if not domain.exists():
                domain = domain_dir / "domain.pddl"
            out.append((domain_dir.name, problem.stem, domain, problem))
    return out


def run_one(mars, domain, problem, config, args):
    row = dict.fromkeys(COLUMNS, "")
    with tempfile.TemporaryDirectory(prefix="mars-bench-") as tmp:
        plan_json, plan_ipc = Path(tmp) / "plan.json", Path(tmp) / "plan.ipc"
        command = [mars, "-q", "plan", str(domain), str(problem), "-o", str(plan_json),
                   "--ipc", str(plan_ipc), "--time-limit", str(args.time_limit),
                   "--memory-limit", args.memory_limit] + CONFIGS[config]["args"]
        start = time.monotonic()
        cpu_start = cpu_of_children()
        try:
            proc = subprocess.run(command, capture_output=True, text=True,
                                  timeout=args.time_limit + 60)
            code, stdout, stderr = proc.returncode, proc.stdout, proc.stderr
        except subprocess.TimeoutExpired:
            code, stdout, stderr = 23, "", "killed by bench/plan.py after the time limit"
        row["total_time_s"] = f"{time.monotonic() - start:.3f}"
        row["cpu_time_s"] = f"{cpu_of_children() - cpu_start:.3f}"
        summary = {}
        try:
            summary = json.loads(stdout.strip().splitlines()[-1]) if stdout.strip() else {}
        except (json.JSONDecodeError, IndexError):
            pass
        row["exit_code"] = code
        row["status"] = STATUS.get(code, f"exit-{code}")
        row["solved"] = "no"
        for key in ("translate_time_s", "search_time_s", "expanded", "peak_memory_kb",
                    "sas_variables", "sas_operators"):
            if key in summary:
                value = summary[key]
                row[key] = f"{value:.6f}" if isinstance(value, float) else value
        if code == 0:
            row["plan_length"] = summary.get("length", "")
            row["plan_cost"] = summary.get("cost", "")
            check = subprocess.run([mars, "-q", "validate", str(domain), str(problem),
                                    str(plan_ipc)], capture_output=True, text=True)
            if check.returncode == 0:
                row["solved"] = "yes"
            else:
                row["status"] = "invalid-plan"
                print(f"INVALID PLAN {domain} {problem}:\n{check.stdout}{check.stderr}",
                      file=sys.stderr)
        elif code not in STATUS:
            print(f"{problem}: exit {code}: {stderr[-2000:]}", file=sys.stderr)
    return row


def cpu_of_children():
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def read_tsv(path):
    with open(path) as f:
        lines = [line for line in f if not line.startswith("#")]
    return {(r["domain"], r["problem"]): r for r in csv.DictReader(lines, delimiter="\t")}


def median_text(values, digits=2):
    return f"{statistics.median(values):.{digits}f}" if values else "-"


def report(config, rows, reference_path):
    """Per domain: coverage, and on problems both solve the medians of mars/FD ratios of
    total time (wall, and mars's cpu time against FD's wall) and plan cost; for --optimal
    also expansions and expansions per second of search time (wall, and mars's CPU time
    less translation against FD's search time)."""
    ref = read_tsv(reference_path) if reference_path.exists() else {}
    optimal = config == "optimal"
    print(f"\n== {CONFIGS[config]['name']} vs {reference_path.name} ==")
    header = (f"{'domain':<20}{'FD':>4}{'mars':>6}{'both':>6}{'time':>7}{'cpu':>7}"
              f"{'cost':>7}")
    if optimal:
        header += f"{'cost!=':>7}{'exp':>7}{'exp/s':>7}{'exp/cpu':>8}"
    print(header)
    per_domain = {}
    for row in rows:
        per_domain.setdefault(row["domain"], []).append(row)
    totals = {"fd": 0, "mars": 0, "both": 0}
    ratios_all = {"time": [], "cpu": [], "cost": [], "exp": [], "rate": [], "cpu_rate": []}
    unequal_all = 0
    for domain, domain_rows in per_domain.items():
        counts = {"fd": 0, "mars": 0, "both": 0}
        ratios = {"time": [], "cpu": [], "cost": [], "exp": [], "rate": [], "cpu_rate": []}
        unequal = 0
        for row in domain_rows:
            r = ref.get((domain, row["problem"]))
            fd_ok = bool(r) and r["solved"] == "yes"
            ok = row["solved"] == "yes"
            counts["fd"] += fd_ok
            counts["mars"] += ok
            if not (fd_ok and ok):
                continue
            counts["both"] += 1
            fd_time = max(float(r["total_time_s"]), 1e-3)
            ratios["time"].append(float(row["total_time_s"]) / fd_time)
            if row.get("cpu_time_s"):
                ratios["cpu"].append(float(row["cpu_time_s"]) / fd_time)
            ratios["cost"].append(float(row["plan_cost"]) / max(float(r["plan_cost"]), 1e-9))
            unequal += float(row["plan_cost"]) != float(r["plan_cost"])
            if optimal and r["expanded"] and row["expanded"]:
                ratios["exp"].append(int(row["expanded"]) / max(int(r["expanded"]), 1))
                fd_search, search = float(r["search_time_s"]), float(row["search_time_s"])
                if fd_search >= 0.1 and search > 0:  # FD rounds short searches to 4 ms
                    fd_rate = int(r["expanded"]) / fd_search
                    ratios["rate"].append((int(row["expanded"]) / search) / fd_rate)
                    # CPU seconds of the search: the process's CPU time less translation.
                    cpu = float(row.get("cpu_time_s") or 0) - float(row["translate_time_s"] or 0)
                    if cpu > 0:
                        ratios["cpu_rate"].append((int(row["expanded"]) / cpu) / fd_rate)
        for key in totals:
            totals[key] += counts[key]
        for key in ratios_all:
            ratios_all[key] += ratios[key]
        unequal_all += unequal
        line = (f"{domain:<20}{counts['fd']:>4}{counts['mars']:>6}{counts['both']:>6}"
                f"{median_text(ratios['time']):>7}{median_text(ratios['cpu']):>7}"
                f"{median_text(ratios['cost'], 3):>7}")
        if optimal:
            line += (f"{unequal:>7}{median_text(ratios['exp']):>7}"
                     f"{median_text(ratios['rate']):>7}{median_text(ratios['cpu_rate']):>8}")
        print(line)
    line = (f"{'total':<20}{totals['fd']:>4}{totals['mars']:>6}{totals['both']:>6}"
            f"{median_text(ratios_all['time']):>7}{median_text(ratios_all['cpu']):>7}"
            f"{median_text(ratios_all['cost'], 3):>7}")
    if optimal:
        line += (f"{unequal_all:>7}{median_text(ratios_all['exp']):>7}"
                 f"{median_text(ratios_all['rate']):>7}{median_text(ratios_all['cpu_rate']):>8}")
    print(line)
    invalid = sum(row["status"] == "invalid-plan" for row in rows)
    print(f"plans printed: {sum(str(row['exit_code']) == '0' for row in rows)}, invalid: {invalid}")


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--benchmarks", default=str(ROOT.parent / "shared" / "benchmarks"))
    parser.add_argument("--reference", default=str(ROOT.parent / "shared" / "reference"))
    parser.add_argument("--mars", default=str(ROOT / "build" / "cli" / "mars"))
    parser.add_argument("--time-limit", type=int, default=300, help="seconds per run")
    parser.add_argument("--memory-limit", default="8G")
    parser.add_argument("--domains", default="", help="comma-separated domain names")
    parser.add_argument("--configs", default="default,optimal", help="default,optimal")
    parser.add_argument("--stop-domain-after-failure", action="store_true",
                        help="skip the rest of a domain after a run fails (as FD's reference "
                             "runs for A*): status not-run-after-limit")
    parser.add_argument("--only-reference-solved", action="store_true",
                        help="run only the problems the reference solved (the others get "
                             "status not-run-reference-unsolved): coverage against the "
                             "reference in a fraction of the time")
    parser.add_argument("--out", default=str(ROOT / "bench" / "results"))
    parser.add_argument("--report", metavar="TSV", nargs="+",
                        help="only print the comparison for result TSVs written before "
                             "(config and tier taken from the file name)")
    args = parser.parse_args()
    if args.report:
        for path in args.report:
            stem = Path(path).stem.removeprefix("plan-")
            config = stem.removesuffix("-hard")
            reference = CONFIGS[config]["reference"]
            if stem.endswith("-hard"):
                reference = reference.replace(".tsv", "-hard.tsv")
            print(open(path).readline().strip())
            report(config, list(read_tsv(path).values()), Path(args.reference) / reference)
        return
    if not Path(args.mars).exists():
        sys.exit(f"no mars binary at {args.mars} (build it, or pass --mars)")
    bench_dir = Path(args.benchmarks)
    if not bench_dir.is_dir():
        sys.exit(f"no benchmark folder at {bench_dir}")
    domains = {d for d in args.domains.split(",") if d}
    out_dir = Path(args.out)
    out_dir.mkdir(parents=True, exist_ok=True)
    for config in [c for c in args.configs.split(",") if c]:
        if config not in CONFIGS:
            sys.exit(f"unknown config {config} ({', '.join(CONFIGS)})")
        rows = []
        failed_domains = set()
        reference_name = CONFIGS[config]["reference"]
        if bench_dir.name.endswith("-hard"):
            reference_name = reference_name.replace(".tsv", "-hard.tsv")
        reference_path = Path(args.reference) / reference_name
        reference_rows = read_tsv(reference_path) if reference_path.exists() else {}
        load_at_start = os.getloadavg()[0]
        for domain_name, problem_name, domain, problem in instances(bench_dir, domains):
            ref_row = reference_rows.get((domain_name, problem_name))
            if args.only_reference_solved and not (ref_row and ref_row["solved"] == "yes"):
                row = dict.fromkeys(COLUMNS, "")
                row.update(domain=domain_name, problem=problem_name, solved="no",
                           status="not-run-reference-unsolved")
            elif args.stop_domain_after_failure and domain_name in failed_domains:
                row = dict.fromkeys(COLUMNS, "")
                row.update(domain=domain_name, problem=problem_name, solved="no",
                           status="not-run-after-limit")
            else:
                row = run_one(args.mars, domain, problem, config, args)
                row.update(domain=domain_name, problem=problem_name)
                if row["solved"] != "yes":
                    failed_domains.add(domain_name)
            row["config"] = CONFIGS[config]["name"]
            rows.append(row)
            print(f"{config} {domain_name} {problem_name}: {row['status']} "
                  f"cost={row['plan_cost']} t={row['total_time_s']}s", file=sys.stderr, flush=True)
        suffix = "-hard" if bench_dir.name.endswith("-hard") else ""
        tsv = out_dir / f"plan-{config}{suffix}.tsv"
        with open(tsv, "w") as f:
            selection = ("; only problems the reference solved" if args.only_reference_solved
                         else "; domains stop after a failure" if args.stop_domain_after_failure
                         else "")
            f.write(f"# mars plan {' '.join(CONFIGS[config]['args']) or '(default)'}; limits "
                    f"{args.time_limit}s/{args.memory_limit} per run; one at a time{selection}; "
                    f"load average at start {load_at_start:.2f}, at end "
                    f"{os.getloadavg()[0]:.2f}; "
                    f"{time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}\n")
            writer = csv.DictWriter(f, fieldnames=COLUMNS, delimiter="\t")
            writer.writeheader()
            writer.writerows(rows)
        print(f"wrote {tsv}", file=sys.stderr)
        report(config, rows, reference_path)


if __name__ == "__main__":
    main()
