#!/usr/bin/env bash
# Parallel efficiency of `mpirun -np 2 esv run` against `mpirun -np 1 esv run` on the same
# campaign: Example 3.2 (Theorem 1), horizon 1500 s, CASES cases (default 200), one thread per rank.
# Few cases say little: the lanes kernel runs up to 8 cases of one ΔD class per batch, so with 12
# cases the two ranks each run half-empty batches that cost what the one rank's fuller batches
# cost (measured: 78% CPU-based at 12 cases, ~96% at 96); and a fixed start-up per rank.
#   E = T(1 rank) / (2 · T(2 ranks)),  target >= 0.85.
# T is the median over REPEATS runs (default 3, 1 and 2 ranks alternating so that a burst of load
# from other processes hits both). Two figures: "engine" = wall_seconds that rank 0 writes in
# summary.json (MPI start-up excluded: what a long campaign sees), "launch" = the whole mpirun
# command (start-up included: a lower bound that vanishes as the campaign grows).
# A third, "cpu": T = the CPU time (user + sys) of the busiest rank process, whole process from
# MPI start to exit. On a machine shared with other work the wall figures measure the scheduler
# (Linux autogroups give a session one share however many ranks it runs: a rank count cannot win
# CPU from other sessions); the cpu figure is the wall figure of 2 dedicated cores as long as the
# ranks are compute-bound (they are: one collective per phase, and waiting ranks sleep).
# The merged statistics of the two runs are compared too (they must be identical).
# Usage: bench/mpi_efficiency.sh [path/to/esv]; env CASES, REPEATS, JSON_OUT (write figures there),
# ISOLATE=1 (see timed.sh below).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
esv=$(realpath "${1:-$root/build/release/esv}")
cases=${CASES:-200}; repeats=${REPEATS:-3}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMPI_MCA_btl_vader_single_copy_mechanism=none
"$esv" run --help | grep -q "MPI: enabled" || { echo "esv was built without MPI"; exit 2; }
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
sed -e 's/^theta_lo = .*/theta_lo = [0.0, -1.0]/' -e 's/^theta_hi = .*/theta_hi = [1.0, 0.0]/' \
    -e 's/^horizon = .*/horizon = 1500.0/' -e '/^\[sampling\]/,$d' "$root/campaigns/paper/ex3_2_theorem1.toml" > "$tmp/camp.toml"
printf '\n[sampling]\ncases = %d\nprofiles = ["sine", "switching"]\n' "$cases" >> "$tmp/camp.toml"

cat > "$tmp/timed.sh" <<'SH'
#!/usr/bin/env bash
# timed.sh PREFIX CMD...: CPU seconds (user + sys) of this rank's process into PREFIX.cpu.<rank>
# ISOLATE=1: each rank in its own session (own autogroup), as if each had its own share of the
# machine; the wall figures then approach the dedicated-core figure.
[ "${ISOLATE:-0}" = 1 ] && iso=(setsid -w) || iso=()
exec "${iso[@]}" /usr/bin/time -f "%U %S" -o "$1.cpu.${OMPI_COMM_WORLD_RANK:-0}" "${@:2}"
SH
chmod +x "$tmp/timed.sh"
run() {  # run NP REPEAT -> "engine_seconds launch_seconds"
  local out="$tmp/np$1_$2" t0 t1
  t0=$(date +%s.%N)
  mpirun --oversubscribe -np "$1" "$tmp/timed.sh" "$out" "$esv" run "$tmp/camp.toml" --out "$out" --threads 1 \
    --progress never > "$out.log" 2>&1 || { cat "$out.log"; exit 1; }
  t1=$(date +%s.%N)
  /usr/bin/python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["run"]["wall_seconds"], float(sys.argv[3]) - float(sys.argv[2]))' \
    "$out/summary.json" "$t0" "$t1"
}
echo "esv: $esv; $cases cases, horizon 1500 s, $repeats repeats, isolate=${ISOLATE:-0}; load before: $(cut -d' ' -f1-3 /proc/loadavg)"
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
import json, os, statistics, sys
tmp, repeats, out, cases = sys.argv[1], int(sys.argv[2]), sys.argv[3], int(sys.argv[4])
rows = [l.split() for l in open(f"{tmp}/times")]
med = lambda np, col: statistics.median(float(r[col]) for r in rows if r[0] == str(np))
for r in range(1, repeats + 1):
    a, b = (json.load(open(f"{tmp}/np{np}_{r}/summary.json")) for np in (1, 2))
    assert a["complete"] and b["complete"] and a["statistics"] == b["statistics"], "results differ"
import glob
def rank_cpus(np, r):
    return [sum(map(float, open(f).read().split())) for f in sorted(glob.glob(f"{tmp}/np{np}_{r}.cpu.*"))]
def cpu(np, r):  # busiest rank's CPU seconds
    return max(rank_cpus(np, r))
fig = {}
for name, col in (("engine", 1), ("launch", 2), ("cpu", None)):
    if col is None:
        t1 = statistics.median(cpu(1, r) for r in range(1, repeats + 1))
        t2 = statistics.median(cpu(2, r) for r in range(1, repeats + 1))
    else:
        t1, t2 = med(1, col), med(2, col)
    fig[name] = {"t1_seconds": t1, "t2_seconds": t2, "efficiency": t1 / (2 * t2)}
    print(f"{name:6s}: T1 = {t1:.2f} s, T2 = {t2:.2f} s, efficiency E = T1/(2 T2) = {t1 / (2 * t2):.1%}")
print("statistics of the 1-rank and 2-rank runs: identical")
# Balance of the 2-rank runs: each rank's CPU seconds, and busiest / mean (1 = perfect).
per_rank = [rank_cpus(2, r) for r in range(1, repeats + 1)]
imbalance = statistics.median(max(c) / statistics.mean(c) for c in per_rank)
print(f"2-rank CPU seconds per rank: {per_rank}; busiest / mean = {imbalance:.3f} (median)")
fig["cpu_per_rank_seconds"] = per_rank
fig["imbalance"] = imbalance
# Where the 2-rank runs' wall time goes, from rank 0's summary.json (esv with phase timing):
# per rank the median over repeats of prepare (start to plan), compute (its blocks) and idle
# (waiting for the slowest rank), and the blocks and cases it ran.
runs = [json.load(open(f"{tmp}/np2_{r}/summary.json"))["run"] for r in range(1, repeats + 1)]
if all("phases" in x for x in runs):
    ph = []
    for k in range(len(runs[0]["phases"])):
        m = lambda key: statistics.median(x["phases"][k][key] for x in runs)
        ph.append({key: m(key) for key in ("prepare_seconds", "compute_seconds", "idle_seconds",
                                           "blocks", "cases")})
        print(f"rank {k}: prepare {ph[-1]['prepare_seconds']:.3f} s, compute "
              f"{ph[-1]['compute_seconds']:.2f} s, idle {ph[-1]['idle_seconds']:.3f} s, "
              f"{ph[-1]['blocks']:g} blocks, {ph[-1]['cases']:g} cases (medians)")
    fig["phases_2_ranks"] = ph
if out:
    json.dump({"cases": cases, "repeats": repeats, "isolate": os.environ.get("ISOLATE", "0") == "1", **fig}, open(out, "w"), indent=2)
PY
