#!/usr/bin/env bash
# One command for the timing report: runs the Google Benchmark suite (esv_bench, medians of
# repeats, repeats randomly interleaved so that a burst of load from other sessions spreads over
# all benchmarks), bench/mc_throughput.sh, bench/mpi_efficiency.sh and bench/peers/run_peer.sh,
# then bench/report/make_report.py writes results/bench/REPORT.md. Raw data: results/bench/raw/
# (esv_bench.json = --benchmark_out, mc_throughput.txt, mpi.json, peers/timings_*.json,
# load.txt = load averages during the run, notes.txt = what was skipped and why).
#
#   bash bench/run_all.sh [--quick] [--update-baseline] [--strict] [--skip LIST] [--filter REGEX]
#                         [--build DIR]
#   --quick            short run: 5 repeats of 0.1 s per benchmark (full: 9 of 0.5 s), 200 Monte Carlo cases (full: 1000),
#                      1 MPI repeat of 96 cases (full: 3 of 200), peer at two tolerances (full: six),
#                      200 s and, for the C peer, 1500 s (a few minutes; the first run also
#                      computes the 1500 s reference, ~80 s, cached in results/bench/raw/peers)
#   --update-baseline  also write this run's figures to results/bench/baseline-<isa>.json (commit it;
#                      <isa>: the implementation `esv kernels` says auto picks, e.g. avx512, avx2)
#   --strict           exit 3 when a slow-down beyond 10% against the baseline is flagged
#   --skip LIST        comma-separated: bench, throughput, mpi, peer
#   --filter REGEX     --benchmark_filter for esv_bench (default: all)
#   --build DIR        build folder (default build/release; needs targets esv and esv_bench)
# Each step is optional: a missing tool (esv_bench, esv, mpirun / MPI build, Rscript / deSolve)
# is noted in the report and the rest still runs.
set -uo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
PY=/usr/bin/python3
quick=0; update=0; strict=0; skip=","; filter=""; build="$root/build/release"
while [ $# -gt 0 ]; do
  case "$1" in
    --quick) quick=1 ;;
    --update-baseline) update=1 ;;
    --strict) strict=1 ;;
    --skip) skip=",$2,"; shift ;;
    --filter) filter=$2; shift ;;
    --build) build=$(realpath "$2"); shift ;;
    -h|--help) sed -n '2,20p' "$0"; exit 0 ;;
    *) echo "run_all.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
  shift
done
esv="$build/esv"; bench="$build/bench/esv_bench"
out="$root/results/bench"; raw="$out/raw"
mkdir -p "$raw/peers"
rm -f "$raw/esv_bench.json" "$raw/esv_bench.txt" "$raw/mc_throughput.txt" "$raw/mpi.json" \
      "$raw/mpi.txt" "$raw/peer.txt" "$raw/load.txt" "$raw/notes.txt" "$raw/kernels.txt"
load() { echo "$1 $(cut -d' ' -f1-3 /proc/loadavg)" >> "$raw/load.txt"; }
note() { echo "$*" >> "$raw/notes.txt"; echo "run_all.sh: $*" >&2; }
why() { local w; w=$(grep -m1 -i 'error' "$1" | cut -c1-240); echo "${w:+: $w}"; }
skipped() { [[ "$skip" == *",$1,"* ]]; }
mode=$([ $quick = 1 ] && echo quick || echo full)
report_args=(--mode "$mode" --notes "$raw/notes.txt" --load "$raw/load.txt")
load "start:"

# 1. Google Benchmark suite (scripts/setup.sh does not build it: built here on first use)
if ! skipped bench && [ ! -x "$bench" ] && [ -f "$build/CMakeCache.txt" ]; then
  echo "== building esv_bench (first use)"
  cmake --build "$build" --target esv_bench >/dev/null || note "bench: building esv_bench failed"
fi
if skipped bench; then note "bench: skipped (--skip)"
elif [ ! -x "$bench" ]; then note "bench: $bench not built (cmake --build --preset release --target esv_bench)"
else
  if [ $quick = 1 ]; then reps=5; min_time=0.1; else reps=9; min_time=0.5; fi
  echo "== esv_bench: $reps repeats, min time ${min_time} s each${filter:+, filter $filter}"
  if "$bench" --benchmark_repetitions=$reps --benchmark_min_time=$min_time \
       --benchmark_enable_random_interleaving=true ${filter:+--benchmark_filter="$filter"} \
       --benchmark_out="$raw/esv_bench.json" --benchmark_out_format=json 2>&1 | tee "$raw/esv_bench.txt"; then
    report_args+=(--gbench "$raw/esv_bench.json")
  else
    note "bench: esv_bench failed (see results/bench/raw/esv_bench.txt)$(why "$raw/esv_bench.txt")"
    [ -s "$raw/esv_bench.json" ] && report_args+=(--gbench "$raw/esv_bench.json")
  fi
  load "after esv_bench:"
fi

# 2. Monte Carlo throughput, 1 and 2 threads
if skipped throughput; then note "throughput: skipped (--skip)"
elif [ ! -x "$esv" ]; then note "throughput: $esv not built (target esv)"
else
  cases=$([ $quick = 1 ] && echo 200 || echo 1000)
  echo "== bench/mc_throughput.sh $cases"
  if bash "$root/bench/mc_throughput.sh" "$cases" "$build" 2>&1 | tee "$raw/mc_throughput.txt"; then
    report_args+=(--throughput "$raw/mc_throughput.txt")
  else note "throughput: bench/mc_throughput.sh failed (see results/bench/raw/mc_throughput.txt)$(why "$raw/mc_throughput.txt")"; fi
  load "after mc_throughput:"
fi

# 3. MPI efficiency at 2 ranks
if skipped mpi; then note "mpi: skipped (--skip)"
elif ! command -v mpirun > /dev/null; then note "mpi: mpirun not found (OpenMPI: apt-get install openmpi-bin libopenmpi-dev), skipped"
elif [ ! -x "$esv" ]; then note "mpi: $esv not built (target esv)"
elif ! "$esv" run --help 2>/dev/null | grep -q "MPI: enabled"; then note "mpi: esv was built without MPI, skipped"
else
  echo "== bench/mpi_efficiency.sh"
  if [ $quick = 1 ]; then export CASES=96 REPEATS=1; else export CASES=200 REPEATS=3; fi
  # ISOLATE=1: each rank (and the 1-rank run) in its own session, so that on this shared machine
  # a rank gets a core's share as it would on a cluster node (sched_autogroup gives one session
  # one share however many ranks it runs: without it, 2 ranks get the CPU of 1). MPI_ISOLATE=0
  # measures the plain mpirun instead.
  if ISOLATE="${MPI_ISOLATE:-1}" JSON_OUT="$raw/mpi.json" bash "$root/bench/mpi_efficiency.sh" "$esv" 2>&1 | tee "$raw/mpi.txt"; then
    report_args+=(--mpi "$raw/mpi.json")
  else note "mpi: bench/mpi_efficiency.sh failed (see results/bench/raw/mpi.txt)$(why "$raw/mpi.txt")"; fi
  unset CASES REPEATS
  load "after mpi_efficiency:"
fi

# 4. Peer: deSolve dede (C and R right-hand sides) against esv at matched accuracy
if skipped peer; then note "peer: skipped (--skip)"
elif ! command -v Rscript > /dev/null; then note "peer: Rscript not found (apt-get install r-base-core r-cran-desolve), skipped"
elif ! Rscript -e 'library(deSolve)' > /dev/null 2>&1; then note "peer: R package deSolve missing (apt-get install r-cran-desolve), skipped"
elif [ ! -x "$esv" ]; then note "peer: $esv not built (target esv)"
else
  marker="$raw/peers/.run_all_start"; touch "$marker"
  if [ $quick = 1 ]; then
    peer_env=(TOLS="1e-10 1e-12" REPEATS=3 R_REPEATS=1 ESV_REPEATS=5 LONG=1500)
  else
    peer_env=(TOLS="1e-8 1e-10 1e-11 1e-12 1e-13 1e-14" REPEATS=11 R_REPEATS=3 ESV_REPEATS=11 LONG=1500)
  fi
  time_kind=${PEER_TIME:-cpu}  # CPU time of each process: steadier than wall on a shared machine
  echo "== bench/peers/run_peer.sh 200 (${peer_env[*]}, TIME=$time_kind)"
  if env "${peer_env[@]}" TIME="$time_kind" ESV_BIN="$esv" OUT="$raw/peers" \
       bash "$root/bench/peers/run_peer.sh" 200 2>&1 | tee "$raw/peer.txt"; then
    tj=$(find "$raw/peers" -maxdepth 1 -name 'timings_*.json' -newer "$marker" | sort | tail -1)
    if [ -n "$tj" ]; then report_args+=(--peer "$tj")
    else note "peer: run_peer.sh wrote no timings JSON"; fi
  else note "peer: bench/peers/run_peer.sh failed (see results/bench/raw/peer.txt)$(why "$raw/peer.txt")"; fi
  load "after run_peer:"
fi

load "end:"
# Baselines are kept per instruction set (results/bench/baseline-<isa>.json, <isa> what
# `esv kernels` says auto picks): a run is compared only with figures of the same one.
isa=unknown
if [ -x "$esv" ] && "$esv" kernels > "$raw/kernels.txt" 2>/dev/null; then
  isa=$(awk '/^auto picks:/ {print $3}' "$raw/kernels.txt")
  report_args+=(--kernels "$raw/kernels.txt")
fi
report_args+=(--isa "${isa:-unknown}")
base_file="$out/baseline-${isa:-unknown}.json"
if [ -f "$base_file" ]; then report_args+=(--baseline "$base_file")
else note "baseline: no $(basename "$base_file") (figures of instruction set ${isa:-unknown}): nothing compared; --update-baseline writes it"; fi
[ $update = 1 ] && report_args+=(--write-baseline "$base_file.new")
[ $strict = 1 ] && report_args+=(--fail-on-slowdown)
"$PY" "$root/bench/report/make_report.py" "${report_args[@]}" --out "$out/REPORT.md"
rc=$?
if [ $update = 1 ] && [ -f "$base_file.new" ]; then
  mv "$base_file.new" "$base_file" && echo "run_all.sh: wrote $base_file"
fi
echo "run_all.sh: report in $out/REPORT.md"
exit $rc
