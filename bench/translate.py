#!/usr/bin/env python3
"""Times `mars translate` on every benchmark problem and compares it with Fast Downward.

For each problem under the benchmark folder the whole command (process start, parsing,
translation, writing output.sas) is run several times and the best wall time kept. The
TSV has the columns of ../shared/reference/fd-lama-first.tsv that apply, FD's values and
the ratios beside them; the summary gives the median and worst time ratio, the problems
slower than FD and the count mismatches beyond the bounds (operators within 2%,
variables at most FD + 10%). Python 3 standard library only.
"""
import argparse
import csv
import os
import statistics
import subprocess
import sys
import tempfile
import time

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def parse_args():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--benchmarks", default=os.environ.get(
        "MARS_BENCHMARKS_DIR", os.path.join(REPO, "..", "shared", "benchmarks")),
        help="benchmark folder (env MARS_BENCHMARKS_DIR; default ../shared/benchmarks)")
    p.add_argument("--reference", default=None,
                   help="folder of FD's TSVs (default: sibling 'reference' of the benchmarks)")
    p.add_argument("--reference-file", default="fd-lama-first.tsv")
    p.add_argument("--mars", default=os.environ.get(
        "MARS_BINARY", os.path.join(REPO, "build", "cli", "mars")), help="the mars binary")
    p.add_argument("--runs", type=int, default=3, help="runs per problem, best kept (default 3)")
    p.add_argument("--output", default=os.path.join(REPO, "bench", "results", "translate.tsv"))
    p.add_argument("--domains", nargs="*", help="only these domains")
    return p.parse_args()


def instances(bench_dir, only):
    for domain in sorted(os.listdir(bench_dir)):
        folder = os.path.join(bench_dir, domain)
        if not os.path.isdir(folder) or (only and domain not in only):
            continue
        for name in sorted(os.listdir(folder)):
            if not (name.startswith("p") and name.endswith(".pddl")):
                continue
            problem = name[:-5]
            dom = os.path.join(folder, "domain-%s.pddl" % problem)
            if not os.path.exists(dom):
                dom = os.path.join(folder, "domain.pddl")
            yield domain, problem, dom, os.path.join(folder, name)


def read_reference(path):
    rows = {}
    with open(path) as f:
        lines = [line for line in f if not line.startswith("#")]
    for row in csv.DictReader(lines, delimiter="\t"):
        rows[(row["domain"], row["problem"])] = row
    return rows


def sas_counts(path):
    """(variables, operators) of an output.sas file."""
    with open(path) as f:
        lines = f.read().split("\n")
    i = lines.index("end_metric") + 1
    variables = int(lines[i])
    j = len(lines) - 1
    while lines[j] != "end_operator" and lines[j] != "end_goal":
        j -= 1
    # the operator count is the line after end_goal
    k = lines.index("end_goal") + 1
    return variables, int(lines[k])


def run_once(cmd):
    start = time.perf_counter()
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _, status, usage = os.wait4(proc.pid, 0)
    elapsed = time.perf_counter() - start
    err = proc.stderr.read().decode(errors="replace")
    proc.stderr.close()
    proc.returncode = os.waitstatus_to_exitcode(status)
    return elapsed, proc.returncode, usage.ru_maxrss, err, usage.ru_utime + usage.ru_stime


def ratio(a, b):
    return a / b if b else float("nan")


def main():
    args = parse_args()
    bench = os.path.abspath(args.benchmarks)
    if not os.path.isdir(bench):
        print("benchmark folder %s is absent: nothing to measure (set --benchmarks or "
              "MARS_BENCHMARKS_DIR)" % bench)
        return 2
    ref_dir = args.reference or os.path.join(os.path.dirname(bench), "reference")
    ref_path = os.path.join(ref_dir, args.reference_file)
    reference = read_reference(ref_path) if os.path.exists(ref_path) else {}
    if not reference:
        print("reference %s is absent: no comparison with Fast Downward" % ref_path)
    if not os.path.exists(args.mars):
        print("mars binary %s not found (build it or pass --mars)" % args.mars)
        return 2
    os.makedirs(os.path.dirname(os.path.abspath(args.output)), exist_ok=True)
    load = os.getloadavg()
    columns = ["domain", "problem", "translate_time_s", "sas_variables", "sas_operators",
               "peak_memory_kb", "exit_code", "fd_translate_time_s", "fd_sas_variables",
               "fd_sas_operators", "time_ratio", "cpu_time_s", "cpu_ratio", "variables_ratio", "operators_ratio",
               "operators_ok", "variables_ok"]
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        out_sas = os.path.join(tmp, "output.sas")
        for domain, problem, dom, prob in instances(bench, args.domains):
            cmd = [args.mars, "-q", "translate", dom, prob, "-o", out_sas]
            best, code, rss, err, cpu = None, 0, 0, "", None
            for _ in range(args.runs):
                elapsed, code, rss1, err, cpu1 = run_once(cmd)
                best = elapsed if best is None else min(best, elapsed)
                cpu = cpu1 if cpu is None else min(cpu, cpu1)
                rss = max(rss, rss1)
                if code != 0:
                    break
            row = {"domain": domain, "problem": problem, "translate_time_s": "%.4f" % best,
                   "cpu_time_s": "%.4f" % cpu,
                   "peak_memory_kb": rss, "exit_code": code}
            if code == 0:
                row["sas_variables"], row["sas_operators"] = sas_counts(out_sas)
            else:
                print("%s %s: exit %d: %s" % (domain, problem, code, err.strip()[:300]))
                row["sas_variables"] = row["sas_operators"] = ""
            ref = reference.get((domain, problem))
            if ref and code == 0:
                fd_t, fd_v, fd_o = float(ref["translate_time_s"]), int(ref["sas_variables"]), \
                    int(ref["sas_operators"])
                row.update(fd_translate_time_s=ref["translate_time_s"], fd_sas_variables=fd_v,
                           fd_sas_operators=fd_o,
                           time_ratio="%.3f" % ratio(best, fd_t),
                           cpu_ratio="%.3f" % ratio(cpu, fd_t),
                           variables_ratio="%.3f" % ratio(row["sas_variables"], fd_v),
                           operators_ratio="%.3f" % ratio(row["sas_operators"], fd_o),
                           operators_ok=int(abs(row["sas_operators"] - fd_o) <= 0.02 * fd_o),
                           variables_ok=int(row["sas_variables"] <= 1.10 * fd_v))
            rows.append(row)
            print("%-16s %-4s %8.4fs vars %5s ops %6s  %s" % (
                domain, problem, best, row["sas_variables"], row["sas_operators"],
                ("FD %ss vars %s ops %s ratio %s" % (ref["translate_time_s"], ref["sas_variables"],
                                                     ref["sas_operators"], row.get("time_ratio")))
                if ref else ""), flush=True)
    with open(args.output, "w") as f:
        end_load = os.getloadavg()
        f.write("# mars translate, best of %d runs of the whole command (wall clock; cpu_time_s = "
                "least user+sys over the runs); load average at start %.2f %.2f %.2f, at end "
                "%.2f %.2f %.2f; %d CPUs; binary %s\n" % (
                    args.runs, load[0], load[1], load[2], end_load[0], end_load[1], end_load[2],
                    os.cpu_count(), args.mars))
        f.write("\t".join(columns) + "\n")
        for row in rows:
            f.write("\t".join(str(row.get(c, "")) for c in columns) + "\n")
    compared = [r for r in rows if r.get("time_ratio")]
    failed = [r for r in rows if r["exit_code"] != 0]
    print("\n%d problems, %d failed, %d compared with FD; results in %s" % (
        len(rows), len(failed), len(compared), args.output))
    if compared:
        ratios = [float(r["time_ratio"]) for r in compared]
        worst = max(compared, key=lambda r: float(r["time_ratio"]))
        print("time ratio mars/FD: median %.3f, worst %.3f (%s %s)" % (
            statistics.median(ratios), max(ratios), worst["domain"], worst["problem"]))
        cpu_ratios = [float(r["cpu_ratio"]) for r in compared]
        print("cpu time (user+sys) ratio mars/FD: median %.3f, worst %.3f (diagnostic: the "
              "wall time above includes waiting for a busy CPU)" % (
                  statistics.median(cpu_ratios), max(cpu_ratios)))
        slower = [r for r in compared if float(r["time_ratio"]) > 1.0]
        print("problems slower than FD: %d%s" % (len(slower), "".join(
            "\n  %s %s ratio %s" % (r["domain"], r["problem"], r["time_ratio"]) for r in slower)))
        bad_ops = [r for r in compared if not r["operators_ok"]]
        bad_vars = [r for r in compared if not r["variables_ok"]]
        print("operator counts beyond 2%%: %d%s" % (len(bad_ops), "".join(
            "\n  %s %s mars %s FD %s" % (r["domain"], r["problem"], r["sas_operators"],
                                        r["fd_sas_operators"]) for r in bad_ops)))
        print("variable counts above FD + 10%%: %d%s" % (len(bad_vars), "".join(
            "\n  %s %s mars %s FD %s" % (r["domain"], r["problem"], r["sas_variables"],
                                        r["fd_sas_variables"]) for r in bad_vars)))
        return 0 if not (failed or slower or bad_ops or bad_vars) and \
            statistics.median(ratios) <= 0.2 else 1
    return 0 if not failed else 1


if __name__ == "__main__":
    sys.exit(main())
