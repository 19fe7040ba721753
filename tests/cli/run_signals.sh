#!/usr/bin/env bash
# esv run stopped by SIGINT (finishes the cases in flight, exit 130) or by SIGKILL (loses at most
# the row being written), then --resume: the final statistics equal those of an uninterrupted run.
# The signal lands while the run is held after its second row (ESV_TEST_HOLD), whatever the speed.
set -euo pipefail
esv="$1"; root="$2"
. "$root/tests/lib/hold.sh"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
sed -e 's/^cases = .*/cases = 60/' -e 's/^horizon = .*/horizon = 450.0/' -e 's/^steps_per_period = .*/steps_per_period = 16/' \
  -e 's/^audit_fraction = .*/audit_fraction = 0.0/' "$root"/campaigns/ci/ci_thm1_known_ex32.toml > "$tmp/c.toml"
"$esv" run "$tmp/c.toml" --out "$tmp/ref" --threads 2 --progress never > /dev/null

rows() { [ -f "$1/cases.csv" ] && echo $(( $(wc -l < "$1/cases.csv") - 2 )) || echo 0; }  # identity + header

for sig in INT KILL; do
  out="$tmp/$sig"
  ESV_TEST_HOLD=rows:2 "$esv" run "$tmp/c.toml" --out "$out" --threads 1 --progress never > "$tmp/$sig.log" 2>&1 &
  pid=$!
  [ "$(await_hold "$tmp/$sig.log")" = "$pid" ] || { echo "$sig: the hold names another pid"; exit 1; }
  held_rows=$(rows "$out")
  kill -"$sig" "$pid"
  set +e; wait "$pid"; rc=$?; set -e
  done_rows=$(rows "$out")
  if [ "$sig" = INT ]; then
    [ "$rc" -eq 130 ] || { echo "SIGINT: expected exit 130, got $rc"; cat "$tmp/$sig.log"; exit 1; }
    grep -q "resume" "$tmp/$sig.log"
    /usr/bin/python3 -c "import json,sys; s=json.load(open(sys.argv[1])); assert s['complete'] is False and s['run']['interrupted'] is True, s" "$out/summary.json"
  else
    [ "$rc" -eq 137 ] || { echo "SIGKILL: expected 137, got $rc"; exit 1; }
  fi
  # Held after its first chunk (the batched kernel's, at least 2 rows): the signal stops it there.
  [ "$held_rows" -ge 2 ] && [ "$done_rows" -eq "$held_rows" ] && [ "$done_rows" -lt 60 ] ||
    { echo "$sig: held at $held_rows rows, $done_rows after the signal"; exit 1; }
  "$esv" run "$tmp/c.toml" --out "$out" --resume --threads 2 --progress never > "$tmp/$sig.resume"
  grep -q "resumed" "$tmp/$sig.resume"
  /usr/bin/python3 - "$tmp/ref/summary.json" "$out/summary.json" "$sig" <<'PY'
import json, sys
ref, got = (json.load(open(p)) for p in sys.argv[1:3])
assert got["complete"], sys.argv[3]
assert got["run"]["resumed"] > 0, got["run"]
assert got["statistics"] == ref["statistics"], sys.argv[3] + ": statistics differ after resume"
PY
  diff <(sort "$tmp/ref/cases.csv") <(sort "$out/cases.csv") > /dev/null || { echo "$sig: rows differ"; exit 1; }
done
echo ok
