#!/usr/bin/env bash
# mpirun -np 2 esv run on a tiny campaign: the merged summary's statistics and rows equal a
# single-process run's; a rank killed halfway (a real SIGKILL) and a part cut short (a lost node,
# simulated) are completed by --resume, also with another rank count; errors end every rank.
# Skipped (exit 0) only when esv was built without MPI (ESV_WITH_MPI=OFF).
set -euo pipefail
esv="$1"; root="$2"
. "$root/tests/lib/hold.sh"
help=$("$esv" run --help)
if grep -q "MPI: not built" <<<"$help"; then
  echo "SKIP: esv was built without MPI (ESV_WITH_MPI=OFF); nothing to test"; exit 0
fi
grep -q "MPI: enabled" <<<"$help" || { echo "FAIL: no MPI marker in esv run --help"; exit 1; }
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMPI_MCA_btl_vader_single_copy_mechanism=none  # containers may forbid cross-process reads
mpi() { timeout 300 mpirun --oversubscribe "$@"; }
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
cd "$tmp"

# Example 3.2 with a θ* box that σ̄0 covers from θ̂0 = (0.5, -0.5); 8 cases, horizon 1000 s: esv
# run refuses one below the tail start T_1 = 428 s of Remark 2. The kill and the second writer
# below land while the ranks are held after a row (ESV_TEST_HOLD), whatever the speed.
sed -e 's/^theta_lo = .*/theta_lo = [0.0, -1.0]/' -e 's/^theta_hi = .*/theta_hi = [1.0, 0.0]/' \
    -e 's/^horizon = .*/horizon = 1000.0/' -e '/^\[sampling\]/,$d' \
    "$root/campaigns/paper/ex3_2_theorem1.toml" > camp.toml
printf '\n[sampling]\ncases = 8\nprofiles = ["sine", "switching"]\n' >> camp.toml

same_results() {  # same_results DIR_A DIR_B [ROWS]: equal statistics, equal rows (8), both complete
  /usr/bin/python3 - "$1" "$2" "${3:-8}" <<'PY'
import json, sys
a, b, rows = sys.argv[1], sys.argv[2], int(sys.argv[3])
sa, sb = (json.load(open(f"{d}/summary.json")) for d in (a, b))
assert sa["complete"] and sb["complete"], (sa["complete"], sb["complete"])
assert sa["statistics"] == sb["statistics"], "statistics differ"
ra, rb = (sorted(open(f"{d}/cases.csv").read().splitlines()[2:]) for d in (a, b))
assert len(ra) == rows and ra == rb, (len(ra), len(rb))
PY
}
evaluated_now() { /usr/bin/python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["run"]["evaluated_now"])' "$1/summary.json"; }
data_rows() { [ -f "$1" ] && echo $(( $(wc -l < "$1") - 2 )) || echo 0; }  # identity + header
held_ranks() {  # held_ranks LOG: the pids of both ranks once both are held (rank 0's first)
  local a b
  a=$(await_hold "$1" 1); b=$(await_hold "$1" 2)
  if tr '\0' '\n' < /proc/$a/environ 2>/dev/null | grep -q '^OMPI_COMM_WORLD_RANK=1$'; then echo "$b $a"; else echo "$a $b"; fi
}

"$esv" run camp.toml --out single --kernel scalar --threads 1 --progress never > single.log

# 1. Two ranks = one process.
mpi -np 2 "$esv" run camp.toml --out dist --kernel scalar --progress never > dist.log
cat dist.log
[ "$(grep -c "^ex3_2_theorem1: cases \[0, 8)" dist.log)" = 1 ] || { echo "FAIL: rank 0 must report once"; exit 1; }
[ "$(data_rows dist/rank-0/cases.csv)" = 4 ] && [ "$(data_rows dist/rank-1/cases.csv)" = 4 ]
same_results single dist

# 2. A rank killed with SIGKILL halfway through its share: mpirun ends the job, no merge; what the
#    ranks flushed stays, and --resume runs only the rest.
ESV_TEST_HOLD=rows:1 mpi -np 2 -x ESV_TEST_HOLD "$esv" run camp.toml --out killed --kernel scalar --progress never > killed.log 2>&1 &
launcher=$!
read -r _ victim <<<"$(held_ranks killed.log)"
tr '\0' '\n' < /proc/$victim/environ | grep -q '^OMPI_COMM_WORLD_RANK=1$' || { echo "FAIL: rank 1 not found"; exit 1; }
kill -9 "$victim"
wait "$launcher" && { echo "FAIL: mpirun must fail when a rank is killed"; exit 1; } || true
[ -n "$victim" ] || { echo "FAIL: could not kill rank 1 while it ran"; exit 1; }
[ ! -f killed/cases.csv ] || { echo "FAIL: nothing may be merged after a lost rank"; exit 1; }
kept=$(( $(data_rows killed/rank-0/cases.csv) + $(data_rows killed/rank-1/cases.csv) ))
echo "killed rank 1 (pid $victim); $kept of 8 rows were flushed"
[ "$kept" -eq 2 ] || { echo "FAIL: both ranks were held after one row, yet $kept rows were kept"; exit 1; }
mpi -np 2 "$esv" run camp.toml --out killed --kernel scalar --resume --progress never
[ "$(evaluated_now killed)" = $(( 8 - kept )) ] || { echo "FAIL: resume must run only the rest"; exit 1; }
same_results single killed

# 3. A lost node, simulated: rank 0's part cut to 1 row and half a row, no merge; resumed on 3 ranks.
rm dist/cases.csv dist/summary.json
{ head -n 3 dist/rank-0/cases.csv; printf '2,torn'; } > cut.csv && mv cut.csv dist/rank-0/cases.csv
mpi -np 3 "$esv" run camp.toml --out dist --kernel scalar --resume --progress never
[ "$(evaluated_now dist)" = 3 ] || { echo "FAIL: resume on 3 ranks must run the 3 lost cases"; exit 1; }
same_results single dist

# 3b. The default kernel (auto: batched lanes on AVX-512) also merges to the single-process result.
"$esv" run camp.toml --out single_auto --threads 1 --progress never > /dev/null
mpi -np 2 "$esv" run camp.toml --out dist_auto --progress never > /dev/null
same_results single_auto dist_auto

# 3c. 40 cases: blocks of 16 ids (dist/work_blocks.h), rank k starts with block k and the third
#     goes to whichever rank asks first (MPI_Fetch_and_op); merged = single process, each rank's
#     part made of whole blocks.
sed 's/^cases = 8$/cases = 40/' camp.toml > camp40.toml
grep -q '^cases = 40$' camp40.toml || { echo "FAIL: could not make the 40-case campaign"; exit 1; }
"$esv" run camp40.toml --out single40 --threads 1 --progress never > /dev/null
mpi -np 2 "$esv" run camp40.toml --out dist40 --progress never > /dev/null
/usr/bin/python3 - single40 dist40 <<'PY'
import csv, json, sys
a, b = sys.argv[1], sys.argv[2]
sa, sb = (json.load(open(f"{d}/summary.json")) for d in (a, b))
assert sa["complete"] and sb["complete"] and sa["statistics"] == sb["statistics"], "statistics differ"
ra, rb = (sorted(open(f"{d}/cases.csv").read().splitlines()[2:]) for d in (a, b))
assert len(ra) == 40 and ra == rb, (len(ra), len(rb))
blocks = [set(range(0, 16)), set(range(16, 32)), set(range(32, 40))]
parts = [{int(r["id"]) for r in csv.DictReader(l for l in open(f"{b}/rank-{k}/cases.csv") if not l.startswith("#"))} for k in (0, 1)]
assert blocks[0] <= parts[0] and blocks[1] <= parts[1], "rank k must start with block k"
assert parts[0] | parts[1] == set(range(40)) and not parts[0] & parts[1], parts
assert all(blk <= p or not blk & p for blk in blocks for p in parts), "a block was split"
ph = sb["run"]["phases"]  # where each rank's time went: its blocks and cases add up
assert [p["rank"] for p in ph] == [0, 1], ph
assert sum(p["blocks"] for p in ph) == 3 and [p["cases"] for p in ph] == [len(x) for x in parts], ph
assert all(p["compute_seconds"] > 0 and p["idle_seconds"] >= 0 for p in ph), ph
PY

# 4. Errors end every rank with one message and no hang: existing results without --resume, and
#    a bad campaign (exit status 2).
set +e
mpi -np 2 "$esv" run camp.toml --out dist --progress never > again.log 2>&1; rc=$?
sed 's/^horizon = .*/horizon = 1.0/' camp.toml > short.toml
mpi -np 2 "$esv" run short.toml --out bad --progress never > bad.log 2>&1; rc_bad=$?
set -e
[ "$rc" = 2 ] && grep -q "already exist" again.log || { cat again.log; echo "FAIL: rc $rc"; exit 1; }
[ "$rc_bad" = 2 ] || { cat bad.log; echo "FAIL: bad campaign rc $rc_bad"; exit 1; }
[ "$(grep -c "esv: error" bad.log)" = 1 ] || { cat bad.log; echo "FAIL: one message expected"; exit 1; }

# 5. --force into a folder that does not exist yet, three times on 2 ranks (each run succeeds
#    with the single-process results); a second writer is refused while the first holds the
#    folder (rank 0's lock).
for k in 1 2 3; do
  mpi -np 2 "$esv" run camp.toml --out "fresh$k/sub" --force --progress never > "fresh$k.log" 2>&1 ||
    { cat "fresh$k.log"; echo "FAIL: --force into a new folder (try $k)"; exit 1; }
  same_results single_auto "fresh$k/sub"
done
ESV_TEST_HOLD=rows:1 mpi -np 2 -x ESV_TEST_HOLD "$esv" run camp40.toml --out held --threads 1 --progress never > held.log 2>&1 &
first=$!
read -r r0 r1 <<<"$(held_ranks held.log)"
set +e
"$esv" run camp40.toml --out held --resume --progress never > second.log 2>&1; rc_second=$?
set -e
kill -USR1 "$r0" "$r1"  # released: the first writer completes the folder
wait "$first" || { cat held.log; echo "FAIL: the first writer failed"; exit 1; }
[ "$rc_second" = 2 ] && grep -q "another esv process" second.log ||
  { cat second.log; echo "FAIL: a second writer was not refused (rc $rc_second)"; exit 1; }
same_results single40 held 40
echo ok
