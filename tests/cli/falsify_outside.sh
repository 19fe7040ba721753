#!/usr/bin/env bash
# `esv falsify --outside`: bad input is one line and exit 2; on a planted frontier (Theorem 1,
# 1-D, H = 2 + ΔH with |ΔH| <= κ = 0.47: beyond κ x 4.26 the curvature can change sign and the
# loop diverge) the search finds no break where the theorem certifies, finds one by κ x 8, stops
# certifying before it breaks, and writes the same bytes on 1 and 2 threads.
set -uo pipefail
esv="$1"; root="$2"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
cor2="$root/campaigns/paper/ex3_1_corollary2.toml"
for args in "--outside kappa=2" "--outside rho=0.5" "--outside rho=abc" "--outside rho=2,rho=3" \
            "--outside nonsense=2" "--outside rho" "--outside rho=2 --outside-steps 1" \
            "--outside rho=2 --bisections -1" "--outside rho=2 --budget 0"; do
  "$esv" falsify "$cor2" $args --out "$tmp/bad" >"$tmp/out" 2>"$tmp/err"; rc=$?
  [ $rc -eq 2 ] || fail "$args: exit $rc, expected 2"
  [ "$(wc -l <"$tmp/err")" -eq 1 ] || fail "$args: not one line: $(cat "$tmp/err")"
  grep -q -- "--outside\|--budget\|--bisections" "$tmp/err" || fail "$args: option not named"
done
"$esv" falsify "$root/campaigns/ci/ci_thm2_known_ex42.toml" --outside rho=2 --out "$tmp/bad" \
  >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 2 ] && grep -q "sampled-data loop has no" "$tmp/err" || fail "rho on a sampled loop: $rc"

file="$root/campaigns/ci/ci_thm1_uncertain_ex31.toml"
"$esv" falsify "$file" --outside kappa=8 --budget 24 --bisections 1 --threads 2 --out "$tmp/a" >"$tmp/out" 2>&1 \
  || fail "outside failed: $(cat "$tmp/out")"
grep -q "^kappa x\[1, 8\]: the theorem certifies up to" "$tmp/out" || fail "no summary: $(cat "$tmp/out")"
[ -s "$tmp/a/outside.csv" ] && [ -s "$tmp/a/campaign.toml" ] || fail "outside.csv/campaign.toml"
/usr/bin/python3 - "$tmp/a/outside.json" <<'PY' || fail "outside.json figures"
import json, sys
j = json.load(open(sys.argv[1]))
sw = j["sweeps"][0]
steps = {s["factor"]: s for s in sw["steps"]}
assert sw["bound"] == "kappa" and sw["max_factor"] == 8
assert steps[1.0]["certified"] and not steps[1.0]["broke"], "broke where certified"
assert steps[8.0]["broke"], "no break at kappa x 8 (h down to -1.76)"
b, c = sw["breaks_at"], sw["stops_certifying_at"]
assert 4.25 < b <= 8.0, f"break at x{b}: h cannot change sign below x4.26"
assert c is not None and c <= b, "the theorem certified a loop that broke"
assert sw["holds_to"] < b
for s in sw["steps"]:
    if s["broke"]:
        assert s["worst_break_score"] >= 1 and s["first_break_at"] >= 1
        assert s["worst_break"] in ("blew up", "grew past the initial box", "left the a priori box")
        assert s["worst_case"]["H"][0][0] < 0, "broke with a positive curvature"
PY
"$esv" report "$tmp/a" >"$tmp/rep" 2>&1 || fail "report failed: $(cat "$tmp/rep")"
grep -q "^# Beyond the assumptions" "$tmp/a/report.md" && [ -s "$tmp/a/report/outside.png" ] \
  || fail "no outside report"
"$esv" falsify "$file" --outside kappa=8 --budget 24 --bisections 1 --threads 1 --out "$tmp/b" >/dev/null 2>&1 \
  || fail "outside on one thread failed"
cmp -s "$tmp/a/outside.json" "$tmp/b/outside.json" || fail "outside.json differs between 2 and 1 threads"
echo ok
