#!/bin/sh
# The product's text speaks of the product as it is, never of how its work was organised: no
# tracked file (git ls-files) holds the word the rounds of work were named by, in any case.
# The word is assembled below from two parts, so this file does not hold it either and the
# check has no exception. Prints each line that holds it and exits 1 if any. Outside a git
# checkout (a tarball) every file under SOURCE_DIR but build folders is checked.
# usage: check_words.sh SOURCE_DIR
set -eu
cd "$1"
word="ses""sion"
found=$(mktemp)
trap 'rm -f "$found"' EXIT
if git rev-parse --is-inside-work-tree > /dev/null 2>&1; then
  git grep -Iin "$word" -- . > "$found" || true
else
  grep -rIin "$word" --exclude-dir='build*' --exclude-dir=.git . > "$found" || true
fi
if [ -s "$found" ]; then
  cat "$found"
  echo "words: $(wc -l < "$found") lines say \"$word\"" >&2
  exit 1
fi
echo "words: no tracked file says \"$word\""
