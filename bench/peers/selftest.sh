#!/usr/bin/env bash
# Checks of the peer harness (about 15 s): both peers match the independent reference, and the
# comparison catches a wrong trajectory and refuses grids that do not line up. With ESV_BIN, also
# esv's side: `esv simulate --grid/--steps-per-period/--kernel batched/--time-kernel` and the
# matched-accuracy rule of compare.py --esv-runs on planted errors.
#   [ESV_BIN=build/release/esv] bench/peers/selftest.sh      exit 0 when every check passes
set -uo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
PY=/usr/bin/python3
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
fails=0
check() {  # name, condition command...
  local name="$1"; shift
  if "$@"; then echo "ok   $name"; else echo "FAIL $name"; fails=$((fails + 1)); fi
}
max_err() {  # ref csv -> max_err of csv against ref (compare.py --json)
  "$PY" "$here/compare.py" --ref "$1" --json "$tmp/e.json" "$2" >/dev/null &&
    "$PY" -c "import json; print(next(iter(json.load(open('$tmp/e.json'))['results'].values()))['max_err'])"
}
below() { "$PY" -c "import sys; sys.exit(0 if float('$1') < float('$2') else 1)"; }
between() { "$PY" -c "import sys; sys.exit(0 if float('$2') <= float('$1') <= float('$3') else 1)"; }

make -s -C "$here" || exit 1
lib="$root/build/peers/ex3_2_model.so"
"$PY" "$here/reference_ex3_2.py" --horizon 30 --out "$tmp/ref.csv" >/dev/null || exit 1
Rscript "$here/ex3_2.R" rhs=c rtol=1e-13 atol=1e-13 horizon=30 lib="$lib" out="$tmp/c.csv" >/dev/null || exit 1
Rscript "$here/ex3_2.R" rhs=r rtol=1e-12 atol=1e-12 horizon=30 out="$tmp/r.csv" >/dev/null || exit 1
Rscript "$here/ex3_2.R" rhs=c rtol=1e-6 atol=1e-6 horizon=30 lib="$lib" out="$tmp/c6.csv" >/dev/null || exit 1

e_c=$(max_err "$tmp/ref.csv" "$tmp/c.csv")
check "C peer (tol 1e-13) within 1e-10 of the reference: $e_c" below "$e_c" 1e-10
e_r=$(max_err "$tmp/ref.csv" "$tmp/r.csv")
check "R peer (tol 1e-12) within 1e-9 of the reference: $e_r" below "$e_r" 1e-9
e_6=$(max_err "$tmp/ref.csv" "$tmp/c6.csv")
check "loose tolerance (1e-6) is seen as worse than 1e-8: $e_6" below 1e-8 "$e_6"

# A trajectory wrong by 1e-6 in one component at one time must show exactly that error.
awk -F, 'NR > 1 && $1 == 10 {$3 = sprintf("%.17g", $3 + 1e-6)} {print}' OFS=, "$tmp/ref.csv" >"$tmp/bad.csv"
e_bad=$(max_err "$tmp/ref.csv" "$tmp/bad.csv")
check "a 1e-6 perturbation at t=10 is reported as ~1e-6: $e_bad" between "$e_bad" 0.99e-6 1.01e-6

# Grids that do not line up (0.7 s vs 1 s) are refused, not interpolated.
Rscript "$here/ex3_2.R" rhs=c horizon=30 grid=0.7 lib="$lib" out="$tmp/g.csv" >/dev/null || exit 1
"$PY" "$here/compare.py" --ref "$tmp/ref.csv" "$tmp/g.csv" >/dev/null 2>&1
check "mismatched output grids are refused (exit 2)" test $? -eq 2

# A finer peer grid (0.5 s) holds the reference's 1 s grid: accepted, compared on 1 s.
Rscript "$here/ex3_2.R" rhs=c rtol=1e-13 atol=1e-13 horizon=30 grid=0.5 lib="$lib" out="$tmp/f.csv" >/dev/null || exit 1
e_f=$(max_err "$tmp/ref.csv" "$tmp/f.csv")
check "a finer peer grid is compared on the common times: $e_f" below "$e_f" 1e-10

# esv's output times (D_M + m dt-grid, any phase): reference and peer both written at a CSV's t.
awk -F, 'NR == 1 {print "t"} NR > 1 {printf "%.17g\n", 0.000273437500000 + (NR - 2)}' "$tmp/ref.csv" >"$tmp/times.csv"
"$PY" "$here/reference_ex3_2.py" --horizon 30 --times-from "$tmp/times.csv" --out "$tmp/ref_t.csv" >/dev/null || exit 1
Rscript "$here/ex3_2.R" rhs=c rtol=1e-13 atol=1e-13 horizon=30 times_file="$tmp/times.csv" lib="$lib" out="$tmp/c_t.csv" >/dev/null || exit 1
e_t=$(max_err "$tmp/ref_t.csv" "$tmp/c_t.csv")
check "peer and reference at another CSV's times agree: $e_t" below "$e_t" 1e-10
n_t=$("$PY" -c "import json; print(next(iter(json.load(open('$tmp/e.json'))['results'].values()))['common_times'])")
check "... at all 30 of those times: $n_t" test "$n_t" -eq 30

# esv's side (ESV_BIN set): the bench options of `esv simulate` and the matched-accuracy rule.
if [[ -n "${ESV_BIN:-}" ]]; then
  camp="$root/campaigns/paper/ex3_2_theorem1.toml"
  esv_run() {  # dir spp kernel [more]
    local d="$1" spp="$2" k="$3"; shift 3
    "$ESV_BIN" simulate "$camp" --horizon 30 --steps-per-period "$spp" --grid 1 --kernel "$k" \
      --out "$d" "$@" >"$d.log" 2>&1
  }
  esv_run "$tmp/e16" 16 batched --time-kernel 8 --time-repeats 3 || { cat "$tmp/e16.log"; exit 1; }
  esv_run "$tmp/s16" 16 scalar || exit 1
  esv_run "$tmp/e64" 64 batched --time-kernel 8 --time-repeats 3 || exit 1
  # Rows at D_M + m (m = 0, 1, ...), the same times at both steps.
  rows_ok=$("$PY" - "$tmp/e16/trajectory.csv" "$tmp/e64/trajectory.csv" "$tmp/e16/trajectory.json" <<'PY'
import csv, json, sys
dm = json.load(open(sys.argv[3]))["D_M"]
ts = [[float(r["t"]) for r in csv.DictReader(open(p))] for p in sys.argv[1:3]]
ok = len(ts[0]) == len(ts[1]) == 28 and all(abs(a - b) < 1e-9 and abs(a - dm - m) < 1e-9
                                           for m, (a, b) in enumerate(zip(*ts)))
print(1 if ok else 0)
PY
)
  check "--grid 1: rows at D_M + m, the same at spp 16 and 64" test "$rows_ok" = 1
  # The batched trajectory is the scalar one to rounding (1e-12 relative).
  e_bs=$(max_err "$tmp/s16/trajectory.csv" "$tmp/e16/trajectory.csv")
  check "batched and scalar trajectories agree to 1e-12: $e_bs" below "$e_bs" 1e-12
  # Kernel timing: positive per-case times, batched = call / 8, the steps of the horizon.
  kt_ok=$("$PY" - "$tmp/e16/trajectory.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1])); k = j["kernel_timing"]; b = k["batched"]["timing"]
s = k["scalar"]["timing"]
steps = round((30 - j["D_M"]) / j["dt"])
ok = (b["cases_per_call"] == 8 and 0 < b["cpu_s_per_case"] and
      abs(b["cpu_s_per_case"] * 8 - b["cpu_s_per_call"]) < 1e-12 and 0 < s["cpu_s_per_case"] and
      abs(b["steps"] - steps) <= 1 and b["steps"] == s["steps"] and len(b["wall_s_all"]) == 3
      and j["steps_per_period"] == 16 and abs(j["dt"] - 0.25 / 32) < 1e-15)
print(1 if ok else 0)
PY
)
  check "kernel_timing: per case = call / 8, both kernels, the run's steps" test "$kt_ok" = 1
  "$ESV_BIN" simulate "$camp" --horizon 30 --steps-per-period 16 --grid 0.7 --out "$tmp/bad" \
    >/dev/null 2>&1
  check "--grid that is not a whole number of steps is refused (exit 2)" test $? -eq 2

  # The matching rule on planted errors: esv runs at spp 8/16/24/32 with errors 1e-8, 1e-10
  # (lucky), 5e-10, 1e-11 against the reference; a peer run with error 2e-10 must be matched to
  # spp 32 (24 is above it, so 16 does not count), one with 6e-10 to spp 16.
  i=0
  : >"$tmp/runs.txt"
  for spec in "8 1e-8 0.004" "16 1e-10 0.008" "24 5e-10 0.012" "32 1e-11 0.016"; do
    read -r spp err tcall <<<"$spec"
    d="$tmp/plant$spp"; mkdir -p "$d"
    awk -F, -v e="$err" 'NR == 1 {print "t,theta_hat_1,theta_hat_2"} NR > 1 {printf "%.17g,%.17g,%.17g\n", $1, $2 + (NR == 12 ? e : 0), $3}' \
      "$tmp/ref.csv" >"$d/trajectory.csv"
    "$PY" - "$d/trajectory.json" "$spp" "$tcall" <<'PY'
import json, sys
spp, call = int(sys.argv[2]), float(sys.argv[3])
t = lambda n: {"cases_per_call": n, "wall_s_per_case": call / n, "cpu_s_per_case": call / n,
               "ns_per_case_step_cpu": 1.0, "steps": 100}
json.dump({"kernel": "batched", "steps_per_period": spp, "dt": 0.25 / (2 * spp), "horizon": 30,
           "kernel_timing": {"batched": {"isa": "x", "timing": t(8)},
                             "scalar": {"timing": t(1)}, "excluded": "start-up"}},
          open(sys.argv[1], "w"))
PY
    echo "$d" >>"$tmp/runs.txt"
  done
  for spec in "2e-10 a" "6e-10 b" "1e-12 c"; do
    read -r err tag <<<"$spec"
    awk -F, -v e="$err" 'NR == 1 {print} NR > 1 {printf "%.17g,%.17g,%.17g\n", $1, $2, $3 + (NR == 5 ? e : 0)}' \
      "$tmp/ref.csv" >"$tmp/peer_$tag.csv"
  done
  { echo "group,rhs,method,rtol,atol,horizon,repeats,wall_s_median,wall_s_min,cpu_s_median,steps,fevals,out"
    echo "P,c,x,1e-12,1e-12,30,1,0.5,0.5,0.5,1,1,$tmp/peer_a.csv"
    echo "P,c,x,1e-11,1e-11,30,1,0.3,0.3,0.3,1,1,$tmp/peer_b.csv"
    echo "P,c,x,1e-14,1e-14,30,1,0.9,0.9,0.9,1,1,$tmp/peer_c.csv"; } >"$tmp/timings.csv"
  "$PY" "$here/compare.py" --ref "$tmp/ref.csv" --timings "$tmp/timings.csv" --esv-runs "$tmp/runs.txt" \
    --time cpu --json "$tmp/m.json" >/dev/null || exit 1
  pick=$("$PY" -c "
import json
m = {r['rtol']: r['esv'] for r in json.load(open('$tmp/m.json'))['matched_esv']}
a, b, c = m['1e-12'], m['1e-11'], m['1e-14']
print(a['steps_per_period'], round(a['ratio_batched'], 6), round(a['ratio_scalar'], 6),
      b['steps_per_period'], round(b['ratio_batched'], 6), c)")
  check "matched: peer 2e-10 -> spp 32 (ratio 0.5/0.002 = 250, scalar 0.5/0.016), 6e-10 -> spp 16 (0.3/0.001), 1e-12 -> none: $pick" \
    test "$pick" = "32 250.0 31.25 16 300.0 None"
fi

echo "$fails failure(s)"
exit $((fails > 0))
