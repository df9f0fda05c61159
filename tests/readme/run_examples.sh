#!/usr/bin/env bash
# Runs every command of the README's ```sh blocks that starts with `mars`, as printed, in a
# fresh folder holding the source's domains/, problems/ and examples/, with the built mars first on
# the PATH. Fails on the first command that fails; exits 77 (CTest: skipped) only when a
# tool a command pipes into (dot) is missing and everything else passed.
# Usage: run_examples.sh MARS_BINARY SOURCE_DIR
set -euo pipefail
mars_bin=$(realpath "$1")
src=$(realpath "$2")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
ln -s "$src/domains" "$work/domains"
ln -s "$src/problems" "$work/problems"
ln -s "$src/examples" "$work/examples"
mkdir "$work/bin"
ln -s "$mars_bin" "$work/bin/mars"
export PATH="$work/bin:$PATH"

awk '/^```sh/ { inside = 1; next } /^```/ { inside = 0 } inside && /^mars / { print }' \
  "$src/README.md" > "$work/commands"
count=$(wc -l < "$work/commands")
if [ "$count" -lt 4 ]; then
  echo "found only $count mars commands in the README's sh blocks" >&2
  exit 1
fi
cd "$work"
skipped=0
while IFS= read -r line; do
  if [[ $line == *"| dot "* ]] && ! command -v dot >/dev/null; then
    echo "skipped (graphviz's dot is not installed): $line"
    skipped=1
    continue
  fi
  echo "+ $line"
  if ! bash -o pipefail -c "$line" > "$work/out" 2> "$work/err"; then
    echo "README example failed: $line" >&2
    cat "$work/out" "$work/err" >&2
    exit 1
  fi
done < "$work/commands"
echo "$count README commands ran"
exit $((skipped ? 77 : 0))
