#!/usr/bin/env bash
# esv run, also under mpirun, and the MPI esv map refuse a folder holding another command's results
# (falsify, map, MPI map parts) or another campaign's (exit 2, one line naming the marker file,
# nothing touched) unless --force, which replaces them; a run's own folder keeps its rules
# (run_existing_folder.sh). MPI cases are skipped when esv was built without MPI.
set -euo pipefail
esv="$1"; root="$2"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
sed -e 's/^cases = .*/cases = 4/' "$root"/campaigns/ci/ci_cor3_ex41.toml > "$tmp/c.toml"
sed 's/^description = .*/description = "another campaign"/' "$tmp/c.toml" > "$tmp/other.toml"
cmp -s "$tmp/c.toml" "$tmp/other.toml" && { echo "could not make another campaign"; exit 1; }
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

# folder NAME MARKER...: DIR with the given marker files and another campaign's campaign.toml.
folder() {
  local d="$tmp/$1"; shift
  mkdir -p "$d"
  cp "$tmp/other.toml" "$d/campaign.toml"
  for m in "$@"; do mkdir -p "$(dirname "$d/$m")"; echo '{}' > "$d/$m"; done
}
# refused NAME TEXT CMD...: exit 2, one line holding TEXT, DIR/campaign.toml and its files kept.
refused() {
  local name="$1" text="$2"; shift 2
  local before; before=$(cd "$tmp/$name" && find . -type f ! -name .esv.lock | sort | xargs md5sum)
  set +e; timeout 120 "$@" > "$tmp/out" 2> "$tmp/err"; local rc=$?; set -e
  [ "$rc" -eq 2 ] || { fail "$name: exit $rc, expected 2: $(head -3 "$tmp/err")"; return; }
  [ "$(grep -c "esv: error" "$tmp/err")" -eq 1 ] || fail "$name: not one error line: $(cat "$tmp/err")"
  grep -q -- "$text" "$tmp/err" || fail "$name: \"$text\" not in: $(cat "$tmp/err")"
  [ "$(cd "$tmp/$name" && find . -type f ! -name .esv.lock | sort | xargs md5sum)" = "$before" ] ||
    fail "$name: the folder was touched"
}
run=("$esv" run --progress never)

folder falsify falsify.json trace.csv
refused falsify "falsify.json.*esv falsify.*--force" "${run[@]}" "$tmp/c.toml" --out "$tmp/falsify"
refused falsify "esv falsify" "${run[@]}" "$tmp/c.toml" --out "$tmp/falsify" --resume
folder outside outside.json
refused outside "esv falsify --outside" "${run[@]}" "$tmp/c.toml" --out "$tmp/outside"
folder map map.csv map.json
refused map "map.csv.*esv map" "${run[@]}" "$tmp/c.toml" --out "$tmp/map"
folder mpimap rank-0/map.csv rank-1/map.csv
refused mpimap "rank-0/map.csv.*esv map" "${run[@]}" "$tmp/c.toml" --out "$tmp/mpimap"
folder simulate trajectory.csv
refused simulate "esv simulate" "${run[@]}" "$tmp/c.toml" --out "$tmp/simulate"

# Another campaign's run, also when only its summary.json is left.
"${run[@]}" "$tmp/other.toml" --out "$tmp/another" > /dev/null
refused another "another campaign" "${run[@]}" "$tmp/c.toml" --out "$tmp/another"
refused another "another campaign" "${run[@]}" "$tmp/c.toml" --out "$tmp/another" --resume
rm "$tmp/another/cases.csv"
refused another "summary.json.*another campaign" "${run[@]}" "$tmp/c.toml" --out "$tmp/another"

# --force replaces: the other command's files and parts go, the run's rows are there.
"${run[@]}" "$tmp/c.toml" --out "$tmp/mpimap" --force > /dev/null || fail "--force into a map folder was refused"
[ ! -e "$tmp/mpimap/rank-0" ] && [ -f "$tmp/mpimap/cases.csv" ] || fail "--force left the map parts"
"${run[@]}" "$tmp/c.toml" --out "$tmp/falsify" --force > /dev/null || fail "--force into a falsify folder was refused"
[ ! -e "$tmp/falsify/falsify.json" ] && cmp -s "$tmp/c.toml" "$tmp/falsify/campaign.toml" ||
  fail "--force left falsify.json or the old campaign.toml"
# Its own folder: --resume continues as before.
"${run[@]}" "$tmp/c.toml" --out "$tmp/falsify" --resume | grep -q "0 run now, 4 resumed" || fail "--resume of its own run"

if ! grep -q "MPI: not built" <<<"$("$esv" run --help)"; then
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
  export OMPI_MCA_btl_vader_single_copy_mechanism=none
  mpi=(timeout 300 mpirun --oversubscribe -np 2 "$esv")
  refused map "map.csv.*esv map" "${mpi[@]}" run "$tmp/c.toml" --out "$tmp/map" --progress never
  refused another "another campaign" "${mpi[@]}" run "$tmp/c.toml" --out "$tmp/another" --progress never
  map=(map "$tmp/c.toml" --x algorithm.epsilon=0.5:0.7:2 --cases 1 --progress never)
  refused falsify "cases.csv.*esv run" "${mpi[@]}" "${map[@]}" --out "$tmp/falsify"
  refused outside "esv falsify --outside" "${mpi[@]}" "${map[@]}" --out "$tmp/outside"
fi
[ "$failures" -eq 0 ] || { echo "$failures failure(s)"; exit 1; }
echo ok
