#!/usr/bin/env bash
# The main job on the paper's Mars example (section 4): check the PDDL.
set -euo pipefail
cd "$(dirname "$0")/.."
mars=build/cli/mars
domain=domains/mars/domain.pddl
problem=problems/mars/paper.pddl

echo "== mars check $domain $problem"
$mars check "$domain" "$problem"
