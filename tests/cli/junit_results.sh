#!/usr/bin/env bash
# `esv regress --junit` and `esv run --junit` write JUnit XML that an independent reader
# (python3-junitparser) reads back with the right counts: the CI campaigns pass every testcase; a
# planted violation (bounds scaled by 0.5) is a failed testcase with its count; a drift beyond
# tolerance is a failed baseline testcase naming the figure; an unwritable --junit path is refused
# before any work (exit 2, one line).
set -euo pipefail
esv="$1"; root="$2"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
selftest="$root/tests/data/regress_selftest"
name=ci_cor3_ex41
status() { set +e; "$@" > "$tmp/out" 2> "$tmp/err"; echo $?; set -e; }

# read_junit FILE: "tests failures skipped" summed over the suites, then one line per non-passing case.
read_junit() {
  /usr/bin/python3 - "$1" <<'PY'
import sys
from junitparser import JUnitXml, Failure, Skipped
xml = JUnitXml.fromfile(sys.argv[1])
suites = list(xml) if hasattr(xml, "__iter__") else [xml]
tests = failures = skipped = 0
lines = []
for s in suites:
    for c in s:
        tests += 1
        for r in c.result:
            if isinstance(r, Failure):
                failures += 1; lines.append(f"FAIL {s.name} / {c.name}: {r.message}")
            elif isinstance(r, Skipped):
                skipped += 1; lines.append(f"SKIP {s.name} / {c.name}: {r.message}")
print(tests, failures, skipped)
print("\n".join(lines))
PY
}

# 1. Every CI campaign at its committed baseline: 6 suites, 6 checks each, none failing.
rc=$(status "$esv" regress --campaigns "$root/campaigns/ci" --baselines "$root/results/baselines" \
  --out "$tmp/reg" --junit "$tmp/ci.xml")
[ "$rc" -eq 0 ] || { echo "regress: exit $rc"; cat "$tmp/out" "$tmp/err"; exit 1; }
read_junit "$tmp/ci.xml" > "$tmp/ci.txt"
[ "$(head -1 "$tmp/ci.txt")" = "36 0 0" ] || { echo "CI campaigns: $(cat "$tmp/ci.txt")"; exit 1; }

# 2. The planted violation: the run check fails with its count, and so does the counts baseline.
rc=$(status "$esv" regress --campaigns "$selftest" --baselines "$root/results/baselines" \
  --out "$tmp/reg" --junit "$tmp/bad.xml")
[ "$rc" -eq 1 ] || { echo "planted violation: exit $rc"; exit 1; }
read_junit "$tmp/bad.xml" > "$tmp/bad.txt"
grep -q "^FAIL selftest_bound_scale / envelope, ultimate bound and decay: [1-9][0-9]* of [0-9]* case(s) violate" "$tmp/bad.txt" ||
  { echo "no failed testcase for the violation: $(cat "$tmp/bad.txt")"; exit 1; }
grep -q "^FAIL selftest_bound_scale / baseline: present" "$tmp/bad.txt" ||
  { echo "the missing baseline is not a failed testcase: $(cat "$tmp/bad.txt")"; exit 1; }

# 3. A drift beyond tolerance (median conservatism +1e-4 relative): the statistics testcase fails,
#    naming the figure; the other testcases of the campaign pass.
mkdir "$tmp/b"
/usr/bin/python3 - "$root/results/baselines/$name.json" "$tmp/b/$name.json" <<'PY'
import json, sys
b = json.load(open(sys.argv[1]))
b["statistics"]["coordinates"][0]["conservatism"]["p50"] *= 1 + 1e-4
json.dump(b, open(sys.argv[2], "w"), indent=2)
PY
rc=$(status "$esv" regress --campaigns "$root/campaigns/ci/$name.toml" --baselines "$tmp/b" \
  --out "$tmp/reg" --junit "$tmp/drift.xml")
[ "$rc" -eq 1 ] || { echo "drift: exit $rc"; exit 1; }
read_junit "$tmp/drift.xml" > "$tmp/drift.txt"
[ "$(head -1 "$tmp/drift.txt")" = "6 1 0" ] || { echo "drift: $(cat "$tmp/drift.txt")"; exit 1; }
grep -q "^FAIL $name / baseline: conservatism statistics: 1 figure(s) beyond tolerance: statistics.coordinates\[1\].conservatism.p50" "$tmp/drift.txt" ||
  { echo "drift: $(cat "$tmp/drift.txt")"; exit 1; }

# 4. esv run --junit: three checks; the planted violation fails its testcase.
rc=$(status "$esv" run "$root/campaigns/ci/$name.toml" --out "$tmp/run" --progress never --junit "$tmp/run.xml")
[ "$rc" -eq 0 ] && [ "$(read_junit "$tmp/run.xml" | head -1)" = "3 0 0" ] || { echo "run --junit: rc $rc"; exit 1; }
rc=$(status "$esv" run "$selftest/selftest_bound_scale.toml" --out "$tmp/runbad" --progress never --junit "$tmp/runbad.xml")
[ "$rc" -eq 1 ] && [ "$(read_junit "$tmp/runbad.xml" | head -1)" = "3 1 0" ] || { echo "run --junit, violation: rc $rc"; exit 1; }

# 5. A --junit path that cannot be written is refused first: nothing runs, one line, exit 2.
rc=$(status "$esv" run "$root/campaigns/ci/$name.toml" --out "$tmp/never" --progress never --junit "$tmp/no/such/dir/j.xml")
[ "$rc" -eq 2 ] && [ "$(wc -l < "$tmp/err")" -eq 1 ] && grep -q -- "--junit" "$tmp/err" || { echo "bad --junit: rc $rc: $(cat "$tmp/err")"; exit 1; }
[ ! -e "$tmp/never/cases.csv" ] || { echo "the run started before the --junit path was checked"; exit 1; }
echo ok
