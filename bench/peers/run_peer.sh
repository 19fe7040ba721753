#!/usr/bin/env bash
# Example 3.2 closed loop with deSolve::dede (R and compiled C right-hand sides), timed and
# checked against a high-accuracy reference; optionally esv on the same problem, with the time
# ratio at matched accuracy.
#
#   bench/peers/run_peer.sh [horizon]          (default 200 s; the C peer also runs LONG=1500 s)
#
# Environment (all optional):
#   TOLS="1e-12"        rtol = atol values to run (a list gives the error-vs-time trade-off)
#   METHODS="lsoda adams"  deSolve methods for the C model (lsoda: the default an R user gets;
#                       adams: the fastest deSolve method found for this non-stiff loop)
#   R_METHODS="lsoda"   deSolve methods for the R model
#   REPEATS=11          repeats of each C run (median reported); R_REPEATS=3 for the R model
#   LONG=1500           second horizon for the C model; LONG=0 skips it
#   REF=path            high-accuracy trajectory (CSV with t, theta_hat_1.., or a directory with
#                       one, e.g. `esv simulate` output) covering the longest horizon; default:
#                       reference_ex3_2.py (Simpson + Richardson, ~1e-13), cached
#   ESV_BIN=path        esv binary: also runs esv on the same problem at each step size of
#                       ESV_SPP (steps per dither period), with `esv simulate CAMPAIGN --horizon H
#                       --steps-per-period S --grid GRID --kernel batched --time-kernel 8
#                       --time-repeats ESV_REPEATS` (the trajectory from the SIMD-lane kernel, and
#                       the bare kernels timed per case: batched = 8-lane batch time / 8, and the
#                       scalar path; process start-up, parsing, bounds, output excluded), and for
#                       each peer run prints the time ratio at matched accuracy: esv at the
#                       coarsest step whose error, and that of every finer step, is <= the
#                       peer's (compare.py --esv-runs)
#   ESV_SPP="8 12 16 20 24 32 40 48 64 96 128"   esv's steps per period to try
#   ESV_REPEATS=5       timed kernel calls per esv run (median)
#   CAMPAIGN=campaigns/paper/ex3_2_theorem1.toml   the campaign esv runs (same problem)
#   GRID=1              output spacing (s) of every trajectory
#   GRID_ORIGIN=zero    zero: 0, GRID, ...; dm: D_M + m GRID (esv's step grid). With ESV_BIN
#                       set, every trajectory is written at the times of esv's own CSV instead
#                       (D_M + m GRID: the times every esv step size shares)
#   OUT=results/bench/peers   where CSVs, timings and the summary go
#   TIME=wall           which time the ratio uses: wall (median wall clock) or cpu (median CPU
#                       time of the process: steadier when other jobs share the cores)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
horizon="${1:-200}"
TOLS="${TOLS:-1e-12}"
METHODS="${METHODS:-lsoda adams}"
R_METHODS="${R_METHODS:-lsoda}"
REPEATS="${REPEATS:-11}"
R_REPEATS="${R_REPEATS:-3}"
LONG="${LONG:-1500}"
ESV_REPEATS="${ESV_REPEATS:-5}"
ESV_SPP="${ESV_SPP:-8 12 16 20 24 32 40 48 64 96 128}"
OUT="${OUT:-$root/results/bench/peers}"
CAMPAIGN="${CAMPAIGN:-$root/campaigns/paper/ex3_2_theorem1.toml}"
GRID="${GRID:-1}"
GRID_ORIGIN="${GRID_ORIGIN:-zero}"
PY=/usr/bin/python3

if ! [[ "$horizon" =~ ^[0-9]+([.][0-9]+)?$ ]] || [[ "$horizon" =~ ^0+([.]0+)?$ ]]; then
  echo "run_peer.sh: horizon must be a positive number of seconds, got '$horizon'" >&2
  exit 2
fi
command -v Rscript >/dev/null || { echo "run_peer.sh: Rscript not found (apt-get install r-base-core r-cran-desolve)" >&2; exit 2; }
mkdir -p "$OUT"

make -s -C "$here"
lib="$root/build/peers/ex3_2_model.so"

horizons=("$horizon")
if [[ "$LONG" != 0 && "$LONG" != "$horizon" ]]; then horizons+=("$LONG"); fi
hmax="$(printf '%s\n' "${horizons[@]}" | sort -g | tail -1)"

# With esv, every trajectory is written at the times esv's own CSV holds: `--grid GRID` gives
# rows at D_M + m GRID (its steps are t_k = D_M + k dt, and GRID is a whole number of steps at
# every step size tried), so every esv run, the reference and the peers share their output times
# and nothing is interpolated.
times_args=()
times_file=""
ref_tag="${GRID_ORIGIN}_${GRID}"
esv_sim() {  # dir spp horizon [more args]: esv's batched kernel on the nominal case, rows on the grid
  local dir="$1" spp="$2" h="$3"; shift 3
  rm -rf "$dir"
  "$ESV_BIN" simulate "$CAMPAIGN" --horizon "$h" --steps-per-period "$spp" --grid "$GRID" \
    --kernel batched --out "$dir" "$@" >"$dir.log" 2>&1 || { cat "$dir.log" >&2; return 1; }
}
if [[ -n "${ESV_BIN:-}" ]]; then
  first_spp="${ESV_SPP%% *}"
  esv_sim "$OUT/esv_times" "$first_spp" "$hmax"
  times_file="$OUT/esv_times/trajectory.csv"
  times_args=(times_file="$times_file")
  ref_tag="esv_$(cut -d, -f1 "$times_file" | md5sum | cut -c1-8)"
fi

if [[ -z "${REF:-}" ]]; then
  REF="$OUT/ref_py_${hmax}_${ref_tag}.csv"
  if [[ ! -s "$REF" ]]; then
    echo "== reference: reference_ex3_2.py --horizon $hmax (about 5 s per 100 s of horizon)"
    "$PY" "$here/reference_ex3_2.py" --horizon "$hmax" --grid "$GRID" --grid-origin "$GRID_ORIGIN" \
      ${times_file:+--times-from "$times_file"} --out "$REF.tmp" && mv "$REF.tmp" "$REF"
  fi
fi

stamp="$(date +%Y%m%d_%H%M%S)"
timings="$OUT/timings_${horizon}_${stamp}.csv"
rm -f "$timings"

run_peer() {  # rhs method tol horizon repeats
  local out="$OUT/peer_${1}_${2}_tol${3}_T${4}.csv"
  Rscript "$here/ex3_2.R" rhs="$1" method="$2" rtol="$3" atol="$3" horizon="$4" repeats="$5" \
    grid="$GRID" grid_origin="$GRID_ORIGIN" "${times_args[@]}" lib="$lib" out="$out" \
    summary="$timings"
}

for tol in $TOLS; do
  for m in $METHODS; do
    for h in "${horizons[@]}"; do run_peer c "$m" "$tol" "$h" "$REPEATS"; done
  done
  for m in $R_METHODS; do run_peer r "$m" "$tol" "$horizon" "$R_REPEATS"; done
done

match=()
if [[ -n "${ESV_BIN:-}" ]]; then
  # esv at every step size and horizon: its batched-kernel trajectory (error) and its bare kernel
  # times per case (trajectory.json: kernel_timing); one row each in esv_runs.
  esv_runs="${timings%.csv}_esv.txt"
  : >"$esv_runs"
  for h in "${horizons[@]}"; do
    for spp in $ESV_SPP; do
      dir="$OUT/esv_T${h}_spp${spp}"
      esv_sim "$dir" "$spp" "$h" --time-kernel 8 --time-repeats "$ESV_REPEATS"
      echo "$dir" >>"$esv_runs"
      grep -h "kernel time per case" "$dir.log" | sed "s|^|esv T=$h spp=$spp: |"
    done
  done
  match=(--esv-runs "$esv_runs")
fi

echo "== errors against $REF"
"$PY" "$here/compare.py" --ref "$REF" --timings "$timings" "${match[@]}" --time "${TIME:-wall}" \
  --json "${timings%.csv}.json" | tee "${timings%.csv}.txt"
echo "timings: $timings"
