#!/usr/bin/env python3
"""T' at scale: `mars extend` over the plans of the benchmark set.

For every problem: `mars plan` (its plan), then `mars extend plan.json -o ts.mars` with the
default budgets, measured as a command (wall time, CPU time (user + sys) and peak resident
memory of the child). Per plan: length, seeds of each situation (tried / connected /
unconnected / cut / untried), states, transitions, bytes per state, file size, time, CPU,
peak memory; then the goals (every plan up to 1 500 steps with all seeds tried and none cut,
each within 60 s and 2 GiB), which plans miss them and why (the time limit left seeds
untried, or the per-seed budget cut them), and how time, CPU and memory grow with plan length
(slope of a log-log fit). On a machine shared with other work the wall clock follows the
load; the CPU time is what the extension cost.

  python3 bench/extend.py                                   # all of ../shared/benchmarks
  python3 bench/extend.py --domains logistics00,depot --extend-args "--events kernel"
  python3 bench/extend.py --output bench/results/extend.tsv --plans /tmp/mars-plans

Standard library only. One process at a time; the TSV header records the machine's load.
"""
import argparse
import math
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from ts_meta import read_meta  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
COLUMNS = ["domain", "problem", "plan_length", "seeds_no_effect", "tried_no_effect",
           "connected_no_effect", "unconnected_no_effect", "cut_no_effect", "seeds_exogenous",
           "tried_exogenous", "connected_exogenous", "unconnected_exogenous", "cut_exogenous",
           "states", "transitions", "bytes_per_state", "file_bytes", "extend_time_s",
           "extend_cpu_s", "peak_memory_kb", "time_limit_hit", "exit_code"]


def run_measured(cmd, timeout):
    """Runs `cmd`; returns (exit code, wall seconds, CPU seconds, peak RSS of the child in KiB)."""
    start = time.perf_counter()
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    try:
        _, status, usage = os.wait4(proc.pid, 0)
    except KeyboardInterrupt:
        proc.kill()
        raise
    wall = time.perf_counter() - start
    proc.stderr.close()
    code = os.waitstatus_to_exitcode(status)
    return code, wall, usage.ru_utime + usage.ru_stime, usage.ru_maxrss


def instances(bench_dir, domains):
    out = []
    for folder in sorted(p for p in bench_dir.iterdir() if p.is_dir()):
        if domains and folder.name not in domains:
            continue
        for problem in sorted(folder.glob("p*.pddl")):
            d = folder / f"domain-{problem.stem}.pddl"
            out.append((folder.name, problem.stem, d if d.exists() else folder / "domain.pddl", problem))
    return out


def sums(steps, situation):
    keys = ("seeds", "tried", "connected", "unconnected", "cut")
    return {k: sum(s[situation][k] for s in steps) for k in keys}


def loglog_slope(points):
    points = [(math.log(x), math.log(y)) for x, y in points if x > 0 and y > 0]
    if len(points) < 3:
        return float("nan")
    mx = statistics.mean(p[0] for p in points)
    my = statistics.mean(p[1] for p in points)
    sxx = sum((p[0] - mx) ** 2 for p in points)
    return sum((p[0] - mx) * (p[1] - my) for p in points) / sxx if sxx else float("nan")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--mars", default=str(ROOT / "build" / "cli" / "mars"))
    ap.add_argument("--benchmarks", default=os.environ.get("MARS_BENCHMARKS_DIR", str(ROOT.parent / "shared" / "benchmarks")))
    ap.add_argument("--domains", default="", help="comma-separated; default all")
    ap.add_argument("--plan-time-limit", default="60s")
    ap.add_argument("--time-limit", type=float, default=60, help="seconds per extension (the goal)")
    ap.add_argument("--memory-limit", default="2G", help="per extension (the goal)")
    ap.add_argument("--max-length", type=int, default=1500, help="plans up to this many steps are held to the goals")
    ap.add_argument("--extend-args", default="", help="extra arguments for mars extend")
    ap.add_argument("--output", help="write the rows as TSV here")
    ap.add_argument("--plans", help="keep the plans here (DOMAIN-PROBLEM.plan.json), reused when present")
    args = ap.parse_args()
    bench = Path(args.benchmarks)
    if not bench.is_dir():
        sys.exit(f"benchmark folder {bench} not found (set --benchmarks or MARS_BENCHMARKS_DIR)")
    load_start = os.getloadavg()[0]
    if args.plans:
        Path(args.plans).mkdir(parents=True, exist_ok=True)
    rows = []
    with tempfile.TemporaryDirectory(prefix="mars-extend-bench-") as tmp:
        tmp = Path(tmp)
        for domain_name, problem_name, domain, problem in instances(bench, set(filter(None, args.domains.split(",")))):
            tag = f"{domain_name}/{problem_name}"
            plan = Path(args.plans) / f"{domain_name}-{problem_name}.plan.json" if args.plans else tmp / "plan.json"
            code = 0
            if not plan.exists():
                code = subprocess.run([args.mars, "-q", "plan", str(domain), str(problem), "-o", str(plan),
                                       "--time-limit", args.plan_time_limit],
                                      stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL).returncode
            if code != 0:
                print(f"{tag}: no plan (mars plan exit {code}), skipped", file=sys.stderr)
                continue
            ts = tmp / "ts.mars"
            code, wall, cpu, rss = run_measured(
                [args.mars, "-q", "extend", str(plan), "-o", str(ts), "--time-limit", f"{args.time_limit}s",
                 "--memory-limit", args.memory_limit] + args.extend_args.split(), timeout=None)
            row = {"domain": domain_name, "problem": problem_name, "extend_time_s": round(wall, 3),
                   "extend_cpu_s": round(cpu, 3), "peak_memory_kb": rss, "exit_code": code}
            if code == 0:
                meta = read_meta(ts)
                f = meta["figures"]
                ne, ex = sums(f["steps"], "no_effect"), sums(f["steps"], "exogenous")
                row.update({"plan_length": len(meta["plan"]["operators"]),
                            "states": f["states"], "transitions": f["transitions"],
                            "bytes_per_state": f["bytes_per_state"], "file_bytes": ts.stat().st_size,
                            "time_limit_hit": int(f["time_limit_hit"])})
                for key, c in (("no_effect", ne), ("exogenous", ex)):
                    row[f"seeds_{key}"] = c["seeds"]
                    for k in ("tried", "connected", "unconnected", "cut"):
                        row[f"{k}_{key}"] = c[k]
            rows.append(row)
            print(f"{tag}: {row.get('plan_length', '?')} steps, "
                  f"{row.get('connected_no_effect', 0) + row.get('connected_exogenous', 0)} connected, "
                  f"{row.get('cut_no_effect', 0) + row.get('cut_exogenous', 0)} cut of "
                  f"{row.get('seeds_no_effect', 0) + row.get('seeds_exogenous', 0)} seeds, "
                  f"{row.get('states', 0)} states, {wall:.2f}s (CPU {cpu:.2f}s), {rss / 1024:.0f} MiB", file=sys.stderr)
    load_end = os.getloadavg()[0]
    if args.output:
        with open(args.output, "w") as out:
            out.write(f"# mars extend (defaults{' ' + args.extend_args if args.extend_args else ''}); "
                      f"limits {args.time_limit:g}s/{args.memory_limit}; load average {load_start:.2f} at "
                      f"start, {load_end:.2f} at end; {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}\n")
            out.write("\t".join(COLUMNS) + "\n")
            for r in rows:
                out.write("\t".join(str(r.get(c, "")) for c in COLUMNS) + "\n")
    summarize(rows, args)


def summarize(rows, args):
    done = [r for r in rows if r["exit_code"] == 0]
    held = [r for r in done if r["plan_length"] <= args.max_length]

    def untried(r):
        return (r["seeds_no_effect"] - r["tried_no_effect"]) + (r["seeds_exogenous"] - r["tried_exogenous"])

    def cut(r):
        return r["cut_no_effect"] + r["cut_exogenous"]

    def within(r, seconds_key):
        return r[seconds_key] <= args.time_limit and r["peak_memory_kb"] <= 2 * 1024 * 1024

    seeds = sum(r["seeds_no_effect"] + r["seeds_exogenous"] for r in held)
    print(f"\n{len(done)} plans extended ({len(rows) - len(done)} failed); {len(held)} of up to {args.max_length} steps "
          f"(longest {max((r['plan_length'] for r in done), default=0)}):")
    print(f"  all seeds tried, none cut: {sum(1 for r in held if untried(r) == 0 and cut(r) == 0)} of {len(held)} plans")
    print(f"  seeds: {seeds} in all, {sum(cut(r) for r in held)} cut by a budget "
          f"({100 * sum(cut(r) for r in held) / max(1, seeds):.1f}%), {sum(untried(r) for r in held)} untried")
    print(f"  within {args.time_limit:g} s and 2 GiB: wall clock {sum(1 for r in held if within(r, 'extend_time_s'))} "
          f"of {len(held)}, CPU {sum(1 for r in held if within(r, 'extend_cpu_s'))} of {len(held)}; all of them with "
          f"every seed tried and none cut: {sum(1 for r in held if within(r, 'extend_cpu_s') and untried(r) == 0 and cut(r) == 0)}")
    if done:
        print(f"  time: median {statistics.median(r['extend_time_s'] for r in done):.2f}s, "
              f"max {max(r['extend_time_s'] for r in done):.2f}s; CPU: median "
              f"{statistics.median(r['extend_cpu_s'] for r in done):.2f}s, max {max(r['extend_cpu_s'] for r in done):.2f}s; "
              f"peak memory: median {statistics.median(r['peak_memory_kb'] for r in done) / 1024:.0f} MiB, max "
              f"{max(r['peak_memory_kb'] for r in done) / 1024:.0f} MiB")
        print(f"  bytes per state: median {statistics.median(r['bytes_per_state'] for r in done):.0f}")
        print(f"  growth with plan length (log-log slope): time {loglog_slope([(r['plan_length'], r['extend_time_s']) for r in done]):.2f}, "
              f"CPU {loglog_slope([(r['plan_length'], r['extend_cpu_s']) for r in done]):.2f}, "
              f"memory {loglog_slope([(r['plan_length'], r['peak_memory_kb']) for r in done]):.2f}, "
              f"states {loglog_slope([(r['plan_length'], r['states']) for r in done]):.2f}")
    limited = [r for r in held if r.get("time_limit_hit")]
    if limited:
        print("  stopped by the time limit (seeds untried): " + ", ".join(
            f"{r['domain']}/{r['problem']} ({r['plan_length']} steps, {untried(r)} untried, CPU {r['extend_cpu_s']:.0f}s)"
            for r in limited))
    worst = sorted(held, key=lambda r: -cut(r))[:10]
    print("  most seeds cut by the per-seed budget: " + ", ".join(f"{r['domain']}/{r['problem']} {cut(r)}"
                                                               for r in worst if cut(r)))
    failed = [r for r in rows if r["exit_code"] != 0]
    if failed:
        print("  failed: " + ", ".join(f"{r['domain']}/{r['problem']} exit {r['exit_code']}" for r in failed))


if __name__ == "__main__":
    main()
