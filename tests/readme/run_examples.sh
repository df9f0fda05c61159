#!/usr/bin/env bash
# Runs every command of the README's ```sh blocks that starts with `mars`, as printed, where
# a new user runs them: mars installed (`cmake --install BUILD_DIR`) into a fresh prefix, its
# bin/ first on the PATH, in the installed share/mars/ (the Mars example and the reference
# executor). Fails on the first command that fails; exits 77 (CTest: skipped) only when a
# tool a command pipes into (dot) is missing and everything else passed.
# Usage: run_examples.sh CMAKE BUILD_DIR SOURCE_DIR
set -euo pipefail
cmake_bin=$1
build=$(realpath "$2")
src=$(realpath "$3")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$cmake_bin" --install "$build" --prefix "$work/prefix" > "$work/install.log"
export PATH="$work/prefix/bin:$PATH"
share="$work/prefix/share/mars"
for needed in domains/mars problems/mars examples/executor/mars_executor.py; do
  if [ ! -e "$share/$needed" ]; then
    echo "not installed: share/mars/$needed" >&2
    exit 1
  fi
done

awk '/^```sh/ { inside = 1; next } /^```/ { inside = 0 } inside && /^mars / { print }' \
  "$src/README.md" > "$work/commands"
count=$(wc -l < "$work/commands")
if [ "$count" -lt 4 ]; then
  echo "found only $count mars commands in the README's sh blocks" >&2
  exit 1
fi
cd "$share"
skipped=0
while IFS= read -r line; do
  if [[ $line == *"| dot "* ]] && ! command -v dot >/dev/null; then
    echo "skipped (graphviz's dot is not installed): $line"
    skipped=1
    continue
  fi
  echo "+ $line"
  if ! bash -o pipefail -c "$line" > "$work/out" 2> "$work/err"; then
    echo "README example failed (in the installed share/mars/): $line" >&2
    cat "$work/out" "$work/err" >&2
    exit 1
  fi
done < "$work/commands"
echo "$count README commands ran in the installed share/mars/"
exit $((skipped ? 77 : 0))
