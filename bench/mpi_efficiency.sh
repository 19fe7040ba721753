#!/usr/bin/env bash
# Parallel efficiency of `mpirun -np 2 esv run` against `mpirun -np 1 esv run` on the same
# campaign: Example 3.2 (Theorem 1), horizon 1500 s, CASES cases (default 40), one thread per rank.
#   E = T(1 rank) / (2 · T(2 ranks)),  target >= 0.85 (issue 5).
# T is the median over REPEATS runs (default 3, 1 and 2 ranks alternating so that a burst of load
# from other processes hits both). Two figures: "engine" = wall_seconds that rank 0 writes in
# summary.json (MPI start-up excluded: what a long campaign sees), "launch" = the whole mpirun
# command (start-up included: a lower bound that vanishes as the campaign grows).
# The merged statistics of the two runs are compared too (they must be identical).
# Usage: bench/mpi_efficiency.sh [path/to/esv]; env CASES, REPEATS, JSON_OUT (write figures there).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
esv=$(realpath "${1:-$root/build/release/esv}")
cases=${CASES:-40}; repeats=${REPEATS:-3}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMPI_MCA_btl_vader_single_copy_mechanism=none
"$esv" run --help | grep -q "MPI: enabled" || { echo "esv was built without MPI"; exit 2; }
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
sed -e 's/^theta_lo = .*/theta_lo = [0.0, -1.0]/' -e 's/^theta_hi = .*/theta_hi = [1.0, 0.0]/' \
    -e 's/^horizon = .*/horizon = 1500.0/' "$root/campaigns/paper/ex3_2_theorem1.toml" > "$tmp/camp.toml"
printf '\n[sampling]\ncases = %d\nprofiles = ["sine", "switching"]\n' "$cases" >> "$tmp/camp.toml"

run() {  # run NP REPEAT -> "engine_seconds launch_seconds"
  local out="$tmp/np$1_$2" t0 t1
  t0=$(date +%s.%N)
  mpirun --oversubscribe -np "$1" "$esv" run "$tmp/camp.toml" --out "$out" --threads 1 \
    --progress never > "$out.log" 2>&1 || { cat "$out.log"; exit 1; }
  t1=$(date +%s.%N)
  /usr/bin/python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["run"]["wall_seconds"], float(sys.argv[3]) - float(sys.argv[2]))' \
    "$out/summary.json" "$t0" "$t1"
}
echo "esv: $esv; $cases cases, horizon 1500 s, $repeats repeats; load before: $(cut -d' ' -f1-3 /proc/loadavg)"
: > "$tmp/times"
for r in $(seq 1 "$repeats"); do
  for np in 1 2; do
    read -r engine launch < <(run "$np" "$r")
    echo "np=$np repeat=$r engine=${engine}s launch=${launch}s"
    echo "$np $engine $launch" >> "$tmp/times"
  done
done
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
/usr/bin/python3 - "$tmp" "$repeats" "${JSON_OUT:-}" "$cases" <<'PY'
import json, statistics, sys
tmp, repeats, out, cases = sys.argv[1], int(sys.argv[2]), sys.argv[3], int(sys.argv[4])
rows = [l.split() for l in open(f"{tmp}/times")]
med = lambda np, col: statistics.median(float(r[col]) for r in rows if r[0] == str(np))
for r in range(1, repeats + 1):
    a, b = (json.load(open(f"{tmp}/np{np}_{r}/summary.json")) for np in (1, 2))
    assert a["complete"] and b["complete"] and a["statistics"] == b["statistics"], "results differ"
fig = {}
for name, col in (("engine", 1), ("launch", 2)):
    t1, t2 = med(1, col), med(2, col)
    fig[name] = {"t1_seconds": t1, "t2_seconds": t2, "efficiency": t1 / (2 * t2)}
    print(f"{name:6s}: T1 = {t1:.2f} s, T2 = {t2:.2f} s, efficiency E = T1/(2 T2) = {t1 / (2 * t2):.1%}")
print("statistics of the 1-rank and 2-rank runs: identical")
if out:
    json.dump({"cases": cases, "repeats": repeats, **fig}, open(out, "w"), indent=2)
PY
