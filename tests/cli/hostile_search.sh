#!/usr/bin/env bash
# Hostile input to esv falsify, esv map and esv simulate --replay: each refusal is exit 2 and one
# line naming the file or option and the reason, before any simulation, within a time limit.
# Covers work counts that wrap int64 (budget x objectives x seeds, outside factors x budget), a ΔD
# whose jumps or phase outrun the step, option values that are empty or negative, descending and
# underflowing map ranges, malformed counterexamples, and results folders of another campaign or
# command.
set -euo pipefail
esv="$1"; root="$2"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
cwd="$tmp/cwd"; mkdir "$cwd"; cd "$cwd"
c31="$root/campaigns/paper/ex3_1_corollary2.toml"
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

# expect2 NAME PATTERN esv-args...: exit 2, one line on stderr matching PATTERN (grep -E), in 60 s.
expect2() {
  local name="$1" pattern="$2"; shift 2
  set +e; timeout 60 "$esv" "$@" > "$tmp/$name.out" 2> "$tmp/$name.err"; local rc=$?; set -e
  if [ "$rc" -ne 2 ]; then fail "$name: exit $rc, expected 2: $(head -c 300 "$tmp/$name.err")"; return; fi
  [ "$(wc -l < "$tmp/$name.err")" -eq 1 ] || { fail "$name: not one line: $(head -c 600 "$tmp/$name.err")"; return; }
  grep -qE -- "$pattern" "$tmp/$name.err" || fail "$name: message lacks '$pattern': $(cat "$tmp/$name.err")"
}
# A copy of ex3_1 with [simulation.delay] replaced by the given lines.
with_delay() {
  local out="$tmp/$1"; shift
  sed '/^\[simulation.delay\]/,/^\[/{/^\[simulation.delay\]/!{/^\[/!d}}' "$c31" |
    awk -v body="$(printf '%s\n' "$@")" '{print} /^\[simulation.delay\]/{print body}' > "$out"
}

# 1. Work counts that wrap int64: refused as work limits, naming --budget.
expect2 budget_wrap "--budget: .*above the limit" falsify "$c31" --budget 4611686018427387904 --objective tail --out "$tmp/f1"
expect2 budget_wrap_seeds "--budget: .*above the limit" falsify "$c31" --budget 1000000000000000000 --seeds 20 --out "$tmp/f1"
expect2 outside_wrap "--budget: .*above the limit" falsify "$c31" --outside rho=2 --budget 1537228672809129302 --out "$tmp/f1"
grep -q "4611686018427387904 cases" "$tmp/outside_wrap.err" && fail "outside_wrap: a wrapped count"
#    falsify names no --cases (it has none)
expect2 budget_msg "--budget: .*simulations" falsify "$c31" --budget 1000000000 --out "$tmp/f1"
grep -q -- "--cases" "$tmp/budget_msg.err" && fail "budget_msg: names --cases"

# 2. A ΔD whose jumps each split a step: counted as steps, naming the key.
with_delay fast_square.toml 'kind = "square"' 'amplitude = 1.0' 'nu = 1e7' 'phi = 0.0'
expect2 square_jumps_falsify "simulation.delay.nu: .*jumps" falsify "$tmp/fast_square.toml" --budget 4 --objective tail --out "$tmp/f2"
expect2 square_jumps_sim "simulation.delay.nu: .*jumps" simulate "$tmp/fast_square.toml" --horizon 900 --out "$tmp/s2"
expect2 square_jumps_map "simulation.delay.nu: .*jumps" map "$tmp/fast_square.toml" --x algorithm.epsilon=0.5:0.7:2 --cases 1 --out "$tmp/m2"
with_delay faster_square.toml 'kind = "square"' 'amplitude = 1.0' 'nu = 1e12' 'phi = 0.0'
expect2 square_1e12 "simulation.delay.nu" falsify "$tmp/faster_square.toml" --budget 4 --objective tail --horizon 900 --out "$tmp/f2"
expect2 square_1e12_large "simulation.delay.nu" simulate "$tmp/faster_square.toml" --horizon 900 --allow-large --out "$tmp/s2"
# 3. A phase beyond what a double holds: bad input (exit 2, not 3), --allow-large or not.
with_delay huge_sine.toml 'kind = "sine"' 'amplitude = 1.0' 'nu = 1e308' 'phi = 0.0'
expect2 sine_1e308 "simulation.delay.nu" simulate "$tmp/huge_sine.toml" --horizon 900 --out "$tmp/s3"
expect2 sine_1e308_run "simulation.delay.nu" run "$tmp/huge_sine.toml" --out "$tmp/r3"
expect2 sine_1e308_falsify "simulation.delay.nu" falsify "$tmp/huge_sine.toml" --budget 4 --objective tail --allow-large --out "$tmp/f3"

# A counterexample to edit: the paper case of a tiny falsify.
timeout 120 "$esv" falsify "$c31" --budget 4 --objective tail --horizon 900 --out "$tmp/ok" > /dev/null
cx="$tmp/ok/paper.json"
edit_cx() {  # edit_cx OUT PYTHON-STATEMENT (on j)
  /usr/bin/python3 - "$cx" "$tmp/$1" "$2" <<'EOF'
import json, sys
j = json.load(open(sys.argv[1]))
exec(sys.argv[3])
json.dump(j, open(sys.argv[2], "w"))
EOF
}
edit_cx cx_square.json 'j["case"]["delay"].update(kind="square", nu=1e12); j["horizon"] = 900'
expect2 replay_square "cx_square.json: case.delay.nu" simulate "$c31" --replay "$tmp/cx_square.json" --out "$tmp/s4"
edit_cx cx_multisine.json 'j["case"]["delay"].update(kind="multisine", coefficients=[0.5], frequencies=[1e308], phases=[0.0])'
expect2 replay_multisine "case.delay.frequencies" simulate "$c31" --replay "$tmp/cx_multisine.json" --out "$tmp/s4"

# 4. Nonsense accepted silently before.
expect2 map_horizon0 "--horizon: must be finite and > 0" map "$c31" --x algorithm.epsilon=0.5:0.7:2 --horizon 0 --out "$tmp/m4"
expect2 map_search_neg "--search: must be in" map "$c31" --x algorithm.epsilon=0.5:0.7:2 --search -1 --out "$tmp/m4"
expect2 falsify_seed_neg "--seed" falsify "$c31" --seed -1 --out "$tmp/f4"
for opt in --seed --horizon --family --outside; do
  expect2 "falsify_empty_${opt#--}" "$opt" falsify "$c31" "$opt" "" --out "$tmp/f4"
done
expect2 map_descending "give the range ascending" map "$c31" --x algorithm.epsilon=0.7:0.5:2 --out "$tmp/m4"
expect2 map_descending_step "give the range ascending" map "$c31" --x "plant.mu=3:0.2:4" --out "$tmp/m4"
edit_cx cx_coord0.json 'j["result"]["worst_coordinate"] = 0; j["result"]["worst_ratio"] = 0.5'
expect2 cx_coord0 "cx_coord0.json: result.worst_coordinate" simulate "$c31" --replay "$tmp/cx_coord0.json" --out "$tmp/s5"
edit_cx cx_coord1000.json 'j["result"]["worst_coordinate"] = 1000'
expect2 cx_coord1000 "result.worst_coordinate" simulate "$c31" --replay "$tmp/cx_coord1000.json" --out "$tmp/s5"
edit_cx cx_id.json 'j["id"] = 1.5'
expect2 cx_id "cx_id.json: id: must be a whole number" simulate "$c31" --replay "$tmp/cx_id.json" --out "$tmp/s5"
edit_cx cx_seed.json 'j["seed"] = -1'
expect2 cx_seed "cx_seed.json: seed: must be a whole number" simulate "$c31" --replay "$tmp/cx_seed.json" --out "$tmp/s5"

# 5. Messages that name the right thing.
expect2 map_tiny_eps "algorithm.epsilon" map "$c31" --x algorithm.epsilon=1e-300:1e-299:2 --out "$tmp/m5"
grep -q "passes through 0" "$tmp/map_tiny_eps.err" && fail "map_tiny_eps: says the range passes through 0"
expect2 map_huge "largest magnitude" map "$c31" --x plant.output_delay=0.2:1e308:3 --out "$tmp/m5"
ESV_KERNEL=bogus expect2 map_env_kernel "^esv: error: ESV_KERNEL: " map "$c31" --x algorithm.epsilon=0.5:0.7:2 --out "$tmp/m5"
expect2 map_search_cost "--search: .*case-steps" map "$c31" --x algorithm.epsilon=0.5:0.7:4 --cases 1 --search 1000000 --horizon 1e5 --out "$tmp/m5"

# 6. An unwritable folder is refused before the search.
touch "$tmp/plainfile"
SECONDS=0
expect2 out_below_file "plainfile" falsify "$c31" --budget 2000 --out "$tmp/plainfile/sub"
expect2 out_is_file "plainfile" falsify "$c31" --budget 2000 --out "$tmp/plainfile"
[ "$SECONDS" -lt 20 ] || fail "unwritable folders were refused late ($SECONDS s)"

# 7. Results of another campaign or command are not replaced without --force.
sed 's/^name = .*/name = "other"/' "$c31" > "$tmp/other.toml"
small=(--budget 4 --objective tail --horizon 900)
expect2 falsify_again "--force" falsify "$c31" "${small[@]}" --out "$tmp/ok"
expect2 falsify_other "another campaign" falsify "$tmp/other.toml" "${small[@]}" --out "$tmp/ok"
cmp -s "$c31" "$tmp/ok/campaign.toml" || fail "falsify_other: campaign.toml replaced"
expect2 outside_into_falsify "esv falsify" falsify "$c31" --outside rho=2 "${small[@]}" --out "$tmp/ok"
expect2 map_into_falsify "esv falsify" map "$c31" --x algorithm.epsilon=0.5:0.7:2 --cases 1 --horizon 900 --out "$tmp/ok"
mkdir -p "$tmp/run"; echo "# esv rows" > "$tmp/run/cases.csv"; cp "$tmp/other.toml" "$tmp/run/campaign.toml"
expect2 falsify_into_run "esv run" falsify "$c31" "${small[@]}" --out "$tmp/run"
expect2 map_into_run "esv run" map "$c31" --x algorithm.epsilon=0.5:0.7:2 --cases 1 --horizon 900 --out "$tmp/run"
cmp -s "$tmp/other.toml" "$tmp/run/campaign.toml" || fail "map_into_run: campaign.toml replaced"
timeout 120 "$esv" falsify "$c31" "${small[@]}" --out "$tmp/ok" --force > /dev/null || fail "--force was refused"

[ -z "$(ls -A "$cwd")" ] || fail "wrote into the working directory: $(ls -A "$cwd")"
[ "$failures" -eq 0 ] || { echo "$failures failure(s)"; exit 1; }
echo ok
