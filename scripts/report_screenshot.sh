#!/usr/bin/env bash
# Writes docs/run-report.png, the README's picture of a run: the README's `mars run` of the
# Mars team with the Python executors, its --report rendered by headless Chromium.
# Usage: scripts/report_screenshot.sh [MARS_BINARY]   (default: build/cli/mars)
set -euo pipefail
cd "$(dirname "$0")/.."
mars=$(realpath "${1:-build/cli/mars}")
browser=$(command -v chromium || command -v chromium-browser) ||
  { echo "needs headless Chromium (apt-get install chromium)" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$mars" -q run domains/mars/domain.pddl problems/mars/team.pddl --agents rover-a,rover-b,lander-l \
  --executor-cmd "python3 examples/executor/mars_executor.py --agent {agent} --scenario problems/mars/team-scenario.json" \
  --report "$work/run.html" >/dev/null 2>"$work/err" || { cat "$work/err" >&2; exit 1; }
"$browser" --headless --no-sandbox --disable-gpu --no-first-run --hide-scrollbars \
  --user-data-dir="$work/profile" --window-size=1200,820 --screenshot="$work/run.png" \
  "file://$work/run.html" >/dev/null 2>&1
mv "$work/run.png" docs/run-report.png
echo "wrote docs/run-report.png" >&2
