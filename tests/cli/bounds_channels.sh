#!/usr/bin/env bash
# esv bounds prints h_bar, U and the channel <-> coordinate pairing (text and JSON); warns on
# stderr when a diagonal H_bar is paired otherwise; a bad plant.U exits 2 with one line.
set -uo pipefail
esv="$1"; root="$2"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
src="$root/campaigns/paper/ex3_2_theorem1.toml"
sed 's/^H_bar = .*/H_bar = [[3.0, 0.0], [0.0, 1.5]]/' "$src" >"$tmp/diag.toml"
"$esv" bounds "$tmp/diag.toml" >"$tmp/out" 2>"$tmp/err" || fail "diag.toml: exit $?"
grep -q "channels (diagonal H_bar: U = I): h_bar = 3/1.5; U = \[\[1.0000, 0.0000\], \[0.0000, 1.0000\]\]; channel<->coordinate 1<->theta_1, 2<->theta_2" "$tmp/out" \
  || fail "no channel line: $(cat "$tmp/out")"
[ -s "$tmp/err" ] && fail "unexpected stderr: $(cat "$tmp/err")"
# the eigenvalue order, asked for: the pairing flips and stderr says so
sed 's/^H_bar = .*/H_bar = [[3.0, 0.0], [0.0, 1.5]]\nchannel_order = "ascending"/' "$src" >"$tmp/asc.toml"
"$esv" bounds "$tmp/asc.toml" >"$tmp/out" 2>"$tmp/err" || fail "asc.toml: exit $?"
grep -q "h_bar = 1.5/3;.*1<->theta_2, 2<->theta_1" "$tmp/out" || fail "ascending: $(cat "$tmp/out")"
grep -q "asc.toml: warning: H_bar is diagonal but plant.channel_order = ascending pairs channel 1 <-> theta_2" "$tmp/err" \
  || fail "no warning on stderr: $(cat "$tmp/err")"
"$esv" bounds --json "$tmp/asc.toml" 2>/dev/null | /usr/bin/python3 -c '
import json, sys
r = json.load(sys.stdin)[0]
assert r["pairing"] == [2, 1], r["pairing"]
assert r["h_bar"] == [1.5, 3.0], r["h_bar"]
assert r["U"] == [[0.0, 1.0], [1.0, 0.0]], r["U"]
assert r["channel_rule"] == "channel_order = ascending", r["channel_rule"]
assert "pairs channel 1 <-> theta_2" in r["pairing_warning"], r["pairing_warning"]
' || fail "json"
# Example 3.3 states the paper's U: printed as given (signs too), the paper's pairing
"$esv" bounds "$root/campaigns/paper/ex3_3_known.toml" >"$tmp/out" 2>"$tmp/err" || fail "ex3_3: exit $?"
grep -q "channels (plant.U): h_bar = -5.236/-0.7639; U = \[\[0.5257, 0.8507\], \[-0.8507, 0.5257\]\]; channel<->coordinate 1<->theta_2, 2<->theta_1" "$tmp/out" \
  || fail "ex3_3: $(cat "$tmp/out")"
[ -s "$tmp/err" ] && fail "ex3_3: unexpected stderr: $(cat "$tmp/err")"
# a U that does not diagonalise H_bar: exit 2, one line naming file, key and residual
sed 's/^H_bar = .*/H_bar = [[3.0, 0.0], [0.0, 1.5]]\nU = [[0.8, 0.6], [-0.6, 0.8]]/' "$src" >"$tmp/badu.toml"
"$esv" bounds "$tmp/badu.toml" >"$tmp/out" 2>"$tmp/err"; rc=$?
[ $rc -eq 2 ] || fail "bad U: exit $rc, expected 2"
[ "$(wc -l <"$tmp/err")" -eq 1 ] || fail "bad U: not one line: $(cat "$tmp/err")"
grep -q "badu.toml: plant.U: does not diagonalise H_bar: max off-diagonal |U H_bar U^T| / max |h_bar| = 0.24 > 0.001" "$tmp/err" \
  || fail "bad U: $(cat "$tmp/err")"
echo ok
