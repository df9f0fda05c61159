#!/usr/bin/env python3
"""Runs `mars plan` (default configuration and --optimal) over the benchmark folder, validates
every plan with `mars validate`, writes TSVs in the columns of ../shared/reference/*.tsv and
prints coverage, median cost and time ratios against Fast Downward's reference figures.

  python3 bench/plan.py                       # both configs, 300 s / 8G per run
  python3 bench/plan.py --configs default --time-limit 60 --domains blocks,rovers
  python3 bench/plan.py --benchmarks ../shared/benchmarks-hard --configs default
  python3 bench/plan.py --configs anytime --time-limit 60 --fd ../fd/fast-downward.py

A benchmark folder named benchmarks-TIER is compared with the reference's *-TIER.tsv file
(benchmarks-hard: fd-lama-first-hard.tsv). Besides the reference's columns the TSV has
cpu_time_s (the mars process's user+system time, which a loaded machine inflates far less
than wall-clock time), first_cost (the first search's plan, before improvement) and found_by.

Fast Downward's `--alias lama` has no reference in ../shared/reference: `--configs fd-lama`
with `--fd DRIVER` runs it (and fd-lama-first) and writes bench/results/fd-lama[-TIER]-Ns.tsv,
which `--configs anytime` then reads as its reference at the same time limit (or runs FD
first when `--fd` is given and the file is missing).

Standard library only. One instance at a time (timings mean little on a loaded machine).
"""
import argparse
import csv
import json
import os
import re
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
           "sas_variables", "sas_operators", "exit_code", "cpu_time_s", "first_cost", "found_by", "improve_time_s",
           "improve_overrun_s"]
# "references": compared with each, the first is the one the goals are stated against.
CONFIGS = {
    "default": {"name": "mars-default", "args": [], "references": ["fd-lama-first"]},
    "optimal": {"name": "mars-optimal", "args": ["--optimal"], "references": ["fd-astar-lmcut"]},
    # The default's search alone, and LAMA's restarts until the time limit.
    "no-improve": {"name": "mars-no-improve", "args": ["--no-improve"],
                   "references": ["fd-lama-first"]},
    "anytime": {"name": "mars-anytime", "args": ["--anytime"],
                "references": ["fd-lama", "fd-lama-first"]},
    # For comparisons: the searches behind the default, by name.
    "lazy-ff": {"name": "mars-lazy-ff", "args": ["--search", "lazy-gbfs"],
                "references": ["fd-lama-first"]},
    "lama": {"name": "mars-lama", "args": ["--search", "lama"], "references": ["fd-lama-first"]},
    "no-fallback": {"name": "mars-no-fallback", "args": ["--no-fallback"],
                    "references": ["fd-lama-first"]},
    "lm-preferred": {"name": "mars-lm-preferred", "args": ["--landmark-preferred"],
                     "references": ["fd-lama-first"]},
    # Fast Downward itself (needs --fd), to measure references: its own rows, same columns.
    "fd-lama": {"name": "lama", "fd_alias": "lama", "references": ["fd-lama-first"]},
    "fd-lama-first": {"name": "lama-first", "fd_alias": "lama-first",
                      "references": ["fd-lama-first"]},
}
STATUS = {0: "solved", 10: "unsolvable", 11: "unsolvable", 12: "incomplete", 22: "memout",
          23: "timeout", 24: "timeout", 31: "bad-input", 32: "error", 34: "unsupported",
          36: "usage-error"}


def instances(bench_dir, domains, problems=()):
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


def tier_of(bench_dir):
    """"" for ../shared/benchmarks, "-hard" for benchmarks-hard, "-NAME" for benchmarks-NAME
    or any other folder NAME."""
    name = Path(bench_dir).resolve().name
    if name == "benchmarks":
        return ""
    return "-" + name.removeprefix("benchmarks-")


def validate(mars, domain, problem, plan_file, row):
    """mars validate on the plan file: an invalid plan is not solved."""
    check = subprocess.run([mars, "-q", "validate", str(domain), str(problem), str(plan_file)],
                           capture_output=True, text=True)
    if check.returncode == 0:
        row["solved"] = "yes"
    else:
        row["status"] = "invalid-plan"
        print(f"INVALID PLAN {domain} {problem}:\n{check.stdout}{check.stderr}", file=sys.stderr)


def run_one(mars, domain, problem, config, args):
    row = dict.fromkeys(COLUMNS, "")
    with tempfile.TemporaryDirectory(prefix="mars-bench-") as tmp:
        plan_json, plan_ipc = Path(tmp) / "plan.json", Path(tmp) / "plan.ipc"
        command = [mars, "-q", "plan", str(domain), str(problem), "-o", str(plan_json),
                   "--ipc", str(plan_ipc), "--time-limit", str(args.time_limit),
                   "--memory-limit", args.memory_limit] + CONFIGS[config]["args"]
        command += args.mars_args.split()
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
                    "sas_variables", "sas_operators", "first_cost", "found_by"):
            if key in summary:
                value = summary[key]
                row[key] = f"{value:.6f}" if isinstance(value, float) else value
        if code == 0:
            row["plan_length"] = summary.get("length", "")
            row["plan_cost"] = summary.get("cost", "")
            validate(mars, domain, problem, plan_ipc, row)
            improvement_times(plan_json, row)
        elif code not in STATUS:
            print(f"{problem}: exit {code}: {stderr[-2000:]}", file=sys.stderr)
    return row


def improvement_times(plan_json, row):
    """From plan.json's phases: the seconds spent improving (every improvement: from the end
    of the phase before its first phase, which carries its budget_s, to the end of its last,
    the default's restarts within the budget, "in_budget", among them) and the most any
    improvement took beyond its budget (negative: all within). Budgets are of the thread's
    CPU time, so both count phases' cpu_s (time_s, wall-clock, in files from before)."""
    try:
        phases = json.loads(Path(plan_json).read_text())["search"]["phases"]
    except (OSError, ValueError, KeyError):
        return
    improving = ("action-elimination", "plan-neighbourhood")
    clock = "cpu_s" if phases and "cpu_s" in phases[0] else "time_s"
    total, overrun, i = 0.0, None, 0
    while i < len(phases):
        if "budget_s" not in phases[i]:
            i += 1
            continue
        start = phases[i - 1][clock] if i > 0 else 0.0
        j = i
        while j + 1 < len(phases) and "budget_s" not in phases[j + 1] and \
                (phases[j + 1]["phase"] in improving or phases[j + 1].get("in_budget")):
            j += 1
        took = phases[j][clock] - start
        total += took
        over = took - phases[i]["budget_s"]
        overrun = over if overrun is None else max(overrun, over)
        i = j + 1
    if overrun is not None:
        row["improve_time_s"] = f"{total:.3f}"
        row["improve_overrun_s"] = f"{overrun:.3f}"


def last_number(pattern, text, kind=float):
    found = re.findall(pattern, text)
    return kind(found[-1]) if found else ""


def run_fd(mars, domain, problem, config, args):
    """Fast Downward's driver with the config's alias, under --overall-time-limit (CPU time,
    set by the driver as an rlimit) and --overall-memory-limit. An anytime alias writes
    PLAN.1, PLAN.2, ...: the last is the best; it counts as solved even when the limit ended
    the search."""
    row = dict.fromkeys(COLUMNS, "")
    with tempfile.TemporaryDirectory(prefix="fd-bench-") as tmp:
        plan = Path(tmp) / "sas_plan"
        # Resolved: the driver runs in a temporary directory, where a relative path is lost.
        command = [sys.executable, str(Path(args.fd).resolve()), "--alias", CONFIGS[config]["fd_alias"],
                   "--overall-time-limit", f"{args.time_limit}s",
                   "--overall-memory-limit", args.memory_limit, "--plan-file", str(plan),
                   str(domain.resolve()), str(problem.resolve())]
        start = time.monotonic()
        cpu_start = cpu_of_children()
        try:
            proc = subprocess.run(command, capture_output=True, text=True, cwd=tmp,
                                  timeout=args.time_limit * 2 + 60)
            code, out = proc.returncode, proc.stdout + proc.stderr
        except subprocess.TimeoutExpired as e:
            code, out = 23, (e.stdout or b"").decode(errors="replace")
        row["total_time_s"] = f"{time.monotonic() - start:.3f}"
        row["cpu_time_s"] = f"{cpu_of_children() - cpu_start:.3f}"
        row["exit_code"] = code
        row["status"] = STATUS.get(code, f"exit-{code}")
        row["solved"] = "no"
        row["translate_time_s"] = last_number(r"Done! \[([\d.]+)s CPU", out)
        row["search_time_s"] = last_number(r"Search time: ([\d.]+)s", out)
        row["expanded"] = last_number(r"Expanded (\d+) state", out, int)
        row["peak_memory_kb"] = last_number(r"Peak memory: (\d+) KB", out, int)
        row["sas_variables"] = last_number(r"\] Variables: (\d+)", out, int)
        row["sas_operators"] = last_number(r"\] Operators: (\d+)", out, int)
        plans = sorted(Path(tmp).glob("sas_plan*"),
                       key=lambda p: int(p.suffix[1:]) if p.suffix[1:].isdigit() else 0)
        if plans:
            text = plans[-1].read_text()
            row["plan_length"] = sum(line.startswith("(") for line in text.splitlines())
            row["plan_cost"] = last_number(r"; cost = (\d+)", text, int)
            row["first_cost"] = last_number(r"; cost = (\d+)", plans[0].read_text(), int)
            row["found_by"] = f"plan {len(plans)}"
            row["status"] = "solved"
            validate(mars, domain, problem, plans[-1], row)
    return row


def cpu_of_children():
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def read_tsv(path):
    with open(path) as f:
        lines = [line for line in f if not line.startswith("#")]
    return {(r["domain"], r["problem"]): r for r in csv.DictReader(lines, delimiter="\t")}


def header_of(path):
    with open(path) as f:
        first = f.readline().strip()
    return first if first.startswith("#") else ""


def reference_path(name, tier, args):
    """The reference `name` for the tier: ../shared/reference/NAME[-TIER].tsv, or one measured
    here, bench/results/NAME[-TIER]-<limit>s.tsv (the same time limit) or NAME[-TIER].tsv."""
    candidates = [Path(args.reference) / f"{name}{tier}.tsv",
                  Path(args.out) / f"{name}{tier}-{args.time_limit}s.tsv",
                  Path(args.out) / f"{name}{tier}.tsv"]
    for path in candidates:
        if path.exists():
            return path
    return None


def median_text(values, digits=2):
    return f"{statistics.median(values):.{digits}f}" if values else "-"


def report(config, rows, reference_path):
    """Per domain: coverage, and on problems both solve the medians of mars/FD ratios of
    total time (wall, and mars's cpu time against FD's wall) and plan cost (and of the first
    search's plan cost, when the rows have it); for --optimal also expansions and expansions
    per second of search time (wall, and mars's CPU time less translation against FD's
    search time)."""
    if reference_path is None:
        print(f"\n== {CONFIGS[config]['name']}: no reference for this tier ==")
        ref = {}
        reference_name = "-"
    else:
        ref = read_tsv(reference_path)
        reference_name = reference_path.name
        print(f"\n== {CONFIGS[config]['name']} vs {reference_name} ==")
        if header_of(reference_path):
            print(f"   (reference: {header_of(reference_path)[:160]})")
    optimal = config == "optimal"
    header = (f"{'domain':<20}{'FD':>4}{'mars':>6}{'both':>6}{'time':>7}{'cpu':>7}"
              f"{'cost':>7}{'first':>7}")
    if optimal:
        header += f"{'cost!=':>7}{'exp':>7}{'exp/s':>7}{'exp/cpu':>8}"
    print(header)
    per_domain = {}
    for row in rows:
        per_domain.setdefault(row["domain"], []).append(row)
    totals = {"fd": 0, "mars": 0, "both": 0}
    keys = ("time", "cpu", "cost", "first", "exp", "rate", "cpu_rate")
    ratios_all = {key: [] for key in keys}
    unequal_all = 0
    for domain, domain_rows in per_domain.items():
        counts = {"fd": 0, "mars": 0, "both": 0}
        ratios = {key: [] for key in keys}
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
            fd_cost = max(float(r["plan_cost"]), 1e-9)
            ratios["cost"].append(float(row["plan_cost"]) / fd_cost)
            if row.get("first_cost") not in (None, ""):
                ratios["first"].append(float(row["first_cost"]) / fd_cost)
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
                f"{median_text(ratios['cost'], 3):>7}{median_text(ratios['first'], 3):>7}")
        if optimal:
            line += (f"{unequal:>7}{median_text(ratios['exp']):>7}"
                     f"{median_text(ratios['rate']):>7}{median_text(ratios['cpu_rate']):>8}")
        print(line)
    line = (f"{'total':<20}{totals['fd']:>4}{totals['mars']:>6}{totals['both']:>6}"
            f"{median_text(ratios_all['time']):>7}{median_text(ratios_all['cpu']):>7}"
            f"{median_text(ratios_all['cost'], 3):>7}{median_text(ratios_all['first'], 3):>7}")
    if optimal:
        line += (f"{unequal_all:>7}{median_text(ratios_all['exp']):>7}"
                 f"{median_text(ratios_all['rate']):>7}{median_text(ratios_all['cpu_rate']):>8}")
    print(line)
    invalid = sum(row["status"] == "invalid-plan" for row in rows)
    print(f"plans printed: {sum(str(row['exit_code']) == '0' for row in rows)}, invalid: {invalid}")
    improved = [row for row in rows if row.get("improve_time_s") not in (None, "")]
    if improved:
        # Improvement must never make the search's plan worse, nor run past its budget (by
        # more than a neighbourhood's last poll of the clock).
        worse = [row for row in improved
                 if row.get("first_cost") not in (None, "") and
                 float(row["plan_cost"]) > float(row["first_cost"])]
        overruns = [float(row["improve_overrun_s"]) for row in improved]
        print(f"improved: {len(improved)} runs, improvement time median "
              f"{median_text([float(r['improve_time_s']) for r in improved], 3)} s, max "
              f"{max(float(r['improve_time_s']) for r in improved):.3f} s; most past its budget "
              f"{max(overruns):+.3f} s; plans worse than the search's: {len(worse)}")


def result_name(config, tier, args):
    """plan-CONFIG[-TIER].tsv; FD's runs are references, fd-ALIAS[-TIER]-Ns.tsv; an anytime
    run depends on its limit, plan-anytime[-TIER]-Ns.tsv."""
    if "fd_alias" in CONFIGS[config]:
        return f"{config}{tier}-{args.time_limit}s.tsv"
    limit = f"-{args.time_limit}s" if config == "anytime" else ""
    return f"plan-{config}{args.tag}{tier}{limit}.tsv"


def parse_result_name(path):
    """(config, tier, limit or None) back from a result file's name."""
    stem = Path(path).stem.removeprefix("plan-")
    config = max((c for c in CONFIGS if stem == c or stem.startswith(c + "-")), key=len)
    rest = stem[len(config):]
    match = re.search(r"-(\d+)s$", rest)
    limit = int(match.group(1)) if match else None
    if match:
        rest = rest[:match.start()]
    return config, rest, limit


def run_config(config, bench_dir, domains, args):
    """Runs one configuration over the folder; writes its TSV; returns the rows."""
    runner = run_fd if "fd_alias" in CONFIGS[config] else run_one
    if runner is run_fd and not args.fd:
        sys.exit(f"config {config} runs Fast Downward: give its driver with --fd")
    tier = tier_of(bench_dir)
    rows = []
    failed_domains = set()
    first_reference = reference_path(CONFIGS[config]["references"][0], tier, args)
    reference_rows = read_tsv(first_reference) if first_reference else {}
    load_at_start = os.getloadavg()[0]
    for domain_name, problem_name, domain, problem in instances(bench_dir, domains,
                                                                args.problem_set):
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
            row = runner(args.mars, domain, problem, config, args)
            row.update(domain=domain_name, problem=problem_name)
            if row["solved"] != "yes":
                failed_domains.add(domain_name)
        row["config"] = CONFIGS[config]["name"]
        rows.append(row)
        print(f"{config} {domain_name} {problem_name}: {row['status']} "
              f"cost={row['plan_cost']} t={row['total_time_s']}s", file=sys.stderr, flush=True)
    out_dir = Path(args.out)
    out_dir.mkdir(parents=True, exist_ok=True)
    tsv = out_dir / result_name(config, tier, args)
    with open(tsv, "w") as f:
        selection = ("; only problems the reference solved" if args.only_reference_solved
                     else "; domains stop after a failure" if args.stop_domain_after_failure
                     else "")
        if args.problem_set:
            selection += f"; problems {','.join(sorted(args.problem_set))}"
        if runner is run_fd:
            what = (f"Fast Downward {fd_version(args.fd)} --alias {CONFIGS[config]['fd_alias']}"
                    f" (bench/plan.py --fd); --overall-time-limit {args.time_limit}s (CPU time) "
                    f"--overall-memory-limit {args.memory_limit}")
        else:
            what = (f"mars plan {' '.join(CONFIGS[config]['args'] + args.mars_args.split())}"
                    .rstrip() + (" (default)" if not CONFIGS[config]["args"] else "") +
                    f"; limits {args.time_limit}s/{args.memory_limit} per run")
        f.write(f"# {what}; {bench_dir.resolve().name}; one at a time{selection}; load average "
                f"at start {load_at_start:.2f}, at end {os.getloadavg()[0]:.2f}; "
                f"{time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}\n")
        writer = csv.DictWriter(f, fieldnames=COLUMNS, delimiter="\t")
        writer.writeheader()
        writer.writerows(rows)
    print(f"wrote {tsv}", file=sys.stderr)
    return rows


def fd_version(driver):
    """The commit of the Fast Downward checkout the driver is in, when git knows it."""
    proc = subprocess.run(["git", "-C", str(Path(driver).resolve().parent), "rev-parse",
                           "--short=12", "HEAD"], capture_output=True, text=True)
    return f"aibasel/downward@{proc.stdout.strip()}" if proc.returncode == 0 else "(unknown)"


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--benchmarks", default=os.environ.get(
        "MARS_BENCHMARKS_DIR", str(ROOT.parent / "shared" / "benchmarks")))
    parser.add_argument("--reference", default=str(ROOT.parent / "shared" / "reference"))
    parser.add_argument("--mars", default=str(ROOT / "build" / "cli" / "mars"))
    parser.add_argument("--fd", default="", help="Fast Downward's fast-downward.py, to run "
                        "configs fd-lama and fd-lama-first (references)")
    parser.add_argument("--time-limit", type=int, default=300, help="seconds per run")
    parser.add_argument("--memory-limit", default="8G")
    parser.add_argument("--domains", default="", help="comma-separated domain names")
    parser.add_argument("--problems", default="",
                        help="comma-separated problem names (p09,p10): a subset of every domain")
    parser.add_argument("--configs", default="default,optimal",
                        help=f"comma-separated, of {', '.join(CONFIGS)}")
    parser.add_argument("--mars-args", default="",
                        help="more arguments for every mars plan run (experiments; the TSV's "
                             "first line records them)")
    parser.add_argument("--tag", default="", help="inserted in the result file name, e.g. -x")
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
                             "(config, tier and limit taken from the file name)")
    args = parser.parse_args()
    if args.report:
        for path in args.report:
            config, tier, limit = parse_result_name(path)
            if limit is not None:
                args.time_limit = limit
            print(header_of(path))
            rows = list(read_tsv(path).values())
            for name in CONFIGS[config]["references"]:
                report(config, rows, reference_path(name, tier, args))
        return
    if not Path(args.mars).exists():
        sys.exit(f"no mars binary at {args.mars} (build it, or pass --mars)")
    bench_dir = Path(args.benchmarks)
    if not bench_dir.is_dir():
        sys.exit(f"no benchmark folder at {bench_dir}")
    domains = {d for d in args.domains.split(",") if d}
    args.problem_set = {p for p in args.problems.split(",") if p}
    tier = tier_of(bench_dir)
    for config in [c for c in args.configs.split(",") if c]:
        if config not in CONFIGS:
            sys.exit(f"unknown config {config} ({', '.join(CONFIGS)})")
        # A reference Fast Downward can make is made first when it is missing.
        for name in CONFIGS[config]["references"]:
            if reference_path(name, tier, args) is None and args.fd and name in CONFIGS:
                run_config(name, bench_dir, domains, args)
        rows = run_config(config, bench_dir, domains, args)
        for name in CONFIGS[config]["references"]:
            report(config, rows, reference_path(name, tier, args))


if __name__ == "__main__":
    main()
