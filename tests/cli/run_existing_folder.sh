#!/usr/bin/env bash
# esv run never overwrites an existing results folder without --force or --resume (exit 2, one
# line naming the folder, before any simulation); --force replaces it, --resume continues it.
set -euo pipefail
esv="$1"; root="$2"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
sed -e 's/^cases = .*/cases = 4/' "$root"/campaigns/ci/ci_cor3_ex41.toml > "$tmp/c.toml"
"$esv" run "$tmp/c.toml" --out "$tmp/r" --progress never > /dev/null
before=$(md5sum < "$tmp/r/cases.csv"); cp "$tmp/r/cases.csv" "$tmp/first.csv"
set +e
"$esv" run "$tmp/c.toml" --out "$tmp/r" --progress never > "$tmp/out" 2> "$tmp/err"; rc=$?
set -e
[ "$rc" -eq 2 ] || { echo "expected exit 2 on an existing folder, got $rc"; exit 1; }
[ "$(wc -l < "$tmp/err")" -eq 1 ] || { echo "expected a one-line error:"; cat "$tmp/err"; exit 1; }
grep -q "results already exist" "$tmp/err" && grep -q -- "--force" "$tmp/err"
[ ! -s "$tmp/out" ] || { echo "printed a result although it refused:"; cat "$tmp/out"; exit 1; }
[ "$(md5sum < "$tmp/r/cases.csv")" = "$before" ] || { echo "cases.csv was touched"; exit 1; }
# --force and --resume together are refused too
set +e
"$esv" run "$tmp/c.toml" --out "$tmp/r" --force --resume --progress never > /dev/null 2>&1; rc=$?
set -e
[ "$rc" -ne 0 ] || { echo "--force --resume accepted"; exit 1; }
# --resume: nothing left to do, same rows; --force: rerun, same rows (deterministic)
"$esv" run "$tmp/c.toml" --out "$tmp/r" --resume --progress never | grep -q "0 run now, 4 resumed"
[ "$(md5sum < "$tmp/r/cases.csv")" = "$before" ]
"$esv" run "$tmp/c.toml" --out "$tmp/r" --force --progress never | grep -q "4 run now, 0 resumed"
diff <(sort "$tmp/first.csv") <(sort "$tmp/r/cases.csv") > /dev/null
echo ok
