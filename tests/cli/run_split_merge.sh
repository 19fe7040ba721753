#!/usr/bin/env bash
# esv run --cases A:B: split ranges merge to the same summary statistics as one run, both when the
# second range resumes the first's folder and when two folders' rows are put together.
set -euo pipefail
esv="$1"; root="$2"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
sed -e 's/^cases = .*/cases = 12/' -e 's/^horizon = .*/horizon = 1000.0/' -e 's/^steps_per_period = .*/steps_per_period = 16/' \
  "$root"/campaigns/ci/ci_cor2_ex31.toml > "$tmp/c.toml"
"$esv" run "$tmp/c.toml" --out "$tmp/full" --threads 2 --progress never > /dev/null
# (a) 0:5 then 5:12 into the same folder
"$esv" run "$tmp/c.toml" --out "$tmp/ab" --cases 0:5 --threads 2 --progress never > /dev/null
"$esv" run "$tmp/c.toml" --out "$tmp/ab" --cases 5:12 --resume --threads 2 --progress never > /dev/null
# (b) 0:7 and 7:12 in two folders, rows put together, then --resume over the whole range runs none
"$esv" run "$tmp/c.toml" --out "$tmp/a" --cases 0:7 --progress never > /dev/null
"$esv" run "$tmp/c.toml" --out "$tmp/b" --cases 7: --progress never > /dev/null
mkdir "$tmp/m"; { cat "$tmp/b/cases.csv"; tail -n +3 "$tmp/a/cases.csv"; } > "$tmp/m/cases.csv"
"$esv" run "$tmp/c.toml" --out "$tmp/m" --resume --progress never | grep -q "0 run now, 12 resumed"
/usr/bin/python3 - "$tmp" <<'PY'
import json, sys
t = sys.argv[1]
load = lambda d: json.load(open(f"{t}/{d}/summary.json"))
full = load("full")
assert full["complete"] and full["statistics"]["cases"] == 12, full["statistics"]["cases"]
assert full["statistics"]["counts"]["pass"] > 0
for d in ("ab", "m"):
    s = load(d)
    assert s["statistics"] == full["statistics"], f"{d}: statistics differ from one run"
# a partial range is not the whole: its statistics differ (the comparison can fail)
part = load("a")
assert part["statistics"] != full["statistics"] and part["statistics"]["cases"] == 7
PY
echo ok
