#!/usr/bin/env bash
# `esv simulate --replay`: a counterexample saved by `esv run` reruns to the same verdict and the
# same worst envelope ratio, from the results folder alone; a file of another campaign is refused.
set -uo pipefail
esv="$1"; root="$2"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
"$esv" run "$root/tests/data/regress_selftest/selftest_bound_scale.toml" --out "$tmp/r" \
  --progress never >"$tmp/run.out" 2>&1
[ $? -eq 1 ] || fail "the scaled-bound campaign must report violations: $(cat "$tmp/run.out")"
cx=$(ls "$tmp/r/counterexamples/"*.json | head -1)
[ -n "$cx" ] || fail "no counterexample saved"
"$esv" simulate --replay "$cx" --out "$tmp/replay" >"$tmp/out" 2>&1; rc=$?
[ $rc -eq 1 ] || fail "replay of a violation must exit 1, got $rc: $(cat "$tmp/out")"
line=$(grep '^replay of case' "$tmp/out") || fail "no replay verdict: $(cat "$tmp/out")"
echo "$line" | grep -q 'status violation (recorded violation)' || fail "verdict differs: $line"
now=$(echo "$line" | sed -E 's/.*worst envelope ratio ([^ ]+) \(recorded ([^)]+)\).*/\1 \2/')
set -- $now
[ "$1" = "$2" ] || fail "worst ratio $1 differs from the recorded $2"
[ -s "$tmp/replay/trajectory.csv" ] || fail "no trajectory written"
sed 's/^name = .*/name = "other"/' "$tmp/r/campaign.toml" >"$tmp/other.toml"
"$esv" simulate "$tmp/other.toml" --replay "$cx" --out "$tmp/x" >"$tmp/out" 2>"$tmp/err"; rc=$?
[ $rc -eq 2 ] || fail "replay against another campaign: exit $rc, expected 2"
[ "$(wc -l <"$tmp/err")" -eq 1 ] || fail "not one line: $(cat "$tmp/err")"
echo ok
