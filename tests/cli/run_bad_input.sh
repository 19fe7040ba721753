#!/usr/bin/env bash
# esv run campaign errors: exit 2 with a one-line message naming file/key, before any simulation
# (no cases.csv is written): horizon shorter than T_i, sigma0 too small for the theta* box, an
# output folder that cannot be created, no cases, a bad --cases range.
set -euo pipefail
esv="$1"; root="$2"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
base="$root"/campaigns/ci/ci_thm1_known_ex32.toml

expect_error() {  # expect_error NAME PATTERN esv-args...
  local name="$1" pattern="$2"; shift 2
  set +e; "$esv" run "$@" --progress never > "$tmp/$name.out" 2> "$tmp/$name.err"; local rc=$?; set -e
  [ "$rc" -eq 2 ] || { echo "$name: expected exit 2, got $rc"; cat "$tmp/$name.err"; exit 1; }
  [ "$(wc -l < "$tmp/$name.err")" -eq 1 ] || { echo "$name: not one line:"; cat "$tmp/$name.err"; exit 1; }
  grep -q -- "$pattern" "$tmp/$name.err" || { echo "$name: message lacks '$pattern':"; cat "$tmp/$name.err"; exit 1; }
  [ ! -s "$tmp/$name.out" ] || { echo "$name: printed results"; exit 1; }
  ! find "$tmp" -name cases.csv | grep -q . || { echo "$name: a case ran"; exit 1; }
}

sed 's/^horizon = .*/horizon = 300.0/' "$base" > "$tmp/short.toml"   # T_i = 428 s
expect_error horizon "simulation.horizon" "$tmp/short.toml" --out "$tmp/r1"
grep -q "short.toml" "$tmp/horizon.err"

sed 's/^sigma0 = .*/sigma0 = [0.5, 0.4]/' "$base" > "$tmp/sigma0.toml"  # box needs 0.5
expect_error sigma0 "guarantee.sigma0" "$tmp/sigma0.toml" --out "$tmp/r2"

sed 's/^steps_per_period = .*/steps_per_period = "fast"/' "$base" > "$tmp/spp.toml"
expect_error steps_word "simulation.steps_per_period.*auto" "$tmp/spp.toml" --out "$tmp/r2b"

touch "$tmp/a_file"
expect_error unwritable "\-\-out: cannot create" "$base" --out "$tmp/a_file/results"

sed 's/^cases = .*/cases = 0/' "$base" > "$tmp/none.toml"
expect_error nocases "sampling.cases" "$tmp/none.toml" --out "$tmp/r3"

expect_error range "\-\-cases" "$base" --out "$tmp/r4" --cases 20:99
sed 's/^seed = /sed = /' "$base" > "$tmp/typo.toml"
expect_error unknown_key "did you mean" "$tmp/typo.toml" --out "$tmp/r5"

# the same campaign without the error runs (so each error above is the cause)
sed -e 's/^cases = .*/cases = 2/' -e 's/^steps_per_period = .*/steps_per_period = 16/' -e 's/^horizon = .*/horizon = 450.0/' "$base" > "$tmp/ok.toml"
"$esv" run "$tmp/ok.toml" --out "$tmp/ok" --progress never > /dev/null
echo ok
