#!/usr/bin/env bash
# Copies results/table4/<preset>/table4.md into README.md between the markers
# <!-- table4:PRESET --> and <!-- /table4:PRESET -->, so the README shows what the last run wrote.
set -euo pipefail
cd "$(dirname "$0")/.."
for preset in paper ctms; do
  table="results/table4/$preset/table4.md"
  [ -f "$table" ] || continue
  tmp=$(mktemp)
  awk -v start="<!-- table4:$preset -->" -v stop="<!-- /table4:$preset -->" -v file="$table" '
    $0 == start { print; while ((getline line < file) > 0) if (line !~ /^# /) print line; skip = 1; next }
    $0 == stop { skip = 0 }
    !skip { print }
  ' README.md > "$tmp"
  mv "$tmp" README.md
done
