#!/usr/bin/env bash
# Checks of the peer harness (about 15 s): both peers match the independent reference, and the
# comparison catches a wrong trajectory and refuses grids that do not line up.
#   bench/peers/selftest.sh      exit 0 when every check passes
set -uo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
PY=/usr/bin/python3
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
fails=0
check() {  # name, condition command...
  local name="$1"; shift
  if "$@"; then echo "ok   $name"; else echo "FAIL $name"; fails=$((fails + 1)); fi
}
max_err() {  # ref csv -> max_err of csv against ref (compare.py --json)
  "$PY" "$here/compare.py" --ref "$1" --json "$tmp/e.json" "$2" >/dev/null &&
    "$PY" -c "import json; print(next(iter(json.load(open('$tmp/e.json'))['results'].values()))['max_err'])"
}
below() { "$PY" -c "import sys; sys.exit(0 if float('$1') < float('$2') else 1)"; }
between() { "$PY" -c "import sys; sys.exit(0 if float('$2') <= float('$1') <= float('$3') else 1)"; }

make -s -C "$here" || exit 1
lib="$root/build/peers/ex3_2_model.so"
"$PY" "$here/reference_ex3_2.py" --horizon 30 --out "$tmp/ref.csv" >/dev/null || exit 1
Rscript "$here/ex3_2.R" rhs=c rtol=1e-13 atol=1e-13 horizon=30 lib="$lib" out="$tmp/c.csv" >/dev/null || exit 1
Rscript "$here/ex3_2.R" rhs=r rtol=1e-12 atol=1e-12 horizon=30 out="$tmp/r.csv" >/dev/null || exit 1
Rscript "$here/ex3_2.R" rhs=c rtol=1e-6 atol=1e-6 horizon=30 lib="$lib" out="$tmp/c6.csv" >/dev/null || exit 1

e_c=$(max_err "$tmp/ref.csv" "$tmp/c.csv")
check "C peer (tol 1e-13) within 1e-10 of the reference: $e_c" below "$e_c" 1e-10
e_r=$(max_err "$tmp/ref.csv" "$tmp/r.csv")
check "R peer (tol 1e-12) within 1e-9 of the reference: $e_r" below "$e_r" 1e-9
e_6=$(max_err "$tmp/ref.csv" "$tmp/c6.csv")
check "loose tolerance (1e-6) is seen as worse than 1e-8: $e_6" below 1e-8 "$e_6"

# A trajectory wrong by 1e-6 in one component at one time must show exactly that error.
awk -F, 'NR > 1 && $1 == 10 {$3 = sprintf("%.17g", $3 + 1e-6)} {print}' OFS=, "$tmp/ref.csv" >"$tmp/bad.csv"
e_bad=$(max_err "$tmp/ref.csv" "$tmp/bad.csv")
check "a 1e-6 perturbation at t=10 is reported as ~1e-6: $e_bad" between "$e_bad" 0.99e-6 1.01e-6

# Grids that do not line up (0.7 s vs 1 s) are refused, not interpolated.
Rscript "$here/ex3_2.R" rhs=c horizon=30 grid=0.7 lib="$lib" out="$tmp/g.csv" >/dev/null || exit 1
"$PY" "$here/compare.py" --ref "$tmp/ref.csv" "$tmp/g.csv" >/dev/null 2>&1
check "mismatched output grids are refused (exit 2)" test $? -eq 2

# A finer peer grid (0.5 s) holds the reference's 1 s grid: accepted, compared on 1 s.
Rscript "$here/ex3_2.R" rhs=c rtol=1e-13 atol=1e-13 horizon=30 grid=0.5 lib="$lib" out="$tmp/f.csv" >/dev/null || exit 1
e_f=$(max_err "$tmp/ref.csv" "$tmp/f.csv")
check "a finer peer grid is compared on the common times: $e_f" below "$e_f" 1e-10

# esv's output times (D_M + m dt-grid, any phase): reference and peer both written at a CSV's t.
awk -F, 'NR == 1 {print "t"} NR > 1 {printf "%.17g\n", 0.000273437500000 + (NR - 2)}' "$tmp/ref.csv" >"$tmp/times.csv"
"$PY" "$here/reference_ex3_2.py" --horizon 30 --times-from "$tmp/times.csv" --out "$tmp/ref_t.csv" >/dev/null || exit 1
Rscript "$here/ex3_2.R" rhs=c rtol=1e-13 atol=1e-13 horizon=30 times_file="$tmp/times.csv" lib="$lib" out="$tmp/c_t.csv" >/dev/null || exit 1
e_t=$(max_err "$tmp/ref_t.csv" "$tmp/c_t.csv")
check "peer and reference at another CSV's times agree: $e_t" below "$e_t" 1e-10
n_t=$("$PY" -c "import json; print(next(iter(json.load(open('$tmp/e.json'))['results'].values()))['common_times'])")
check "... at all 30 of those times: $n_t" test "$n_t" -eq 30

echo "$fails failure(s)"
exit $((fails > 0))
