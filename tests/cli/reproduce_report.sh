#!/usr/bin/env bash
# esv reproduce writes REPRODUCTION.md with every table and a cause for each difference.
set -euo pipefail
esv="$1"; root="$2"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
(cd "$root" && "$esv" reproduce --out "$tmp") | grep -q "printed numbers match"
md="$tmp/REPRODUCTION.md"
for t in "Table 1" "Table 2" "Table 3" "Table 4" "Table 5" "Table 6" "eq16"; do
  grep -q "^## $t" "$md" || { echo "missing $t"; exit 1; }
done
# every "differs" row has a cause
if grep '| differs |  |' "$md"; then echo "a difference without a cause"; exit 1; fi
cmp -s "$md" "$root/results/paper/REPRODUCTION.md" || { echo "results/paper/REPRODUCTION.md is stale: rerun esv reproduce"; exit 1; }
echo ok
