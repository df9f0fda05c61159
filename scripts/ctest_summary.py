#!/usr/bin/env python3
"""Passes CTest's output through and ends it with what ran: passed, skipped and failed.

CTest counts a skipped test as passed ("100% tests passed" with 55 of them skipped because
the benchmark PDDL is absent); this filter drops that line and says the three numbers, the
skipped ones named. Exit 1 when a test failed or none ran. Usage: ctest ... | ctest_summary.py
"""
import re
import sys

# "12/340 Test  #7: core_limits .....   Passed    0.01 sec", "***Skipped", "***Failed", ...
# The name runs to the last run of padding dots (a name may hold dots: "reads .sas", "s0..s3").
RESULT = re.compile(r"^\s*\d+/\d+ Test\s+#\d+: (.*) \.+(?:\s+|\*\*\*)(Not Run|\w+)")


def main():
    passed, skipped, failed = [], [], []
    source = open(sys.argv[1], encoding="utf-8") if len(sys.argv) > 1 else sys.stdin
    for line in source:
        if re.match(r"^\d+% tests passed, ", line):
            continue
        sys.stdout.write(line)
        sys.stdout.flush()
        m = RESULT.match(line)
        if not m:
            continue
        name, outcome = m.group(1), m.group(2)
        if outcome == "Passed":
            passed.append(name)
        elif outcome == "Skipped" or outcome == "Not Run":
            skipped.append(name)
        else:
            failed.append(name)
    total = len(passed) + len(skipped) + len(failed)
    print(f"\n{total} tests: {len(passed)} passed, {len(skipped)} skipped, {len(failed)} failed")
    if skipped:
        print("skipped (each says why in its output; the benchmark PDDL is read from "
              "MARS_BENCHMARKS_DIR): " + ", ".join(skipped))
    if failed:
        print("failed: " + ", ".join(failed))
    return 1 if failed or total == 0 else 0


if __name__ == "__main__":
    sys.exit(main())
