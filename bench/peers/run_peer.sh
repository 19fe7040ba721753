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
#   ESV_BIN=path        esv binary: also runs `esv simulate CAMPAIGN --horizon H --stride S --out
#                       DIR` (ESV_REPEATS=5 repeats, median; S = GRID / esv's dt, read from a
#                       short first run's trajectory.json), adds it as group "esv" and prints
#                       the peer/esv time ratio at matched accuracy
#   CAMPAIGN=campaigns/paper/ex3_2_theorem1.toml   the campaign esv runs (same problem)
#   GRID=1              output spacing (s) of every trajectory
#   GRID_ORIGIN=zero    zero: 0, GRID, ...; dm: D_M + m GRID (esv's step grid). With ESV_BIN
#                       set, every trajectory is written at the times of esv's own CSV instead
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

# With esv, every trajectory is written at the times esv's own CSV holds (its steps are
# t_k = D_M + k dt, decimated by --stride from its first step), so nothing is interpolated.
times_args=()
times_file=""
ref_tag="${GRID_ORIGIN}_${GRID}"
if [[ -n "${ESV_BIN:-}" ]]; then
  probe="$OUT/esv_probe"
  rm -rf "$probe"
  "$ESV_BIN" simulate "$CAMPAIGN" --horizon 1 --stride 1 --out "$probe" >/dev/null
  stride=$("$PY" -c "
import json, sys
dt = json.load(open('$probe/trajectory.json'))['dt']
s = round($GRID / dt)
if s < 1 or abs(s * dt - $GRID) > 1e-9 * $GRID:
    sys.exit(f'run_peer.sh: GRID=$GRID is not a whole number of esv steps (dt = {dt})')
print(s)")
  "$ESV_BIN" simulate "$CAMPAIGN" --horizon "$hmax" --stride "$stride" --out "$OUT/esv_times" >/dev/null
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
  for h in "${horizons[@]}"; do
    dir="$OUT/esv_T${h}"
    read -r med cpu < <("$PY" - "$ESV_REPEATS" "$dir" "$ESV_BIN" simulate "$CAMPAIGN" \
      --horizon "$h" --stride "$stride" --out "$dir" <<'PYEOF'
import resource, shutil, statistics, subprocess, sys, time
n, out_dir, cmd = int(sys.argv[1]), sys.argv[2], sys.argv[3:]
walls, cpus = [], []
for _ in range(n):
    shutil.rmtree(out_dir, ignore_errors=True)
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    walls.append(time.perf_counter() - t0)
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpus.append(r1.ru_utime - r0.ru_utime + r1.ru_stime - r0.ru_stime)
print(statistics.median(walls), statistics.median(cpus))
PYEOF
)
    csv=$("$PY" -c "import sys; sys.path.insert(0, '$here'); import compare; print(compare.find_reference_csv('$dir'))")
    echo "esv simulate horizon=$h stride=$stride repeats=$ESV_REPEATS wall_s_median=$med cpu_s_median=$cpu (whole CLI process, CSV writing included)"
    echo "esv,esv,simulate,,,${h},${ESV_REPEATS},${med},,${cpu},,,${csv}" >>"$timings"
  done
  match=(--match esv)
fi

echo "== errors against $REF"
"$PY" "$here/compare.py" --ref "$REF" --timings "$timings" "${match[@]}" --time "${TIME:-wall}" \
  --json "${timings%.csv}.json" | tee "${timings%.csv}.txt"
echo "timings: $timings"
