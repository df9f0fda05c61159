#!/usr/bin/env bash
# Formats the C++ sources with clang-format (.clang-format at the top). With --check it
# changes nothing, lists the files that differ and exits 1 when there are any (.ci/run).
# Usage: scripts/format.sh [--check] [PATH...]   (default: every tracked .cpp and .h)
set -euo pipefail
cd "$(dirname "$0")/.."
check=0
if [ "${1:-}" = "--check" ]; then check=1; shift; fi


mapfile -t files < <(git ls-files -- "${@:-.}" | grep -E '\.(cpp|h)$' || true)
if ((check)); then
  differ=()
  for f in "${files[@]}"; do
    clang-format --dry-run -Werror "$f" >/dev/null 2>&1 || differ+=("$f")
  done
  if ((${#differ[@]})); then
    printf 'not clang-formatted (run scripts/format.sh): %s\n' "${differ[@]}" >&2
    exit 1
  fi
  echo "clang-format: ${#files[@]} files formatted"
else
  clang-format -i "${files[@]}"
fi
