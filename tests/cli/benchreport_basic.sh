#!/usr/bin/env bash
# bench/report/make_report.py on synthetic inputs (no benchmark is run): a baseline with one
# benchmark 20% faster than now must be flagged, one 5% faster must not, a 20% speed-up must not;
# a cases/s drop of 25% is a slow-down; per-step counters, batched/scalar ratio from one run,
# repeats' medians and --fail-on-slowdown are checked too.  args: $1 = esv (unused), $2 = repo root
set -euo pipefail
root=${2:-$(cd "$(dirname "$0")/../.." && pwd)}
gen="$root/bench/report/make_report.py"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; echo "--- REPORT.md"; cat "$tmp/REPORT.md" 2>/dev/null; exit 1; }

# Google Benchmark 1.7 JSON, 3 repetitions + aggregates. ns_per_step medians: continuous n=2
# 120 (baseline 100: +20%), sampled n=2 10.5 (baseline 10: +5%), continuous n=4 80 (baseline
# 100: a speed-up); batched 15 vs scalar 120 in the same run (ratio 8.00x).
/usr/bin/python3 - "$tmp/bench.json" <<'PY'
import json, sys
def reps(name, cpu_ms, counters, unit="ms"):
    out = []
    for i, f in enumerate((1.0, 0.9, 1.3)):  # median = the first; a mean would differ
        r = {"name": name, "run_name": name, "run_type": "iteration", "repetitions": 3,
             "repetition_index": i, "threads": 1, "iterations": 10, "real_time": 2 * cpu_ms * f,
             "cpu_time": cpu_ms * f, "time_unit": unit}
        r.update({k: v * f for k, v in counters.items()})
        out.append(r)
    for agg in ("mean", "median", "stddev", "cv"):
        out.append({"name": f"{name}_{agg}", "run_name": name, "run_type": "aggregate",
                    "aggregate_name": agg, "repetitions": 3, "threads": 1, "iterations": 3,
                    "real_time": 999.0, "cpu_time": 999.0, "time_unit": unit})
    return out
b = []
b += reps("BM_SimContinuous/2", 5.0, {"ns_per_step": 120.0, "steps_per_s": 1e9 / 120, "state_bytes": 4096})
b += reps("BM_SimContinuous/4", 5.0, {"ns_per_step": 80.0, "steps_per_s": 1e9 / 80, "state_bytes": 8192})
b += reps("BM_SimSampled/2", 1.0, {"ns_per_step": 10.5, "steps_per_s": 1e9 / 10.5, "state_bytes": 512})
# as Google Benchmark writes a kIsRate|kInvert counter: seconds per step (15 ns)
b += reps("BM_BatchedContinuousEx32/1", 1.0, {"ns_per_case_step": 15e-9})
b += reps("BM_ScalarContinuousEx32", 8.0, {"ns_per_case_step": 120.0})
b += reps("BM_DrawCase/0", 2.0, {"items_per_second": 5e5}, unit="us")
json.dump({"context": {"date": "2026-12-14T18:00:00+00:00", "host_name": "synthetic", "num_cpus": 2,
                       "load_avg": [1.5, 2.0, 2.5], "library_build_type": "release"},
           "benchmarks": b}, open(sys.argv[1], "w"))
PY
cat > "$tmp/tp.txt" <<'TXT'
Example 3.2 Monte Carlo, horizon 1500 s, 60 cases, audit_fraction 0.0 (2 cores, load 1.0 1.0 1.0)
  1 thread : 1.000 s, 60.00 cases/s (CPU 1.00 s: 60.0 cases per CPU-second)
  2 threads: 0.750 s, 80.00 cases/s (CPU 1.20 s), parallel efficiency 66.7 %
TXT
cat > "$tmp/base.json" <<'JSON'
{"schema": 1, "meta": {"date": "synthetic", "commit": "abc", "mode": "quick", "load": ["1 1 1"]},
 "metrics": {
  "bench:BM_SimContinuous/2": {"value": 100.0, "unit": "ns_per_step", "better": "lower"},
  "bench:BM_SimContinuous/4": {"value": 100.0, "unit": "ns_per_step", "better": "lower"},
  "bench:BM_SimSampled/2": {"value": 10.0, "unit": "ns_per_step", "better": "lower"},
  "bench:BM_DrawCase/0": {"value": 2000.0, "unit": "cpu_ns", "better": "lower"},
  "bench:BM_Gone": {"value": 1.0, "unit": "cpu_ns", "better": "lower"},
  "throughput:2_threads": {"value": 100.0, "unit": "cases/s", "better": "higher"}}}
JSON
echo "peer: Rscript not found, skipped" > "$tmp/notes.txt"

/usr/bin/python3 "$gen" --gbench "$tmp/bench.json" --throughput "$tmp/tp.txt" --baseline "$tmp/base.json" \
  --notes "$tmp/notes.txt" --mode quick --out "$tmp/REPORT.md" --write-baseline "$tmp/new_base.json" > /dev/null
r="$tmp/REPORT.md"
row() { grep -F "| \`$1\` |" "$r" | grep -F "| $2 |" || fail "no row for $1 ($2)"; }
row bench:BM_SimContinuous/2 ns_per_step | grep -q "+20.0%.*SLOWER" || fail "20% slow-down not flagged"
row bench:BM_SimSampled/2 ns_per_step | grep -q "SLOWER" && fail "5% change flagged"
row bench:BM_SimSampled/2 ns_per_step | grep -qF "+5.0%" || fail "5% change not reported as +5.0%"
row bench:BM_SimContinuous/4 ns_per_step | grep -q "SLOWER" && fail "a speed-up flagged"
row bench:BM_DrawCase/0 cpu_ns | grep -q "SLOWER" && fail "unchanged CPU time flagged"
row throughput:2_threads cases/s | grep -q "+25.0%.*SLOWER" || fail "cases/s drop 100 -> 80 not a 25% slow-down"
grep -q "2 slow-down(s) beyond 10%" "$r" || fail "summary line does not count 2 slow-downs"
grep -q "In the baseline, not in this run: \`bench:BM_Gone\`" "$r" || fail "missing benchmark not listed"
# kernel table: medians of the repeats (not the aggregates' 999), loop / n / kernel, state bytes
grep -F "| continuous | 2 | scalar | scalar (baseline ISA) | \`BM_SimContinuous/2\` | 120 |" "$r" | grep -qF "| 4096 | 3 |" \
  || fail "continuous n=2 row (median 120 ns, 4096 bytes, 3 repeats)"
grep -qF "| sampled | 2 | scalar | scalar (baseline ISA) | \`BM_SimSampled/2\` | 10.5 |" "$r" || fail "sampled n=2 row"
grep -qF "| continuous | 2 | batched | auto | \`BM_BatchedContinuousEx32/1\` | 15 |" "$r" || fail "batched row"
grep -F "\`BM_BatchedContinuousEx32/1\` | \`BM_ScalarContinuousEx32\`" "$r" | grep -qF "**8.00x**" \
  || fail "batched/scalar ratio from the same run"
grep -qF "| \`BM_DrawCase/0\` | 2 µs | 4 µs |" "$r" || fail "other benchmark: median CPU time 2 us (not the aggregates' 999)"
grep -qF "| 2 | 0.750 | **80.0** | 1.20 | 50.0 |" "$r" || fail "throughput row (50 cases per CPU-second)"
grep -q "Not measured: peer: Rscript not found" "$r" || fail "skip note for the peer"
grep -q "Not measured:.*mpi" "$r" || fail "MPI section should say it was not measured"
# the written baseline holds this run's figures: compared with itself nothing is flagged
/usr/bin/python3 "$gen" --gbench "$tmp/bench.json" --baseline "$tmp/new_base.json" --out "$tmp/R2.md" \
  --fail-on-slowdown > /dev/null || fail "run against its own baseline exited non-zero"
grep -q "No slow-down beyond 10%" "$tmp/R2.md" || fail "self-comparison flagged something"
# Baselines per instruction set: the run records its ISA and the kernels' instruction sets, and a
# baseline of another ISA is never compared (a baseline without one still is, as before).
cat > "$tmp/kernels.txt" <<'TXT'
kernel   lanes  instruction set                      this CPU
avx512       8  x86-64 AVX-512 F/DQ/VL/BW + FMA      no
avx2         4  x86-64 AVX2 + FMA                    yes (auto)
sse2         2  x86-64 SSE2 (baseline)               yes
scalar       1  any (the reference loops)            yes
auto picks: avx2
TXT
/usr/bin/python3 "$gen" --gbench "$tmp/bench.json" --baseline "$tmp/base.json" --isa avx2 \
  --kernels "$tmp/kernels.txt" --out "$tmp/R5.md" --write-baseline "$tmp/avx2_base.json" > /dev/null
grep -qF -- "- instruction set: \`--kernel auto\` runs **avx2** here; implementations this CPU runs: avx2 (x86-64 AVX2 + FMA), sse2 (x86-64 SSE2 (baseline)), scalar (any (the reference loops))" "$tmp/R5.md" \
  || fail "ISA line of the header"
grep -q "SLOWER" "$tmp/R5.md" || fail "a baseline without an ISA is no longer compared"
/usr/bin/python3 -c "import json,sys; d=json.load(open(sys.argv[1])); sys.exit(d['meta']['isa'] != 'avx2')" \
  "$tmp/avx2_base.json" || fail "the written baseline does not record its ISA"
/usr/bin/python3 - "$tmp/base.json" "$tmp/avx512_base.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1])); d.setdefault("meta", {})["isa"] = "avx512"
json.dump(d, open(sys.argv[2], "w"))
PY
/usr/bin/python3 "$gen" --gbench "$tmp/bench.json" --baseline "$tmp/avx512_base.json" --isa avx2 \
  --fail-on-slowdown --out "$tmp/R6.md" > /dev/null || fail "another ISA's baseline was compared (exit != 0)"
grep -q "SLOWER" "$tmp/R6.md" && fail "an avx512 baseline was compared with an avx2 run"
grep -q "holds avx512 figures, this run's are avx2: not compared" "$tmp/R6.md" || fail "no note on the ISA mismatch"
# --fail-on-slowdown: exit 3 with the 20% slow-down
set +e
/usr/bin/python3 "$gen" --gbench "$tmp/bench.json" --baseline "$tmp/base.json" --out "$tmp/R3.md" \
  --fail-on-slowdown > /dev/null
rc=$?
set -e
[ "$rc" = 3 ] || fail "--fail-on-slowdown exit status $rc, expected 3"
# a threshold above 25% flags nothing
/usr/bin/python3 "$gen" --gbench "$tmp/bench.json" --throughput "$tmp/tp.txt" --baseline "$tmp/base.json" \
  --threshold 0.3 --out "$tmp/R4.md" > /dev/null
grep -q "SLOWER" "$tmp/R4.md" && fail "threshold 0.3 still flags"
# Peer rows from compare.py --esv-runs: per peer run, esv's kernel per case at matched accuracy;
# the target row takes the smallest ratio (C: 40x and 60x -> 40x, met; R: 900x, not met), and an
# unmatched C run (no esv step as accurate) makes the C figure 0.
/usr/bin/python3 - "$tmp/peer.json" "$tmp/peer_unmatched.json" <<'PY'
import json, sys
def m(peer, rtol, err, t, ratio):
    return {"time": "cpu", "peer": peer, "rtol": rtol, "atol": rtol, "horizon": 200.0,
            "peer_err": err, "peer_time_s": t, "peer_steps": 1,
            "esv": {"steps_per_period": 24, "dt": 0.005, "err": err / 2,
                    "batched_s_per_case": t / ratio, "scalar_s_per_case": 6 * t / ratio,
                    "ratio_batched": ratio, "ratio_scalar": ratio / 6}}
runs = [{"horizon": 200.0, "steps_per_period": 24, "dt": 0.005, "steps": 40000, "max_err": 1e-10,
         "isa": "avx512", "excluded": "start-up", "batched_cpu_s": 4e-4, "scalar_cpu_s": 2.4e-3,
         "batched_ns_per_step_cpu": 10.0, "scalar_ns_per_step_cpu": 60.0}]
d = {"runs": [], "esv_runs": runs, "matched_esv": [m("deSolve-C-adams", "1e-12", 3e-10, 0.045, 40.0),
     m("deSolve-C-lsoda", "1e-12", 2.5e-10, 0.06, 60.0), m("deSolve-R-lsoda", "1e-12", 2.8e-10, 3.0, 900.0)]}
json.dump(d, open(sys.argv[1], "w"))
d["matched_esv"].append(dict(m("deSolve-C-lsoda", "1e-14", 4e-12, 0.1, 1.0), esv=None))
json.dump(d, open(sys.argv[2], "w"))
PY
/usr/bin/python3 "$gen" --peer "$tmp/peer.json" --out "$tmp/R5.md" > /dev/null
grep -F "deSolve C / esv (esv kernel per case, matched accuracy" "$tmp/R5.md" | grep -qF "| 40.0 | >= 30x | yes |" \
  || { cat "$tmp/R5.md"; fail "C target row: smallest matched ratio 40x, met"; }
grep -F "deSolve R / esv (esv kernel per case" "$tmp/R5.md" | grep -qF "| 900 | >= 1000x | no |" \
  || fail "R target row: 900x, not met"
grep -qF "| deSolve-C-adams | 1e-12 | 200 | 3.00e-10 | 0.045 | 24 | 1.50e-10 | 0.00112 | **40x** | 0.00675 | 7x |" "$tmp/R5.md" \
  || fail "matched peer row"
grep -qF "| 200 | 24 | 0.005 | 40000 | 1.00e-10 | 0.0004 | 10 | 0.0024 | 60 |" "$tmp/R5.md" || fail "esv step row"
/usr/bin/python3 "$gen" --peer "$tmp/peer_unmatched.json" --out "$tmp/R6.md" > /dev/null
grep -F "deSolve C / esv (esv kernel" "$tmp/R6.md" | grep -qF "| 0.0 | >= 30x | no |" \
  || fail "an unmatched peer run must make the C target unmet"
grep -qF "no esv step tried is as accurate" "$tmp/R6.md" || fail "unmatched row"
echo "benchreport_basic: ok"
