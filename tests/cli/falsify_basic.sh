#!/usr/bin/env bash
# `esv falsify`: bad input is one line and exit 2; a small search writes falsify.json, trace.csv
# and counterexamples that `esv simulate --replay` reruns to the same figures.
set -uo pipefail
esv="$1"; root="$2"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
. "$root/tests/lib/hold.sh"
file="$root/campaigns/paper/ex3_1_corollary2.toml"
for args in "--objective nonsense" "--budget 0" "--restarts 0" "--seeds 0" "--family nonsense"; do
  "$esv" falsify "$file" $args --out "$tmp/bad" >"$tmp/out" 2>"$tmp/err"; rc=$?
  [ $rc -eq 2 ] || fail "$args: exit $rc, expected 2"
  [ "$(wc -l <"$tmp/err")" -eq 1 ] || fail "$args: not one line: $(cat "$tmp/err")"
done
grep -q -- "--family" "$tmp/err" || fail "the message does not name the option: $(cat "$tmp/err")"
"$esv" falsify "$root/tests/data/falsify/infeasible.toml" --budget 2 --out "$tmp/bad" \
  >"$tmp/out" 2>"$tmp/err"; rc=$?
[ $rc -eq 2 ] || fail "infeasible guarantee: exit $rc, expected 2 ($(cat "$tmp/err"))"
[ "$(wc -l <"$tmp/err")" -eq 1 ] || fail "infeasible: not one line: $(cat "$tmp/err")"

"$esv" falsify "$file" --budget 3 --objective tail --restarts 1 --threads 2 --out "$tmp/f" \
  >"$tmp/out" 2>&1 || fail "falsify failed: $(cat "$tmp/out")"
[ -s "$tmp/f/falsify.json" ] || fail "no falsify.json"
[ "$(head -1 "$tmp/f/trace.csv")" = "objective,method,simulations,best" ] || fail "trace header"
grep -q '^tail,search,3,' "$tmp/f/trace.csv" || fail "trace has no last search point"
for cx in "$tmp/f/best_tail_search.json" "$tmp/f/paper.json"; do
  [ -s "$cx" ] || fail "no $cx"
  "$esv" simulate --replay "$cx" --out "$tmp/replay" >"$tmp/rout" 2>&1
  line=$(grep '^replay of case' "$tmp/rout") || fail "no replay verdict: $(cat "$tmp/rout")"
  now=$(echo "$line" | sed -E 's/.*worst envelope ratio ([^ ]+) \(recorded ([^)]+)\).*/\1 \2/')
  set -- $now
  [ "$1" = "$2" ] || fail "replay worst ratio $1 differs from the recorded $2"
done
# The report of a falsify folder: figures, brackets, and every traced case replayed equal.
"$esv" report "$tmp/f" >"$tmp/rep" 2>&1 || fail "report failed: $(cat "$tmp/rep")"
md="$tmp/f/report.md"
[ -s "$md" ] || fail "no report.md"
grep -q "Tightness brackets" "$md" || fail "report has no tightness brackets"
for png in falsify_convergence falsify_delay falsify_trajectory_tail_search falsify_trajectory_paper; do
  [ -s "$tmp/f/report/$png.png" ] || fail "no $png.png"
done
replays=$(grep -c "replayed" "$md"); equal=$(grep -c "replayed .* (equal)" "$md")
[ "$replays" -ge 2 ] && [ "$replays" -eq "$equal" ] || fail "replays $replays, equal $equal"
# A campaign that did not make the folder is refused, in one line.
"$esv" report "$tmp/f" --campaign "$root/campaigns/paper/ex3_2_theorem1.toml" >"$tmp/out" \
  2>"$tmp/err"; rc=$?
[ $rc -eq 2 ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] || fail "foreign campaign: exit $rc: $(cat "$tmp/err")"
# --seeds R: R independent searches; seed 1's rows are the single search's, and the rates count R.
"$esv" falsify "$file" --budget 3 --objective tail --restarts 1 --seeds 2 --out "$tmp/s" \
  >"$tmp/sout" 2>&1 || fail "falsify --seeds 2 failed: $(cat "$tmp/sout")"
[ "$(grep '^1,' "$tmp/s/seeds.csv")" = "$(grep '^1,' "$tmp/f/seeds.csv")" ] \
  || fail "seed 1 of --seeds 2 differs from the single search"
[ "$(grep -c '^2,tail,' "$tmp/s/seeds.csv")" -eq 2 ] || fail "seeds.csv lacks seed 2's two methods"
grep -q "tail       falsification rate: search [0-2]/2" "$tmp/sout" || fail "no rate line: $(cat "$tmp/sout")"
/usr/bin/python3 -c "import json,sys; j=json.load(open(sys.argv[1]))['falsification']; \
assert j['seeds']==[1,2] and j['objectives'][0]['search']['runs']==2" "$tmp/s/falsify.json" \
  || fail "falsify.json falsification block"
# SIGINT: the batch in flight finishes, the best so far is written, exit 130. The search is held
# after its first batch (ESV_TEST_HOLD) and interrupted there, whatever the speed.
ESV_TEST_HOLD=rows:3 "$esv" falsify "$file" --budget 2000 --threads 2 --out "$tmp/int" >"$tmp/iout" 2>&1 &
pid=$!
[ "$(await_hold "$tmp/iout")" = "$pid" ] || fail "the hold names another pid"
kill -INT $pid
wait $pid; rc=$?
[ $rc -eq 130 ] || fail "SIGINT: exit $rc, expected 130 ($(cat "$tmp/iout"))"
grep -q '"interrupted": true' "$tmp/int/falsify.json" || fail "SIGINT: falsify.json not marked interrupted"
[ -s "$tmp/int/paper.json" ] || fail "SIGINT: the cases so far were not written"
# Same bytes on one thread.
"$esv" falsify "$file" --budget 3 --objective tail --restarts 1 --threads 1 --out "$tmp/g" \
  >/dev/null 2>&1 || fail "falsify on one thread failed"
cmp -s "$tmp/f/falsify.json" "$tmp/g/falsify.json" || fail "falsify.json differs between 2 and 1 threads"
echo ok
