#!/bin/sh
# The product's text speaks of the product as it is: no tracked file (git ls-files) holds the
# word "session", in any case. Prints each line that does and exits 1 if any. The same check
# by hand: git grep -Iin session -- . ':!tests/check_words.sh'
# The one exception: this file, which names the word. Outside a git checkout (a tarball) every
# file under SOURCE_DIR but build folders is checked.
# usage: check_words.sh SOURCE_DIR
set -eu
cd "$1"
exception='tests/check_words.sh'
found=$(mktemp)
trap 'rm -f "$found"' EXIT
if git rev-parse --is-inside-work-tree > /dev/null 2>&1; then
  git grep -Iin 'session' -- . ":!$exception" > "$found" || true
else
  grep -rIin 'session' --exclude-dir='build*' --exclude-dir=.git . | grep -v "^\./$exception:" \
      > "$found" || true
fi
if [ -s "$found" ]; then
  cat "$found"
  echo "words: $(wc -l < "$found") lines say \"session\" (only $exception may)" >&2
  exit 1
fi
echo "words: no tracked file says \"session\" (exception: $exception)"
