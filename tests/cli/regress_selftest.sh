#!/usr/bin/env bash
# esv regress can fail, and fails for each reason it promises:
#   1. a campaign whose bounds are scaled below the empirical maximum (checks.bound_scale = 0.5):
#      esv run exits 1 with violations, esv regress fails on it;
#   2. a baseline whose epsilon* is off by 1e-6 relative (analytic tolerance 1e-9);
#   3. a baseline whose median conservatism drifted by 1e-4 relative (statistics tolerance 1e-6);
#   4. a missing baseline; an unreadable baseline is bad input (exit 2).
# Controls: the unmodified baseline passes, and a 1e-8 conservatism drift is within tolerance, so
# each failure above comes from the edit.
set -euo pipefail
esv="$1"; root="$2"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
selftest="$root"/tests/data/regress_selftest
campaign="$root"/campaigns/ci/ci_cor3_ex41.toml      # the fastest CI campaign
name=ci_cor3_ex41

status() { set +e; "$@" > "$tmp/out" 2>&1; echo $? > "$tmp/rc"; set -e; cat "$tmp/rc"; }

# 1. bound scaled below the empirical maximum
rc=$(status "$esv" run "$selftest"/selftest_bound_scale.toml --out "$tmp/run" --progress never)
[ "$rc" -eq 1 ] || { echo "esv run on the scaled bound: expected 1, got $rc"; cat "$tmp/out"; exit 1; }
grep -Eq " [1-9][0-9]* violation" "$tmp/out" || { cat "$tmp/out"; exit 1; }
ls "$tmp/run/counterexamples/"*.json > /dev/null
rc=$(status "$esv" regress --campaigns "$selftest" --baselines "$root"/results/baselines --out "$tmp/reg")
[ "$rc" -eq 1 ] || { echo "esv regress on the scaled bound: expected 1, got $rc"; cat "$tmp/out"; exit 1; }
grep -q "counts.violation" "$tmp/out" && grep -q "FAIL" "$tmp/out"
# --update-baselines refuses to enshrine a violating run
rc=$(status "$esv" regress --campaigns "$selftest" --baselines "$tmp/nb" --out "$tmp/reg" --update-baselines)
[ "$rc" -eq 1 ] && [ ! -e "$tmp/nb/selftest_bound_scale.json" ] || { echo "violating baseline written"; exit 1; }

# control: the committed baseline passes
mkdir "$tmp/b"
cp "$root/results/baselines/$name.json" "$tmp/b/"
rc=$(status "$esv" regress --campaigns "$campaign" --baselines "$tmp/b" --out "$tmp/reg")
[ "$rc" -eq 0 ] || { echo "unmodified baseline: expected 0, got $rc"; cat "$tmp/out"; exit 1; }
grep -q "identical to the baseline" "$tmp/out"

edit() {  # edit PYTHON-EXPRESSION-ON-b : rewrites $tmp/b/$name.json from the committed one
  /usr/bin/python3 - "$root/results/baselines/$name.json" "$tmp/b/$name.json" "$1" <<'PY'
import json, sys
b = json.load(open(sys.argv[1]))
exec(sys.argv[3])
json.dump(b, open(sys.argv[2], "w"), indent=2)
PY
}

# 2. epsilon* off by 1e-6 relative
edit 'b["analytic"]["epsilon_star"] *= 1 + 1e-6'
rc=$(status "$esv" regress --campaigns "$campaign" --baselines "$tmp/b" --out "$tmp/reg")
[ "$rc" -eq 1 ] || { echo "perturbed epsilon*: expected 1, got $rc"; cat "$tmp/out"; exit 1; }
grep "analytic.epsilon_star" "$tmp/out" | grep -q "FAIL"

# 3. median conservatism drifted by 1e-4 relative
edit 'b["statistics"]["coordinates"][0]["conservatism"]["p50"] *= 1 + 1e-4'
rc=$(status "$esv" regress --campaigns "$campaign" --baselines "$tmp/b" --out "$tmp/reg")
[ "$rc" -eq 1 ] || { echo "drifted conservatism: expected 1, got $rc"; cat "$tmp/out"; exit 1; }
grep "statistics.coordinates\[1\].conservatism.p50" "$tmp/out" | grep -q "FAIL"
# ... which a looser stated tolerance accepts
rc=$(status "$esv" regress --campaigns "$campaign" --baselines "$tmp/b" --out "$tmp/reg" --statistic-tolerance 1e-3)
[ "$rc" -eq 0 ] || { echo "1e-4 drift at tolerance 1e-3: expected 0, got $rc"; cat "$tmp/out"; exit 1; }
# control: a 1e-8 drift is within the default tolerance, reported but not failed
edit 'b["statistics"]["coordinates"][0]["conservatism"]["p50"] *= 1 + 1e-8'
rc=$(status "$esv" regress --campaigns "$campaign" --baselines "$tmp/b" --out "$tmp/reg")
[ "$rc" -eq 0 ] || { echo "1e-8 drift: expected 0, got $rc"; cat "$tmp/out"; exit 1; }
grep -q "within tolerance" "$tmp/out"

# 4. missing / unreadable baseline
rm "$tmp/b/$name.json"
rc=$(status "$esv" regress --campaigns "$campaign" --baselines "$tmp/b" --out "$tmp/reg")
[ "$rc" -eq 1 ] && grep -q "update-baselines" "$tmp/out" || { echo "missing baseline not failed"; exit 1; }
echo '{"analytic": ' > "$tmp/b/$name.json"
rc=$(status "$esv" regress --campaigns "$campaign" --baselines "$tmp/b" --out "$tmp/reg")
[ "$rc" -eq 2 ] || { echo "corrupt baseline: expected 2, got $rc"; cat "$tmp/out"; exit 1; }
echo ok
