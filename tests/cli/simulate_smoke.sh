#!/bin/bash
# esv simulate on Example 3.2 (short horizon): trajectory + sidecar written, audit printed,
# bad input (campaign step, --horizon, --steps-per-period, --grid, --time-kernel) exits 2 with a
# one-line message naming the key.
set -euo pipefail
esv="$1"; root="$2"
out=$(mktemp -d); trap 'rm -rf "$out"' EXIT
"$esv" simulate "$root/campaigns/paper/ex3_2_theorem1.toml" --out "$out" --horizon 20 --stride 8 \
  --audit > "$out/log"
grep -q '^status: completed' "$out/log"
grep -Eq '^audit: max \|theta_err\(dt\) - theta_err\(dt/2\)\| = [0-9.]+e-(1[0-9]|[2-9][0-9])' "$out/log"
head -1 "$out/trajectory.csv" | grep -q '^t,theta_hat_1,theta_hat_2,theta_err_1,theta_err_2,vartheta_err_1,vartheta_err_2,y$'
rows=$(($(wc -l < "$out/trajectory.csv") - 1))
[ "$rows" -gt 1000 ] && [ "$rows" -lt 1400 ]   # 20 s / (0.25/128 s) / 8 ≈ 1280
grep -q '"status": "completed"' "$out/trajectory.json"
# A step not below the smallest delay (D + min D_in - rho = 1.49875 s) is refused.
sed 's/^steps_per_period = 64/dt = 1.6/' "$root/campaigns/paper/ex3_2_theorem1.toml" > "$out/bad.toml"
set +e
"$esv" simulate "$out/bad.toml" --out "$out/bad" 2> "$out/err"; rc=$?
set -e
[ "$rc" -eq 2 ]
[ "$(wc -l < "$out/err")" -eq 1 ]
grep -q 'simulation.dt' "$out/err"
"$esv" simulate "$root/campaigns/paper/ex3_2_theorem1.toml" --out "$out" --horizon -1 2>/dev/null && exit 1
# The timing and grid options: out-of-range values exit 2 with one line naming the option.
refuse() {  # refuse KEY REASON ARGS...
  local key="$1" why="$2"; shift 2
  set +e
  "$esv" simulate "$root/campaigns/paper/ex3_2_theorem1.toml" --out "$out/bad" --horizon 5 "$@" \
    > /dev/null 2> "$out/err"; local rc=$?
  set -e
  [ "$rc" -eq 2 ] && [ "$(wc -l < "$out/err")" -eq 1 ] && grep -q -- "$key: .*$why" "$out/err" ||
    { echo "not refused as expected: $* -> rc $rc: $(cat "$out/err")"; exit 1; }
}
refuse --steps-per-period 'must be in' --steps-per-period 0
refuse --grid 'must be > 0 s' --grid -1
refuse --grid 'not a whole number of steps' --grid 0.001
refuse --time-kernel 'must be in' --time-kernel 0
echo ok
