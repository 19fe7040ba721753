#!/usr/bin/env bash
# esv simulate sizes its trajectory for people: without a stride (file or --stride) a 20-D campaign
# writes trajectory.csv under 20 MB, says which stride it chose, and prints the same figures
# (status, the envelope line, final errors, asymptotic amplitudes) as with --stride 1, which writes
# every step; a short run keeps every step by default.
set -euo pipefail
esv="$1"; root="$2"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
# A 20-D Theorem 1 campaign: Example 3.2's channel repeated (H = 2 I, U = I, distinct delays).
/usr/bin/python3 - "$tmp/d20.toml" <<'PY'
import sys
n = 20
v = lambda x: "[" + ", ".join(str(e) for e in x) + "]"
H = "[" + ", ".join(v([2.0 if i == j else 0.0 for j in range(n)]) for i in range(n)) + "]"
open(sys.argv[1], "w").write(f"""version = 1
name = "d20"
description = "20-D, Theorem 1, known H"
[plant]
theta_lo = {v([0.0] * n)}
theta_hi = {v([1.0] * n)}
Q_M = 0.0
H_bar = {H}
kappa = 0.0
output_delay = 1.0
input_delays = {v([0.5 if i % 2 == 0 else 1.0 for i in range(n)])}
mu = 0.005
[algorithm]
dither = "sine"
gains = {v([-0.003] * n)}
amplitudes = {v([0.3] * n)}
epsilon = 0.25
[guarantee]
theorem = "theorem1"
sigma0 = {v([0.5] * n)}
sigma = {v([1.0] * n)}
variant = "proof"
[simulation]
horizon = 10.0
steps_per_period = 64
theta_hat0 = {v([0.5] * n)}
""")
PY
"$esv" simulate "$tmp/d20.toml" --out "$tmp/auto" --kernel scalar > "$tmp/auto.log"
"$esv" simulate "$tmp/d20.toml" --out "$tmp/every" --kernel scalar --stride 1 > "$tmp/every.log"
size_auto=$(stat -c %s "$tmp/auto/trajectory.csv"); size_every=$(stat -c %s "$tmp/every/trajectory.csv")
echo "trajectory.csv: $size_auto bytes by default, $size_every at --stride 1"
[ "$size_every" -gt $((20 * 1024 * 1024)) ] || { echo "the control is too small to test the default"; exit 1; }
[ "$size_auto" -le $((20 * 1024 * 1024)) ] || { echo "the default trajectory is above 20 MB"; exit 1; }
grep -q "^trajectory: .* stride [0-9]* chosen to keep it under 20 MB; --stride 1 for every step" "$tmp/auto.log" ||
  { echo "the chosen stride is not stated: $(grep trajectory: "$tmp/auto.log")"; exit 1; }
grep -q "^trajectory: .* stride 1, scalar kernel" "$tmp/every.log" || { echo "--stride 1 not kept"; exit 1; }
# Every figure but the trajectory line is the same: they are computed from every step.
diff <(grep -v "^trajectory:" "$tmp/auto.log") <(grep -v "^trajectory:" "$tmp/every.log") ||
  { echo "figures differ between the default stride and --stride 1"; exit 1; }
grep -q "^status: completed" "$tmp/auto.log" && grep -q "^envelope: " "$tmp/auto.log" ||
  { echo "no status or envelope line: $(cat "$tmp/auto.log")"; exit 1; }
# A short run: every step by default, and nothing said about a stride.
"$esv" simulate "$root/campaigns/ci/ci_thm1_known_ex32.toml" --out "$tmp/short" --horizon 20 > "$tmp/short.log"
grep -q "^trajectory: .* stride 1, " "$tmp/short.log" || { echo "a short run was decimated"; exit 1; }
echo ok
