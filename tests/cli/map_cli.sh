#!/usr/bin/env bash
# esv map end to end: bad input is one line and exit 2 (unknown key with its hint, N < 2, a range
# outside the key's values, a --search budget < 1, an existing folder, work above
# the README's limits); a map killed by SIGKILL and resumed equals an uninterrupted one byte for
# byte (map.csv) and in map.json's reproducible part, and so does one stopped by SIGINT (exit 130);
# `esv report` on a map folder writes the page and both figures.
set -euo pipefail
esv="$1"; root="$2"
. "$root/tests/lib/hold.sh"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
c="$root/campaigns/paper/ex3_1_corollary2.toml"

expect_bad() {  # expect_bad "needle" args...
  local needle="$1"; shift
  set +e; "$esv" map "$@" > "$tmp/out" 2> "$tmp/err"; local rc=$?; set -e
  [ "$rc" -eq 2 ] || { echo "expected exit 2, got $rc: $*"; cat "$tmp/err"; exit 1; }
  [ "$(wc -l < "$tmp/err")" -eq 1 ] || { echo "expected one line: $*"; cat "$tmp/err"; exit 1; }
  grep -qF -- "$needle" "$tmp/err" || { echo "missing '$needle': $*"; cat "$tmp/err"; exit 1; }
}
expect_bad "did you mean plant.output_delay?" "$c" --x plant.output_dealy=1:2:3 --out "$tmp/a"
expect_bad "N = 1 must be >= 2" "$c" --x algorithm.epsilon=0.1:1:1 --out "$tmp/a"
expect_bad "must be > 0" "$c" --x plant.output_delay=-1:2:3 --out "$tmp/a"
expect_bad "outside 1..1 (1-based" "$c" --x "plant.input_delays[2]=1:2:3" --out "$tmp/a"
expect_bad "--search: must be in [1, 1000000], got 0" "$c" --x algorithm.epsilon=0.1:1:3 --search 0 --out "$tmp/a"
expect_bad "malformed" "$c" --x algorithm.epsilon:0.1:1:3 --out "$tmp/a"
[ ! -e "$tmp/a" ] || { echo "a refused map left a folder"; exit 1; }
# Work limits, refused before any case runs and before map.csv exists: one point's steps, and
# the whole grid's case-steps (each alone within the per-case limit).
expect_bad "steps per case, above the limit" "$c" --x algorithm.epsilon=0.2:3:3 --horizon 1e12 --out "$tmp/big"
expect_bad "case-steps, above the limit" "$c" --x algorithm.epsilon=0.2:3:12 --cases 1000000 --horizon 1e5 --out "$tmp/big"
[ ! -e "$tmp/big/map.csv" ] || { echo "a map refused for its size left map.csv"; exit 1; }

# A quick map: Corollary 2 of Example 3.1 over ε, short horizon, coarse step.
sed -e 's/^horizon = .*/horizon = 2000.0/' -e 's/^steps_per_period = .*/steps_per_period = 32/' "$c" > "$tmp/c.toml"
args=(--x algorithm.epsilon=0.2:3:12 --cases 6 --progress never)
"$esv" map "$tmp/c.toml" "${args[@]}" --out "$tmp/ref" --threads 2 > "$tmp/ref.log"
grep -q "empirically convergent" "$tmp/ref.log"
expect_bad "use --resume" "$tmp/c.toml" "${args[@]}" --out "$tmp/ref"

rows() { [ -f "$1/map.csv" ] && echo $(( $(wc -l < "$1/map.csv") - 2 )) || echo 0; }
# Held after two rows (ESV_TEST_HOLD), then killed or interrupted there, whatever the speed.
ESV_TEST_HOLD=rows:2 "$esv" map "$tmp/c.toml" "${args[@]}" --out "$tmp/kill" --threads 1 > "$tmp/kill.log" 2>&1 &
pid=$!
[ "$(await_hold "$tmp/kill.log")" = "$pid" ] || { echo "the hold names another pid"; exit 1; }
kill -KILL "$pid"
set +e; wait "$pid"; rc=$?; set -e
[ "$rc" -eq 137 ] || { echo "SIGKILL: expected 137, got $rc"; exit 1; }
[ "$(rows "$tmp/kill")" -ge 2 ] && [ "$(rows "$tmp/kill")" -lt 12 ] || { echo "SIGKILL: $(rows "$tmp/kill") rows kept"; exit 1; }
"$esv" map "$tmp/c.toml" "${args[@]}" --out "$tmp/kill" --threads 2 --resume > "$tmp/resume.log"
grep -q "resumed" "$tmp/resume.log"
cmp "$tmp/ref/map.csv" "$tmp/kill/map.csv" || { echo "map.csv differs after resume"; exit 1; }
/usr/bin/python3 - "$tmp/ref/map.json" "$tmp/kill/map.json" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
assert b["run"]["resumed"] > 0, b["run"]
a.pop("run"); b.pop("run")
assert a == b, "map.json differs after resume"
# Step halving: every simulated point reran its worst case at dt/2 (this campaign is continuous),
# and at 32 steps per period the tail figure moves by far less than the figure itself.
h = a["step_halving"]
assert h["points"] == 12, h
assert 0 < h["max_abs_error"] and h["max_rel_error"] < 0.05, h
PY

# The SIMD lanes (the default kernel where the CPU has them) against the scalar loop: the same
# outcomes at every point, tail figures within 1e-10 relative (lanes agree to rounding).
"$esv" map "$tmp/c.toml" "${args[@]}" --out "$tmp/scalar" --kernel scalar > /dev/null
/usr/bin/python3 - "$tmp/ref/map.csv" "$tmp/scalar/map.csv" <<'PY'
import csv, sys
rows = [list(csv.DictReader(open(p).read().splitlines()[1:])) for p in sys.argv[1:3]]
assert len(rows[0]) == len(rows[1]) == 12
for a, b in zip(*rows):
    for c in ("converged", "diverged", "left_box", "undecided", "convergent", "box_exits"):
        assert a[c] == b[c], (a["point"], c, a[c], b[c])
    ta, tb = float(a["tail_max"]), float(b["tail_max"])
    assert abs(ta - tb) <= 1e-10 * abs(tb), (a["point"], ta, tb)
PY

# SIGINT: exit 130, the points done are kept, and --resume ends with the same map.csv.
ESV_TEST_HOLD=rows:2 "$esv" map "$tmp/c.toml" "${args[@]}" --out "$tmp/int" --threads 1 > "$tmp/int.log" 2>&1 &
pid=$!
[ "$(await_hold "$tmp/int.log")" = "$pid" ] || { echo "the hold names another pid"; exit 1; }
held=$(rows "$tmp/int")
kill -INT "$pid"
set +e; wait "$pid"; rc=$?; set -e
[ "$rc" -eq 130 ] || { echo "SIGINT: expected 130, got $rc"; cat "$tmp/int.log"; exit 1; }
grep -q "interrupted (SIGINT)" "$tmp/int.log" || { echo "no interruption line"; cat "$tmp/int.log"; exit 1; }
[ "$(rows "$tmp/int")" -eq "$held" ] && [ "$held" -lt 12 ] || { echo "SIGINT: held at $held rows, $(rows "$tmp/int") after"; exit 1; }
"$esv" map "$tmp/c.toml" "${args[@]}" --out "$tmp/int" --threads 2 --resume > /dev/null
cmp "$tmp/ref/map.csv" "$tmp/int/map.csv" || { echo "map.csv differs after SIGINT + resume"; exit 1; }

# --search: certified points are searched (CMA-ES on tail and asymptotic), the rest say why not,
# and the rows are the same for any thread count.
sargs=(--x algorithm.epsilon=0.2:3:3 --cases 2 --search 6 --progress never)
"$esv" map "$tmp/c.toml" "${sargs[@]}" --out "$tmp/s1" --threads 1 > "$tmp/s1.log"
"$esv" map "$tmp/c.toml" "${sargs[@]}" --out "$tmp/s2" --threads 2 > /dev/null
cmp "$tmp/s1/map.csv" "$tmp/s2/map.csv" || { echo "searched map differs across thread counts"; exit 1; }
grep -q "^search (6 simulations per objective at" "$tmp/s1.log" || { echo "no search line"; cat "$tmp/s1.log"; exit 1; }
/usr/bin/python3 - "$tmp/s1" <<'PY'
import csv, json, math, sys
d = sys.argv[1]
rows = list(csv.DictReader(open(d + "/map.csv").read().splitlines()[1:]))
s = json.load(open(d + "/map.json"))["search"]
searched = [r for r in rows if int(r["search_simulations"]) > 0]
assert s["points"] == len(searched) > 0, (s, len(searched))
for r in rows:
    if r["certified"] == "1":
        assert int(r["search_simulations"]) >= 2 * 6, r["search_simulations"]
        t = float(r["search_tail_ratio"])
        assert math.isfinite(t) and t > 0, r["search_tail_ratio"]
    else:
        assert int(r["search_simulations"]) == 0 and r["search_note"], r
PY

if /usr/bin/python3 -c "import matplotlib" 2>/dev/null; then
  "$esv" report "$tmp/ref" > /dev/null
  for f in report.md report/map_region.png report/map_conservatism.png; do
    [ -s "$tmp/ref/$f" ] || { echo "esv report: $f missing"; exit 1; }
  done
fi
echo ok
