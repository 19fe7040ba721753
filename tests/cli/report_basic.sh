#!/usr/bin/env bash
# esv report on a tiny campaign (6 cases, short horizon, coarse step): report.md, report.html and
# the four PNGs exist, the Markdown names every figure and the guarantee table; missing inputs exit
# 2 with one line; a campaign file of another name is refused.
set -uo pipefail
esv="$1"; root="$2"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
sed -e 's/^horizon = .*/horizon = 450.0/' -e 's/^steps_per_period = .*/steps_per_period = 16/' \
    -e 's/^theta_lo = .*/theta_lo = [0.0, -1.0]/' -e 's/^theta_hi = .*/theta_hi = [1.0, 0.0]/' \
    -e '/^\[sampling\]/,$d' "$root/campaigns/paper/ex3_2_theorem1.toml" >"$tmp/c.toml"
printf '\n[sampling]\ncases = 6\nseed = 5\nprofiles = ["none", "sine", "switching"]\n' >>"$tmp/c.toml"
"$esv" run "$tmp/c.toml" --out "$tmp/r" --progress never >"$tmp/run.out" 2>&1 ||
  fail "esv run: $(cat "$tmp/run.out")"

# The run copied its campaign to DIR/campaign.toml: the report finds it there. Once it is gone
# (and no --campaign is given), one line naming the missing field, exit 2.
"$esv" report "$tmp/r" >"$tmp/out" 2>"$tmp/err" || fail "report from the folder alone: $(cat "$tmp/err")"
mv "$tmp/r/campaign.toml" "$tmp/campaign.saved"
"$esv" report "$tmp/r" >"$tmp/out" 2>"$tmp/err"; rc=$?
[ $rc -eq 2 ] || fail "report without any campaign file: exit $rc, expected 2"
[ "$(wc -l <"$tmp/err")" -eq 1 ] || fail "not one line: $(cat "$tmp/err")"
grep -q "campaign_file" "$tmp/err" || fail "does not name campaign_file: $(cat "$tmp/err")"
mv "$tmp/campaign.saved" "$tmp/r/campaign.toml"

"$esv" report "$tmp/r" --campaign "$tmp/c.toml" >"$tmp/out" 2>"$tmp/err" ||
  fail "esv report: $(cat "$tmp/err")"
md="$tmp/r/report.md"
[ -s "$md" ] || fail "no report.md"
for png in conservatism worst_case_trajectory worst_case_margin decay_rate; do
  [ -s "$tmp/r/report/$png.png" ] || fail "no $png.png"
  head -c 8 "$tmp/r/report/$png.png" | grep -q PNG || fail "$png.png is not a PNG"
  grep -q "](report/$png.png)" "$md" || fail "report.md does not show $png.png"
done
for words in "Figure 1: conservatism distribution" "Figure 2: traced case" "Figure 3: margin" \
             "Clopper–Pearson" "refined UB_i (Remark 3)" "T_i tail start" "rate below δ" \
             "Numerical error of the simulated figures" "step halving" "Ω_i ultimate bound"; do
  grep -q -e "$words" "$md" || fail "report.md lacks \"$words\""
done
grep -q "(identical)" "$md" || fail "re-simulated worst ratio differs from cases.csv"
# The kernel that ran and the run's tightness bracket, as summary.json has them.
kernel=$(/usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['run']['kernel'])" "$tmp/r/summary.json")
grep -q "kernel \`$kernel\`" "$md" || fail "report.md does not name the kernel $kernel"
grep -q "Tightness bracket of this run" "$md" || fail "report.md has no tightness bracket"
grep -q "| pass | 6 |" "$md" || fail "counts table does not show the 6 passing cases"

"$esv" report "$tmp/r" --campaign "$tmp/c.toml" --format html >"$tmp/out" 2>"$tmp/err" ||
  fail "esv report --format html: $(cat "$tmp/err")"
[ "$(grep -c '<img src="report/' "$tmp/r/report.html")" -eq 4 ] || fail "report.html lacks images"

expect_exit2() {  # what [args...]
  local what="$1"; shift
  "$esv" report "$@" >"$tmp/out" 2>"$tmp/err"; local rc=$?
  [ $rc -eq 2 ] || fail "$what: exit $rc, expected 2"
  [ "$(wc -l <"$tmp/err")" -eq 1 ] || fail "$what: not one line: $(cat "$tmp/err")"
}
expect_exit2 "missing folder" "$tmp/nope"
mkdir "$tmp/half" && cp "$tmp/r/summary.json" "$tmp/half/"
expect_exit2 "missing cases.csv" "$tmp/half" --campaign "$tmp/c.toml"
grep -q "cases.csv" "$tmp/err" || fail "does not name cases.csv"
sed 's/^name = .*/name = "other"/' "$tmp/c.toml" >"$tmp/other.toml"
expect_exit2 "campaign of another name" "$tmp/r" --campaign "$tmp/other.toml"
expect_exit2 "no such case" "$tmp/r" --campaign "$tmp/c.toml" --case 99
echo ok
