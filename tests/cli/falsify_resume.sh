#!/usr/bin/env bash
# esv falsify --resume after SIGKILL: a search killed while held after N simulations
# (ESV_TEST_HOLD=rows:N, at three moments: after the paper's cases, after the random sample, in
# the CMA-ES searches) and resumed ends with the falsify.json, trace.csv and best cases of an
# uninterrupted search, for 1 and 2 threads; the resume takes the journal's simulations
# (evaluations.jsonl) instead of running them. A journal of other options is refused, and esv run
# refuses a killed search's folder.
set -euo pipefail
esv="$1"; root="$2"
. "$root/tests/lib/hold.sh"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
cp "$root/campaigns/ci/ci_cor3_ex41.toml" "$tmp/c.toml"
args=(falsify "$tmp/c.toml" --budget 24 --restarts 2)
fail() { echo "FAIL: $*"; exit 1; }
same() {  # same DIR: the uninterrupted search's results
  /usr/bin/python3 - "$tmp/whole" "$1" <<'PY' || fail "$1 differs from the uninterrupted search"
import json, os, sys
a, b = sys.argv[1:3]
strip = lambda j: {k: v for k, v in j.items() if "seconds" not in k}
ja, jb = (strip(json.load(open(f"{d}/falsify.json"))) for d in (a, b))
assert ja == jb, "falsify.json"
for f in sorted(os.listdir(a)):
    if f == "trace.csv" or f.startswith("best_"):
        assert open(f"{a}/{f}").read() == open(f"{b}/{f}").read(), f
PY
}
"$esv" "${args[@]}" --out "$tmp/whole" --threads 1 > /dev/null
grep -q '"interrupted": false' "$tmp/whole/falsify.json" || fail "the whole search was interrupted"
for threads in 1 2; do
  for n in 2 26 70; do
    d="$tmp/kill-$threads-$n"
    ESV_TEST_HOLD=rows:$n "$esv" "${args[@]}" --out "$d" --threads "$threads" > "$d.log" 2>&1 &
    pid=$!
    [ "$(await_hold "$d.log")" = "$pid" ] || fail "no hold at $n simulations"
    kill -KILL "$pid"; wait "$pid" 2> /dev/null || true
    [ ! -f "$d/falsify.json" ] || fail "a killed search wrote falsify.json"
    if [ "$n" = 26 ] && [ "$threads" = 1 ]; then  # the killed folder is a search's
      set +e; "$esv" run "$tmp/c.toml" --out "$d" --progress never > /dev/null 2> "$tmp/err"; rc=$?; set -e
      [ "$rc" = 2 ] && grep -q "evaluations.jsonl.*esv falsify" "$tmp/err" || fail "esv run into a killed search: $rc $(cat "$tmp/err")"
      set +e; "$esv" "${args[@]}" --out "$d" --seed 2 --resume > /dev/null 2> "$tmp/err"; rc=$?; set -e
      [ "$rc" = 2 ] && [ "$(wc -l < "$tmp/err")" = 1 ] && grep -q "evaluations.jsonl: --resume: made by another search" "$tmp/err" ||
        fail "a journal of another seed was resumed: $rc $(cat "$tmp/err")"
      # The kernel makes the batches too (lanes round differently): generic8, which auto never
      # picks, is another search's.
      set +e; "$esv" "${args[@]}" --out "$d" --kernel generic8 --resume > /dev/null 2> "$tmp/err"; rc=$?; set -e
      [ "$rc" = 2 ] && grep -q "made by another search" "$tmp/err" ||
        fail "a journal of another kernel was resumed: $rc $(cat "$tmp/err")"
    fi
    "$esv" "${args[@]}" --out "$d" --threads "$threads" --resume > "$d.resume" ||
      fail "resume after a kill at $n ($threads threads)"
    grep -q "resumed: [1-9][0-9]* simulations taken" "$d.resume" || fail "nothing taken from the journal at $n"
    same "$d"
  done
done
# A complete folder resumed: everything from the journal, the same results.
sims=$(/usr/bin/python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["simulations"])' "$tmp/whole/falsify.json")
"$esv" "${args[@]}" --out "$tmp/whole" --threads 2 --resume | grep -q "resumed: $sims simulations" ||
  fail "a complete search resumed did not take its $sims simulations from its journal"
same "$tmp/whole"
echo ok
