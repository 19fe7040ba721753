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
#   ESV_BIN=path        esv binary: also runs `esv simulate` on campaigns/paper/ex3_2_theorem1.toml
#                       with the horizon replaced (ESV_REPEATS=5 repeats, median), adds it as
#                       group "esv" and prints the peer/esv time ratio at matched accuracy
#   OUT=results/bench/peers   where CSVs, timings and the summary go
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

if [[ -z "${REF:-}" ]]; then
  REF="$OUT/ref_py_${hmax}.csv"
  if [[ ! -s "$REF" ]]; then
    echo "== reference: reference_ex3_2.py --horizon $hmax (about 5 s per 100 s of horizon)"
    "$PY" "$here/reference_ex3_2.py" --horizon "$hmax" --out "$REF.tmp" && mv "$REF.tmp" "$REF"
  fi
fi

stamp="$(date +%Y%m%d_%H%M%S)"
timings="$OUT/timings_${horizon}_${stamp}.csv"
rm -f "$timings"

run_peer() {  # rhs method tol horizon repeats
  local out="$OUT/peer_${1}_${2}_tol${3}_T${4}.csv"
  Rscript "$here/ex3_2.R" rhs="$1" method="$2" rtol="$3" atol="$3" horizon="$4" repeats="$5" \
    lib="$lib" out="$out" summary="$timings"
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
    toml="$OUT/ex3_2_T${h}.toml"
    sed -E "s/^horizon *=.*/horizon = ${h}/" "$root/campaigns/paper/ex3_2_theorem1.toml" >"$toml"
    walls=()
    for ((r = 0; r < ESV_REPEATS; r++)); do
      rm -rf "$dir"
      t0=$(date +%s.%N)
      "$ESV_BIN" simulate "$toml" --out "$dir" >/dev/null
      t1=$(date +%s.%N)
      walls+=("$("$PY" -c "print($t1 - $t0)")")
    done
    med=$(printf '%s\n' "${walls[@]}" | sort -g | awk '{a[NR]=$1} END{print a[int((NR+1)/2)]}')
    csv=$("$PY" -c "import sys; sys.path.insert(0, '$here'); import compare; print(compare.find_reference_csv('$dir'))")
    echo "esv simulate horizon=$h repeats=$ESV_REPEATS wall_s_median=$med (whole CLI process, CSV writing included)"
    echo "esv,esv,simulate,,,${h},${ESV_REPEATS},${med},,,,${csv}" >>"$timings"
  done
  match=(--match esv)
fi

echo "== errors against $REF"
"$PY" "$here/compare.py" --ref "$REF" --timings "$timings" "${match[@]}" \
  --json "${timings%.csv}.json" | tee "${timings%.csv}.txt"
echo "timings: $timings"
