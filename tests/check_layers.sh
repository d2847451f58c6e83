#!/bin/sh
# The layers of STYLE.md, checked on the sources: core <- models, core <- solvers, both <-
# solvers/analysis and solvers/inverse <- tools. Each folder's files may include only the
# folders below it (and their own; test support in tests/support stays out of them all);
# prints every include that runs upward and exits 1 if any.
# usage: check_layers.sh SOURCE_DIR
set -eu
root=$1
status=0
check() {  # check FOLDER ALLOWED_REGEX
  for f in "$root"/$1/*.hpp "$root"/$1/*.cpp; do
    [ -e "$f" ] || continue
    sed -n 's/^#include "\([^"]*\)".*/\1/p' "$f" | while read -r inc; do
      if ! echo "$inc" | grep -Eq "$2"; then
        echo "upward include: ${f#"$root"/} -> $inc"
        echo x >> "$tmp"
      fi
    done
  done
}
tmp=$(mktemp)
trap 'rm -f "$tmp"' EXIT
check core '^core/'
check models '^(core|models)/'
check solvers '^(core/|solvers/[a-z0-9_]+\.hpp$)'
check solvers/analysis '^(core/|models/|solvers/[a-z0-9_]+\.hpp$|solvers/analysis/)'
check solvers/inverse '^(core/|models/|solvers/[a-z0-9_]+\.hpp$|solvers/inverse/)'
check tools '^(core|models|solvers|tools)/'
if [ -s "$tmp" ]; then status=1; else echo "layers: no upward include"; fi
exit $status
