#!/usr/bin/env bash
# Monte Carlo throughput of `esv run` (target: Example 3.2, horizon 1,500 s, >= 150 cases/s on
# 2 cores, checks included): campaigns/paper/ex3_2_theorem1.toml as it is (its five ΔD profiles,
# its checks and its dt/2 audit of 5% of the cases), the first N cases at 1 and 2 threads ->
# cases/s and parallel efficiency; then the checks' overhead on the batched kernel from
# esv_bench's BM_Ex32SineBatch* (eight cases, one SIMD batch, same horizon).
#   usage: bench/mc_throughput.sh [N=400] [build dir=build/release]
#   AUDIT=x   override checks.audit_fraction (default: the file's 0.05)
#   SPP=s     override simulation.steps_per_period (default: the file's 64)
# Small N understates the rate: the audited cases and the five kernel classes fill SIMD batches
# only when there are enough cases of each (N >= ~200).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
N=${1:-400}; build=${2:-$root/build/release}
esv="$build/esv"; bench="$build/bench/esv_bench"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
# theta* box = theta_hat0 +- sigma0 = [0,1] x [-1,0] (esv run refuses a sigma0 that misses the box)
src="$root/campaigns/paper/ex3_2_theorem1.toml"
grep -q '^horizon = 1500.0' "$src" || { echo "mc_throughput.sh: $src no longer has horizon 1500 s" >&2; exit 2; }
audit=${AUDIT:-$(sed -n 's/^audit_fraction = \([0-9.e-]*\).*/\1/p' "$src")}
spp=${SPP:-$(sed -n 's/^steps_per_period = \([0-9]*\).*/\1/p' "$src")}
sed -e "s/^cases = .*/cases = $N/" -e "s/^audit_fraction = .*/audit_fraction = $audit/" \
    -e "s/^steps_per_period = .*/steps_per_period = $spp/" "$src" > "$tmp/ex32.toml"

rate() {  # rate THREADS -> prints "wall cases_per_s cpu_seconds"
  /usr/bin/time -f "%U %S" -o "$tmp/cpu$1" \
    "$esv" run "$tmp/ex32.toml" --threads "$1" --out "$tmp/t$1" --force --progress never > /dev/null
  /usr/bin/python3 -c '
import json, sys
s = json.load(open(sys.argv[1]))
w = s["run"]["wall_seconds"]; n = s["statistics"]["cases"]
cpu = sum(map(float, open(sys.argv[2]).read().split()))
print(f"{w:.3f} {n / w:.2f} {cpu:.2f}")' "$tmp/t$1/summary.json" "$tmp/cpu$1"
}
read -r w1 r1 c1 < <(rate 1)
read -r w2 r2 c2 < <(rate 2)
cmp <(sort "$tmp/t1/cases.csv") <(sort "$tmp/t2/cases.csv") > /dev/null || echo "WARNING: rows differ between 1 and 2 threads"
eff=$(/usr/bin/python3 -c "print(f'{$r2 / (2 * $r1) * 100:.1f}')")
echo "Example 3.2 Monte Carlo (campaigns/paper/ex3_2_theorem1.toml), horizon 1500 s, $N cases, steps_per_period $spp, audit_fraction $audit ($(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg))"
kernel=$(/usr/bin/python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["run"].get("kernel", "?"))' "$tmp/t2/summary.json")
echo "  kernel: $kernel ($(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'); ESV_KERNEL=${ESV_KERNEL:-unset})"
echo "  1 thread : $w1 s, $r1 cases/s (CPU $c1 s: $(/usr/bin/python3 -c "print(f'{$N / $c1:.1f}')") cases per CPU-second)"
echo "  2 threads: $w2 s, $r2 cases/s (CPU $c2 s), parallel efficiency $eff %"
echo "  (on a loaded machine wall-clock figures measure the contention; cases per CPU-second do not)"
if [ -x "$bench" ]; then
  "$bench" --benchmark_filter='BM_Ex32SineBatch(Bare|WithChecks)' --benchmark_repetitions=3 \
      --benchmark_report_aggregates_only=true --benchmark_format=json > "$tmp/bm.json" 2> /dev/null
  /usr/bin/python3 - "$tmp/bm.json" <<'PY'
import json, sys
b = {r["run_name"]: r["cpu_time"] for r in json.load(open(sys.argv[1]))["benchmarks"]
     if r.get("aggregate_name") == "median"}
bare, checks = b["BM_Ex32SineBatchBare"], b["BM_Ex32SineBatchWithChecks"]
print(f"  eight cases (8/W SIMD batches) (esv_bench BM_Ex32SineBatch*, median of 3, CPU time): bare kernel {bare:.1f} ms,"
      f" with checks (evaluate_batch) {checks:.1f} ms,"
      f" checks overhead {100 * (checks / bare - 1):.1f} %")
PY
else
  echo "  (no $bench: build target esv_bench for the checks' overhead)"
fi
