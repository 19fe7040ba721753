#!/usr/bin/env bash
# Wall time of `esv falsify` per kernel (target: campaigns/paper/ex3_2_theorem1.toml, --budget
# 2000 --objective asymptotic --threads 2: the random sample, the paper's cases and the bilevel
# search with the computed worst ΔD (--inner kernel, the default): <= 15 s on the avx512
# lanes and <= 30 s on the avx2 lanes of a 2-core AVX-512 machine), with the CPU seconds (user +
# system: what a loaded machine does not inflate) and the best values found (search, random),
# which differ between kernels by the lanes' rounding only.
#   usage: bench/falsify_throughput.sh [FILE] [BUDGET=2000] [OBJECTIVE=asymptotic] [THREADS=2]
#          [build dir=build/release]
#   KERNELS="avx512 avx2 scalar"  the --kernel values to time (the default; those this CPU does
#                                 not run are skipped; scalar takes over ten times the lanes')
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
file=${1:-$root/campaigns/paper/ex3_2_theorem1.toml}
budget=${2:-2000}; objective=${3:-asymptotic}; threads=${4:-2}; build=${5:-$root/build/release}
esv="$build/esv"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
kernels=${KERNELS:-avx512 avx2 scalar}
echo "esv falsify $(basename "$file") --budget $budget --objective $objective --threads $threads"
echo "  CPU: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(nproc) cores; auto picks: $("$esv" kernels | sed -n 's/^\([a-z0-9]*\) .*(auto).*/\1/p')"
for k in $kernels; do
  if ! "$esv" kernels | grep -q "^$k .* yes" && [ "$k" != scalar ]; then
    echo "  $k: not run by this CPU"; continue
  fi
  start=$(cut -d' ' -f1 /proc/loadavg)
  /usr/bin/time -f "%e %U %S" -o "$tmp/time" "$esv" falsify "$file" --budget "$budget" \
    --objective "$objective" --threads "$threads" --kernel "$k" --out "$tmp/$k" --force \
    > "$tmp/out" 2>&1 || { echo "  $k: failed: $(tail -1 "$tmp/out")"; continue; }
  read -r wall user sys < "$tmp/time"
  /usr/bin/python3 - "$tmp/$k/falsify.json" "$k" "$wall" "$user" "$sys" "$start" \
      "$(cut -d' ' -f1 /proc/loadavg)" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
k, wall, user, sys_, l0, l1 = sys.argv[2:]
cpu = float(user) + float(sys_)
print(f"  {k:<7} {float(wall):7.1f} s wall, {cpu:7.1f} CPU-s ({j['simulations']} simulations,"
      f" kernel {j.get('kernel', '?')}, load {l0} -> {l1})")
for o in j["objectives"]:
    s, r = (float("nan") if v is None else v
            for v in (o["search"].get("best_value"), o["random"].get("best_value")))
    c = (o.get("computed") or {}).get("best_value")
    print(f"          {o['objective']:<10} best: search {s:.10g}, random {r:.10g}"
          + (f", computed worst ΔD {c:.10g}" if c is not None else ""))
PY
done
