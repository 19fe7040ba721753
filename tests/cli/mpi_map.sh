#!/usr/bin/env bash
# mpirun -np 2 esv map: map.csv byte for byte and map.json's reproducible part equal a
# single-process map's; a rank killed halfway (SIGKILL from outside) is completed by --resume with
# another rank count (3), again equal; an existing map without --resume/--force is refused on
# every rank. Skipped (exit 0) only when esv was built without MPI (ESV_WITH_MPI=OFF).
set -euo pipefail
esv="$1"; root="$2"
. "$root/tests/lib/hold.sh"
if grep -q "MPI: not built" <<<"$("$esv" run --help)"; then
  echo "SKIP: esv was built without MPI (ESV_WITH_MPI=OFF); nothing to test"; exit 0
fi
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMPI_MCA_btl_vader_single_copy_mechanism=none  # containers may forbid cross-process reads
mpi() { timeout 300 mpirun --oversubscribe "$@"; }
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

sed -e 's/^horizon = .*/horizon = 2000.0/' -e 's/^steps_per_period = .*/steps_per_period = 32/' \
    "$root/campaigns/paper/ex3_1_corollary2.toml" > "$tmp/c.toml"
args=(map "$tmp/c.toml" --x algorithm.epsilon=0.2:3:12 --cases 6 --progress never)
"$esv" "${args[@]}" --out "$tmp/one" --threads 1 > /dev/null

same_map() {  # same_map DIR: equal to the single-process map
  cmp "$tmp/one/map.csv" "$1/map.csv" || { echo "map.csv of $1 differs"; exit 1; }
  /usr/bin/python3 - "$tmp/one/map.json" "$1/map.json" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
assert b["run"].get("ranks", 1) > 1, b["run"]
a.pop("run"); b.pop("run")
assert a == b, "map.json differs from the single-process map"
PY
}

mpi -np 2 "$esv" "${args[@]}" --out "$tmp/two" --threads 1 > "$tmp/two.log"
grep -q "empirically convergent" "$tmp/two.log"
[ -f "$tmp/two/rank-0/map.csv" ] && [ -f "$tmp/two/rank-1/map.csv" ] || { echo "no parts"; exit 1; }
same_map "$tmp/two"

set +e; mpi -np 2 "$esv" "${args[@]}" --out "$tmp/two" > "$tmp/out" 2> "$tmp/err"; rc=$?; set -e
[ "$rc" -eq 2 ] || { echo "existing map: expected exit 2, got $rc"; cat "$tmp/err"; exit 1; }
grep -q "use --resume" "$tmp/err" || { echo "no refusal line"; cat "$tmp/err"; exit 1; }

# Both ranks are held after their first row (ESV_TEST_HOLD); rank 1 is killed there; the root
# merges nothing, then --resume on 3 ranks.
rows() { [ -f "$1" ] && echo $(( $(wc -l < "$1") - 2 )) || echo 0; }
ESV_TEST_HOLD=rows:1 mpi -np 2 -x ESV_TEST_HOLD "$esv" "${args[@]}" --out "$tmp/kill" --threads 1 > "$tmp/kill.log" 2>&1 &
launcher=$!
victim=""
for k in 1 2; do
  p=$(await_hold "$tmp/kill.log" "$k")
  [ "$(tr '\0' '\n' < /proc/$p/environ 2>/dev/null | grep -c '^OMPI_COMM_WORLD_RANK=1$')" -eq 1 ] && victim=$p
done
[ -n "$victim" ] || { echo "rank 1 not found among the held ranks"; exit 1; }
held=$(rows "$tmp/kill/rank-1/map.csv")
kill -KILL "$victim"
set +e; wait "$launcher"; set -e
[ "$held" -ge 1 ] && [ "$(rows "$tmp/kill/rank-1/map.csv")" -eq "$held" ] && [ "$held" -lt 6 ] ||
  { echo "rank 1 held at $held rows, $(rows "$tmp/kill/rank-1/map.csv") after the kill"; exit 1; }
mpi -np 3 "$esv" "${args[@]}" --out "$tmp/kill" --threads 1 --resume > /dev/null
same_map "$tmp/kill"
echo ok
