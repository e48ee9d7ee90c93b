#!/usr/bin/env bash
# Copies results/table4/<preset>/table4.md into README.md between the markers
# <!-- table4:PRESET --> and <!-- /table4:PRESET -->, and results/tuned/<preset>/tuned.md between
# <!-- tuned:PRESET --> and <!-- /tuned:PRESET -->, and results/stress/impulse_1N/<preset>/summary.md between
# <!-- stress:PRESET --> and <!-- /stress:PRESET -->, and results/tuned/ctms/front.md between <!-- front:ctms -->
# and <!-- /front:ctms -->, so the README shows what the last run wrote.
set -euo pipefail
cd "$(dirname "$0")/.."
copy() {  # copy KIND PRESET FILE: the file's lines, without its title, between the KIND:PRESET markers
  local kind=$1 preset=$2 table=$3
  [ -f "$table" ] || return 0
  tmp=$(mktemp)
  awk -v start="<!-- $kind:$preset -->" -v stop="<!-- /$kind:$preset -->" -v file="$table" '
    $0 == start {
      print
      # The tuning section under each table4.md (its figures are relative to that file) has its own place here.
      while ((getline line < file) > 0) { if (line ~ /^## Every controller tuned/) break; if (line !~ /^# /) print line }
      skip = 1; next
    }
    $0 == stop { skip = 0 }
    !skip { print }
  ' README.md > "$tmp"
  mv "$tmp" README.md
}
copy front ctms results/tuned/ctms/front.md
for preset in paper ctms; do
  copy stress "$preset" "results/stress/impulse_1N/$preset/summary.md"
  copy table4 "$preset" "results/table4/$preset/table4.md"
  copy tuned "$preset" "results/tuned/$preset/tuned.md"
done
