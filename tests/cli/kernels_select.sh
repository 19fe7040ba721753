#!/usr/bin/env bash
# Kernel selection: `esv kernels` lists every implementation built in and what auto picks; an
# unknown --kernel or ESV_KERNEL, or an implementation the CPU lacks, is refused before any case
# runs (exit 2, one line naming the option); a forced implementation is the one `esv simulate`
# and `esv run` (summary.json run.kernel) say ran.
set -euo pipefail
esv="$1"; root="$2"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
camp="$root/campaigns/ci/ci_thm1_known_ex32.toml"
list=$(env -u ESV_KERNEL "$esv" kernels)
grep -Eq '^scalar +1 ' <<<"$list" || { echo "no scalar line: $list"; exit 1; }
grep -Eq '^auto picks: ' <<<"$list" || { echo "no auto line: $list"; exit 1; }
expect_refused() {  # label command...
  local label="$1"; shift
  set +e; "$@" > "$tmp/out" 2> "$tmp/err"; local rc=$?; set -e
  [ "$rc" -eq 2 ] || { echo "$label: exit $rc, expected 2"; cat "$tmp/err"; exit 1; }
  [ "$(wc -l < "$tmp/err")" -eq 1 ] && grep -q -- '--kernel' "$tmp/err" ||
    { echo "$label: expected one line naming --kernel:"; cat "$tmp/err"; exit 1; }
  [ ! -e "$tmp/r/cases.csv" ] || { echo "$label: cases ran"; exit 1; }
}
expect_refused "--kernel bogus" env -u ESV_KERNEL "$esv" run "$camp" --kernel bogus --out "$tmp/r"
expect_refused "ESV_KERNEL=bogus" env ESV_KERNEL=bogus "$esv" run "$camp" --out "$tmp/r"
# Every implementation: refused where the CPU lacks it, else the one that runs.
for k in $(awk 'NR > 1 && $1 != "scalar" && $1 != "auto" {print $1}' <<<"$list"); do
  if grep -Eq "^$k +[0-9]+ .* yes( |\$)" <<<"$list"; then
    env -u ESV_KERNEL "$esv" simulate "$camp" --horizon 5 --kernel "$k" --out "$tmp/s_$k" > "$tmp/out"
    grep -q ", $k kernel)" "$tmp/out" || { echo "simulate --kernel $k:"; cat "$tmp/out"; exit 1; }
  else
    expect_refused "--kernel $k (unsupported)" env -u ESV_KERNEL "$esv" run "$camp" --kernel "$k" --out "$tmp/r"
  fi
done
# A checks-only implementation (generic8: AVX-512's 8 lanes in baseline code) is listed and runs
# when named (above), but neither auto nor batched picks it.
grep -Eq '^generic8 +8 .* yes( |$)' <<<"$list" || { echo "generic8 not listed as runnable: $list"; exit 1; }
[ "$(awk '/^auto picks:/ {print $3}' <<<"$list")" != generic8 ] || { echo "auto picks generic8"; exit 1; }
env -u ESV_KERNEL "$esv" simulate "$camp" --horizon 5 --kernel batched --out "$tmp/s_batched" > "$tmp/out"
grep -q ' kernel)' "$tmp/out" && ! grep -q ', generic8 kernel)' "$tmp/out" ||
  { echo "simulate --kernel batched:"; cat "$tmp/out"; exit 1; }
sed -e 's/^cases = .*/cases = 2/' -e 's/^horizon = .*/horizon = 450.0/' -e 's/^steps_per_period = .*/steps_per_period = 16/' "$camp" > "$tmp/c.toml"
env ESV_KERNEL=scalar "$esv" run "$tmp/c.toml" --out "$tmp/sc" --progress never > "$tmp/out"
grep -q '^kernel: scalar$' "$tmp/out" || { echo "esv run did not say scalar:"; cat "$tmp/out"; exit 1; }
/usr/bin/python3 -c 'import json,sys; k=json.load(open(sys.argv[1]))["run"]["kernel"]; sys.exit(k != "scalar")' "$tmp/sc/summary.json"
echo ok
