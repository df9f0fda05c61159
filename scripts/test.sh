#!/usr/bin/env bash
# Builds (warnings as errors) and runs the whole test suite with CTest; the last lines say
# how many tests passed, were skipped (and which) and failed (scripts/ctest_summary.py:
# CTest's own "100% tests passed" counts the skipped as passed).
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DMARS_WERROR=ON -DBUILD_TESTING=ON >/dev/null
cmake --build build -j"$(nproc)"
ctest --test-dir build -j"$(nproc)" --output-on-failure 2>&1 | python3 scripts/ctest_summary.py
