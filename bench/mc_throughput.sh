#!/usr/bin/env bash
# Monte Carlo throughput of `esv run` (issue 4, "Performance"): Example 3.2, horizon 1,500 s,
# N cases at 1 and 2 threads -> cases/s and parallel efficiency; then the checks' overhead over
# bare simulation from esv_bench's BM_Ex32Case* (one case, same horizon).
#   usage: bench/mc_throughput.sh [N=60] [build dir=build/release]
# The audit (checks.audit_fraction, rerun at dt/2) is off here, as in BM_Ex32CaseWithChecks: it is
# a chosen extra cost (about 3 x fraction), reported on its own line.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
N=${1:-60}; build=${2:-$root/build/release}
esv="$build/esv"; bench="$build/bench/esv_bench"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
# theta* box = theta_hat0 +- sigma0 = [0,1] x [-1,0] (esv run refuses a sigma0 that misses the box)
sed -e 's/^theta_lo = .*/theta_lo = [0.0, -1.0]/' -e 's/^theta_hi = .*/theta_hi = [1.0, 0.0]/' \
    -e 's/^horizon = .*/horizon = 1500.0/' -e '/^\[sampling\]/,$d' \
    "$root/campaigns/paper/ex3_2_theorem1.toml" > "$tmp/ex32.toml"
printf '\n[sampling]\ncases = %d\nseed = 1\nprofiles = ["sine", "switching", "square", "constant", "none"]\n' "$N" >> "$tmp/ex32.toml"
audit=${AUDIT:-0.0}
printf '\n[checks]\naudit_fraction = %s\n' "$audit" >> "$tmp/ex32.toml"

rate() {  # rate THREADS -> prints "wall cases_per_s"
  "$esv" run "$tmp/ex32.toml" --threads "$1" --out "$tmp/t$1" --force --progress never > /dev/null
  /usr/bin/python3 -c '
import json, sys
s = json.load(open(sys.argv[1]))
w = s["run"]["wall_seconds"]; n = s["statistics"]["cases"]
print(f"{w:.3f} {n / w:.2f}")' "$tmp/t$1/summary.json"
}
read -r w1 r1 < <(rate 1)
read -r w2 r2 < <(rate 2)
cmp <(sort "$tmp/t1/cases.csv") <(sort "$tmp/t2/cases.csv") > /dev/null || echo "WARNING: rows differ between 1 and 2 threads"
eff=$(/usr/bin/python3 -c "print(f'{$r2 / (2 * $r1) * 100:.1f}')")
echo "Example 3.2 Monte Carlo, horizon 1500 s, $N cases, audit_fraction $audit ($(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg))"
echo "  1 thread : $w1 s, $r1 cases/s"
echo "  2 threads: $w2 s, $r2 cases/s, parallel efficiency $eff %"
if [ -x "$bench" ]; then
  "$bench" --benchmark_filter='BM_Ex32Case' --benchmark_repetitions=3 \
      --benchmark_report_aggregates_only=true --benchmark_format=json > "$tmp/bm.json" 2> /dev/null
  /usr/bin/python3 - "$tmp/bm.json" <<'PY'
import json, sys
b = {r["run_name"]: r["real_time"] for r in json.load(open(sys.argv[1]))["benchmarks"]
     if r.get("aggregate_name") == "median"}
bare, checks = b["BM_Ex32CaseBareSimulation"], b["BM_Ex32CaseWithChecks"]
print(f"  one case (esv_bench, median of 3): bare simulation {bare:.1f} ms, with checks {checks:.1f} ms,"
      f" checks overhead {100 * (checks / bare - 1):.1f} %")
PY
else
  echo "  (no $bench: build target esv_bench for the checks' overhead)"
fi
