#!/usr/bin/env bash
# README.md's ten-minute tour runs as printed. The tour is the part of README.md between the lines
# "<!-- tour -->" and "<!-- /tour -->"; its commands are the lines that start with "esv " inside
# its ```sh blocks. Each runs, in that order, in a scratch folder that links campaigns/ (and
# results/baselines/) from the repository, with `esv` the binary under test, so the tour's
# results/tour-* folders land in the scratch folder. A command must exit 0, or N where its line
# ends with "# exits N".
set -uo pipefail
bin="$1"; root="$2"
fail() { echo "FAIL: $*"; exit 1; }
readme="$root/README.md"
[ -f "$readme" ] || fail "no $readme"
mapfile -t cmds < <(awk '
  /^<!-- tour -->$/   { tour = 1; next }
  /^<!-- \/tour -->$/ { tour = 0; next }
  tour && /^```sh$/   { code = 1; next }
  tour && /^```/      { code = 0; next }
  tour && code && /^esv / { print }
' "$readme")
[ "${#cmds[@]}" -ge 5 ] || fail "found ${#cmds[@]} tour commands in README.md, expected at least 5"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
ln -s "$root/campaigns" "$tmp/campaigns"
mkdir -p "$tmp/results"
[ -d "$root/results/baselines" ] && ln -s "$root/results/baselines" "$tmp/results/baselines"
esv() { timeout 120 "$bin" "$@"; }
cd "$tmp" || fail "cannot cd to $tmp"
for line in "${cmds[@]}"; do
  want=0
  if [[ "$line" =~ \#\ exits\ ([0-9]+)[[:space:]]*$ ]]; then want="${BASH_REMATCH[1]}"; fi
  start=$SECONDS
  eval "$line" >"$tmp/out" 2>&1; rc=$?
  [ "$rc" -eq "$want" ] || fail "'$line' exited $rc, expected $want: $(tail -5 "$tmp/out")"
  echo "ok ($((SECONDS - start)) s): $line"
done
echo "ok: ${#cmds[@]} tour commands"
