#!/usr/bin/env bash
# A broken assumption exits 2 with one line naming file and key; so does an inadmissible epsilon.
set -uo pipefail
esv="$1"; root="$2"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
expect_exit2() {  # file key [args...]
  local file="$1" key="$2"; shift 2
  "$esv" bounds "$file" "$@" >"$tmp/out" 2>"$tmp/err"; local rc=$?
  [ $rc -eq 2 ] || fail "$file $*: exit $rc, expected 2"
  [ "$(wc -l <"$tmp/err")" -eq 1 ] || fail "$file: message is not one line: $(cat "$tmp/err")"
  grep -q -e "$key" "$tmp/err" || fail "$file: message does not name $key: $(cat "$tmp/err")"
  grep -q -e "$(basename "$file")" "$tmp/err" || fail "$file: message does not name the file"
}
src="$root/campaigns/paper/ex3_2_theorem1.toml"
sed 's/^gains = \[-0.003, -0.003\]/gains = [-0.003, 0.003]/' "$src" >"$tmp/gain.toml"
expect_exit2 "$tmp/gain.toml" "algorithm.gains"
sed 's/^input_delays = \[0.5, 1.0\]/input_delays = [0.5, 1.41421356237]/' "$src" >"$tmp/a1.toml"
expect_exit2 "$tmp/a1.toml" "plant.input_delays"
sed 's/^H_bar = .*/H_bar = [[2.0, 0.0], [0.0, -2.0]]/' "$src" >"$tmp/h.toml"
expect_exit2 "$tmp/h.toml" "plant.H_bar"
sed 's/^sigma = \[1.0, 1.0\]/sigma = [1.0, 0.4]/' "$src" >"$tmp/s.toml"
expect_exit2 "$tmp/s.toml" "guarantee.sigma"
sed 's/^epsilon = 0.25/epsilon = 0.3/' "$src" >"$tmp/e.toml"
expect_exit2 "$tmp/e.toml" "algorithm.epsilon"
expect_exit2 "$src" "--epsilon" --epsilon 0.3
echo ok
