#!/usr/bin/env bash
# `esv falsify`: bad input is one line and exit 2; a small search writes falsify.json, trace.csv
# and counterexamples that `esv simulate --replay` reruns to the same figures; on the scalar loop
# and on the lanes the results are bitwise the same for 1 and 2 threads; "auto" steps are esv run's.
set -uo pipefail
esv="$1"; root="$2"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
. "$root/tests/lib/hold.sh"
file="$root/campaigns/paper/ex3_1_corollary2.toml"
for args in "--objective nonsense" "--budget 0" "--restarts 0" "--seeds 0" "--family nonsense" \
    "--kernel nonsense"; do
  "$esv" falsify "$file" $args --out "$tmp/bad" >"$tmp/out" 2>"$tmp/err"; rc=$?
  [ $rc -eq 2 ] || fail "$args: exit $rc, expected 2"
  [ "$(wc -l <"$tmp/err")" -eq 1 ] || fail "$args: not one line: $(cat "$tmp/err")"
done
grep -q -- "--kernel" "$tmp/err" || fail "the message does not name the option: $(cat "$tmp/err")"
ESV_KERNEL=nonsense "$esv" falsify "$file" --budget 2 --out "$tmp/bad" >"$tmp/out" 2>"$tmp/err"; rc=$?
[ $rc -eq 2 ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] && grep -q "ESV_KERNEL" "$tmp/err" ||
  fail "ESV_KERNEL=nonsense: exit $rc: $(cat "$tmp/err")"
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
# Same bytes on one thread (the default kernel: the lanes where the CPU has them).
"$esv" falsify "$file" --budget 3 --objective tail --restarts 1 --threads 1 --out "$tmp/g" \
  >/dev/null 2>&1 || fail "falsify on one thread failed"
cmp -s "$tmp/f/falsify.json" "$tmp/g/falsify.json" || fail "falsify.json differs between 2 and 1 threads"
cmp -s "$tmp/f/trace.csv" "$tmp/g/trace.csv" || fail "trace.csv differs between 2 and 1 threads"
# Every kernel, 1 and 2 threads, a budget of whole CMA-ES generations and random batches over
# all three ΔD families: bitwise the same for any --threads; the kernel is recorded, and a case
# found on the lanes replays to the recorded figures (saved as the scalar loop judges it).
for k in scalar batched; do
  for t in 1 2; do
    "$esv" falsify "$file" --budget 48 --objective all --restarts 2 --threads $t --kernel $k \
      --out "$tmp/k$k$t" >"$tmp/kout" 2>&1 || fail "falsify --kernel $k --threads $t: $(cat "$tmp/kout")"
  done
  cmp -s "$tmp/k${k}1/falsify.json" "$tmp/k${k}2/falsify.json" || fail "--kernel $k: falsify.json differs between 1 and 2 threads"
  cmp -s "$tmp/k${k}1/trace.csv" "$tmp/k${k}2/trace.csv" || fail "--kernel $k: trace.csv differs between 1 and 2 threads"
  for cx in "$tmp/k${k}1"/best_*.json; do
    cmp -s "$cx" "$tmp/k${k}2/$(basename "$cx")" || fail "--kernel $k: $(basename "$cx") differs between 1 and 2 threads"
  done
  python3 -c "import json,sys; k=json.load(open(sys.argv[1]))['kernel']; \
assert (k == 'scalar') == (sys.argv[2] == 'scalar'), k" "$tmp/k${k}1/falsify.json" $k ||
    fail "--kernel $k: falsify.json does not name its kernel"
done
"$esv" simulate --replay "$tmp/kbatched1/best_envelope_search.json" --out "$tmp/kreplay" >"$tmp/rout" 2>&1
now=$(grep '^replay of case' "$tmp/rout" | sed -E 's/.*worst envelope ratio ([^ ]+) \(recorded ([^)]+)\).*/\1 \2/')
set -- $now
[ -n "${1:-}" ] && [ "$1" = "$2" ] || fail "lanes: replay worst ratio ${1:-?} differs from the recorded ${2:-?}"
# steps_per_period = "auto": the candidates run at the step the error control chooses, as esv run's.
sed 's/^steps_per_period = .*/steps_per_period = "auto"/' "$file" > "$tmp/auto.toml"
"$esv" falsify "$tmp/auto.toml" --budget 2 --objective tail --restarts 1 --out "$tmp/auto" \
  >"$tmp/aout" 2>&1 || fail "falsify on steps_per_period auto: $(cat "$tmp/aout")"
"$esv" simulate "$tmp/auto.toml" --out "$tmp/asim" >"$tmp/asout" 2>"$tmp/aserr" || fail "simulate auto"
chosen=$(sed -n 's/.*steps_per_period auto -> \([0-9]*\) .*/\1/p' "$tmp/aserr")
python3 -c "import json,sys; j=json.load(open(sys.argv[1])); \
assert j['steps_per_period_auto'] and j['steps_per_period'] == int(sys.argv[2]), j['steps_per_period']" \
  "$tmp/auto/falsify.json" "${chosen:-0}" || fail "falsify did not take the auto step ${chosen:-?}"
echo ok
