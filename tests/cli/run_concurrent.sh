#!/usr/bin/env bash
# Two writers on one results folder: while a run holds the folder, a second `esv run`
# is refused with one line (exit 2) whatever its --force/--resume, and touches nothing; the
# survivor completes a folder that --resume accepts; SIGKILL of the holder frees the lock. Rows
# carry the identity of their campaign: with DIR/campaign.toml gone, --resume with another seed
# or another campaign is refused. A second SIGINT stops the in-flight cases (exit 130, the rows
# so far flushed, the summary written).
set -euo pipefail
esv="$1"; root="$2"
. "$root/tests/lib/hold.sh"
tmp=$(mktemp -d); trap 'kill $(jobs -p) 2>/dev/null || true; rm -rf "$tmp"' EXIT
sed -e 's/^cases = .*/cases = 40/' -e 's/^horizon = .*/horizon = 3000.0/' -e 's/^steps_per_period = .*/steps_per_period = 16/' \
  -e 's/^audit_fraction = .*/audit_fraction = 0.0/' "$root"/campaigns/ci/ci_thm1_known_ex32.toml > "$tmp/c.toml"
rows() { [ -f "$1/cases.csv" ] && echo $(( $(wc -l < "$1/cases.csv") - 2 )) || echo 0; }
"$esv" run "$tmp/c.toml" --out "$tmp/ref" --threads 2 --progress never > /dev/null

start_holder() {  # start_holder DIR [args]: a run holding DIR, held (ESV_TEST_HOLD) after a row
  local dir="$1"; shift
  ESV_TEST_HOLD=rows:1 "$esv" run "$tmp/c.toml" --out "$dir" --threads 1 --progress never "$@" > "$tmp/holder.log" 2>&1 &
  holder=$!
  [ "$(await_hold "$tmp/holder.log")" = "$holder" ] || { echo "the hold names another pid"; exit 1; }
  [ "$(rows "$dir")" -lt 40 ] || { echo "the holder held a complete folder"; exit 1; }
}
refused() {  # refused DIR ARGS...: a second writer is refused, one line, exit 2
  local dir="$1"; shift
  set +e; "$esv" run "$tmp/c.toml" --out "$dir" --progress never "$@" > "$tmp/second.out" 2> "$tmp/second.err"; local rc=$?; set -e
  [ "$rc" -eq 2 ] && [ "$(wc -l < "$tmp/second.err")" -eq 1 ] && grep -q "another esv process (pid $holder)" "$tmp/second.err" ||
    { echo "second writer ($*) not refused: rc $rc: $(cat "$tmp/second.err")"; exit 1; }
}
same_as_ref() {  # same_as_ref DIR
  diff <(sort "$tmp/ref/cases.csv") <(sort "$1/cases.csv") > /dev/null || { echo "$1: rows differ from one run"; exit 1; }
  /usr/bin/python3 - "$tmp/ref/summary.json" "$1/summary.json" <<'PY'
import json, sys
ref, got = (json.load(open(p)) for p in sys.argv[1:3])
assert got["complete"] and got["statistics"] == ref["statistics"], "statistics differ"
PY
}

# Every combination of the holder's mode and the second writer's.
for holder_mode in "" --force --resume; do
  d="$tmp/w${holder_mode}"
  [ "$holder_mode" = --resume ] && "$esv" run "$tmp/c.toml" --out "$d" --cases 0:3 --progress never > /dev/null
  start_holder "$d" $holder_mode
  for second in "" --force --resume; do refused "$d" $second; done
  kill -USR1 "$holder"; wait "$holder"  # the hold released: the holder completes the folder
  "$esv" run "$tmp/c.toml" --out "$d" --resume --progress never | grep -q "0 run now, 40 resumed"
  same_as_ref "$d"
done

# SIGKILL of the holder frees the lock; --resume then completes the folder.
start_holder "$tmp/k"
kill -KILL "$holder"; wait "$holder" 2>/dev/null || true
"$esv" run "$tmp/c.toml" --out "$tmp/k" --resume --threads 2 --progress never > /dev/null
same_as_ref "$tmp/k"

# Identity: without campaign.toml, rows of another seed or campaign are refused by --resume.
"$esv" run "$tmp/c.toml" --out "$tmp/id" --cases 0:5 --progress never > /dev/null
rm "$tmp/id/campaign.toml"
sed 's/^seed = .*/seed = 999/' "$tmp/c.toml" > "$tmp/reseeded.toml"
set +e; "$esv" run "$tmp/reseeded.toml" --out "$tmp/id" --resume --progress never > /dev/null 2> "$tmp/id.err"; rc=$?; set -e
[ "$rc" -eq 2 ] && [ "$(wc -l < "$tmp/id.err")" -eq 1 ] && grep -q "cases.csv: --resume: its rows were made by" "$tmp/id.err" ||
  { echo "rows of another seed adopted: rc $rc $(cat "$tmp/id.err")"; exit 1; }
[ "$(rows "$tmp/id")" -eq 5 ] || { echo "the refused resume touched the rows"; exit 1; }
sed 's/^description = .*/description = "another campaign"/' "$tmp/c.toml" > "$tmp/other.toml"
set +e; "$esv" run "$tmp/other.toml" --out "$tmp/id" --resume --progress never > /dev/null 2>&1; rc=$?; set -e
[ "$rc" -eq 2 ] || { echo "rows of another campaign adopted (rc $rc)"; exit 1; }
"$esv" run "$tmp/c.toml" --out "$tmp/id" --resume --progress never > /dev/null   # its own: accepted

# Two SIGINTs: the in-flight case stops. The run is held before its first case until both have
# arrived (ESV_TEST_HOLD=inflight), so that case starts with the second one already received and
# must stop at its first check: written, it would be a row.
sed -e 's/^cases = .*/cases = 2/' "$tmp/c.toml" > "$tmp/two.toml"
ESV_TEST_HOLD=inflight "$esv" run "$tmp/two.toml" --out "$tmp/int" --threads 1 --kernel scalar --progress never > "$tmp/int.log" 2>&1 &
pid=$!
await_hold "$tmp/int.log" 1 > /dev/null
kill -INT "$pid"
await_hold "$tmp/int.log" 2 > /dev/null
kill -INT "$pid"
set +e; wait "$pid"; rc=$?; set -e
[ "$rc" -eq 130 ] || { echo "two SIGINTs: expected exit 130, got $rc: $(cat "$tmp/int.log")"; exit 1; }
[ "$(rows "$tmp/int")" -eq 0 ] || { echo "an aborted case was written"; exit 1; }
/usr/bin/python3 -c "import json,sys; s=json.load(open(sys.argv[1])); assert s['complete'] is False and s['run']['interrupted'] is True, s" "$tmp/int/summary.json"
echo ok
