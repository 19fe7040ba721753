#!/usr/bin/env bash
# esv run: 1 and 2 threads give the same cases.csv rows (after sorting: completion order differs)
# and the same summary statistics, with the kernel that ran named in summary.json (the one
# ESV_KERNEL forces, when set: tests/kernel_forced.sh runs this once per implementation).
set -euo pipefail
esv="$1"; root="$2"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
sed -e 's/^cases = .*/cases = 10/' -e 's/^horizon = .*/horizon = 450.0/' -e 's/^steps_per_period = .*/steps_per_period = 16/' \
  "$root"/campaigns/ci/ci_thm1_known_ex32.toml > "$tmp/c.toml"
"$esv" run "$tmp/c.toml" --out "$tmp/t1" --threads 1 --progress never > /dev/null
"$esv" run "$tmp/c.toml" --out "$tmp/t2" --threads 2 --progress never > /dev/null
[ "$(wc -l < "$tmp/t1/cases.csv")" -eq 12 ] || { echo "expected 10 rows"; exit 1; }  # + identity, header
diff <(sort "$tmp/t1/cases.csv") <(sort "$tmp/t2/cases.csv") > /dev/null || { echo "rows differ between 1 and 2 threads"; exit 1; }
/usr/bin/python3 - "$tmp" <<'PY'
import json, os, sys
t = sys.argv[1]
a, b = (json.load(open(f"{t}/{d}/summary.json")) for d in ("t1", "t2"))
assert a["statistics"] == b["statistics"]
assert a["run"]["threads"] == 1 and b["run"]["threads"] == 2, (a["run"], b["run"])
assert a["run"]["kernel"] == b["run"]["kernel"] != "", (a["run"], b["run"])
forced = os.environ.get("ESV_KERNEL", "")
assert forced in ("", "auto") or a["run"]["kernel"] == forced, (forced, a["run"])
PY
echo ok
