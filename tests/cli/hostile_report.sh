#!/usr/bin/env bash
# esv report on hand-edited run, falsify, --outside and map folders: every input file the report
# reads (summary.json, cases.csv, counterexamples, falsify.json, trace.csv, outside.json, map.json,
# map.csv) is checked, and a malformed one gives exit 2 and one line on stderr naming the file and
# the field (never exit 3, a json exception or a Python traceback). Runs without matplotlib: the
# inputs are checked before the plotting starts.
set -euo pipefail
esv="$1"; root="$2"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
c31="$root/campaigns/paper/ex3_1_corollary2.toml"
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

# expect2 NAME PATTERN DIR: `esv report DIR` exits 2 with one line matching PATTERN (grep -E).
expect2() {
  local name="$1" pattern="$2" dir="$3"
  set +e; timeout 120 "$esv" report "$dir" > "$tmp/$name.out" 2> "$tmp/$name.err"; local rc=$?; set -e
  if [ "$rc" -ne 2 ]; then fail "$name: exit $rc, expected 2: $(head -c 400 "$tmp/$name.err")"; return; fi
  [ "$(wc -l < "$tmp/$name.err")" -eq 1 ] || { fail "$name: not one line: $(head -c 800 "$tmp/$name.err")"; return; }
  grep -qE -- "$pattern" "$tmp/$name.err" || fail "$name: message lacks '$pattern': $(cat "$tmp/$name.err")"
}
# edit NAME FROM FILE PYTHON: a copy of folder FROM as $tmp/NAME with FILE (JSON) edited by PYTHON
# on j.
edit() {
  local name="$1" from="$2" file="$3" code="$4"
  rm -rf "${tmp:?}/$name"; cp -r "$tmp/$from" "$tmp/$name"; rm -rf "$tmp/$name/report"
  /usr/bin/python3 - "$tmp/$name/$file" "$code" <<'EOF'
import json, sys
j = json.load(open(sys.argv[1]))
exec(sys.argv[2])
json.dump(j, open(sys.argv[1], "w"))
EOF
}

small=(--budget 4 --objective tail --horizon 900)
timeout 120 "$esv" falsify "$c31" "${small[@]}" --out "$tmp/f" > /dev/null
timeout 120 "$esv" falsify "$c31" --outside rho=2 --budget 2 --outside-steps 2 --bisections 0 --horizon 900 --out "$tmp/o" > /dev/null
timeout 120 "$esv" map "$c31" --x algorithm.epsilon=0.6:0.74:2 --cases 1 --horizon 900 --progress never --out "$tmp/m" > /dev/null

# falsify.json, read by esv itself
edit f_array f falsify.json 'j = []'
expect2 f_array "falsify.json: must be a JSON object" "$tmp/f_array"
edit f_noobj f falsify.json 'del j["objectives"]'
expect2 f_noobj "falsify.json: objectives: missing" "$tmp/f_noobj"
edit f_strobj f falsify.json 'j["objectives"] = "tail"'
expect2 f_strobj "falsify.json: objectives: must be an array" "$tmp/f_strobj"
edit f_cxnum f falsify.json 'j["paper"]["counterexample"] = 7'
expect2 f_cxnum "falsify.json: paper.counterexample: must be a file name" "$tmp/f_cxnum"
edit f_horizon f falsify.json 'j["horizon"] = "long"'
expect2 f_horizon "falsify.json: horizon: must be a number" "$tmp/f_horizon"
edit f_objname f falsify.json 'j["objectives"][0]["objective"] = None'
expect2 f_objname "falsify.json: objectives\[0\].objective" "$tmp/f_objname"
# trace.csv, read by the page's script
rm -rf "$tmp/f_trace"; cp -r "$tmp/f" "$tmp/f_trace"; printf 'objective,method\ntail,search\n' > "$tmp/f_trace/trace.csv"
expect2 f_trace "trace.csv: line 2: column simulations missing" "$tmp/f_trace"
printf 'objective,method,simulations,best\ntail,search,many,1\n' > "$tmp/f_trace/trace.csv"
expect2 f_trace_num "trace.csv: line 2: simulations and best must be numbers" "$tmp/f_trace"
# outside.json and map.json, read by the scripts
edit o_sweeps o outside.json 'j["sweeps"] = 3'
expect2 o_sweeps "outside.json: sweeps: must be an array" "$tmp/o_sweeps"
edit o_step o outside.json 'j["sweeps"][0]["steps"][0]["factor"] = "x2"'
expect2 o_step "outside.json: sweeps\[0\].steps\[0\].factor: must be a number" "$tmp/o_step"
edit m_design m map.json 'del j["design"]'
expect2 m_design "map.json: design: missing" "$tmp/m_design"
edit m_axes m map.json 'j["design"]["axes"] = [{"key": 1}]'
expect2 m_axes "map.json: design.axes\[0\].key: must be a string" "$tmp/m_axes"

# map.csv rows, read by the map page's script
csvedit() {  # csvedit FILE PYTHON: rows = the lines of FILE split at commas, edited in place
  /usr/bin/python3 - "$1" "$2" <<'EOF'
import sys
rows = [l.split(",") for l in open(sys.argv[1]).read().splitlines()]
exec(sys.argv[2])
open(sys.argv[1], "w").write("\n".join(",".join(r) for r in rows) + "\n")
EOF
}
rm -rf "$tmp/m_csv"; cp -r "$tmp/m" "$tmp/m_csv"
csvedit "$tmp/m_csv/map.csv" 'k = rows[1].index("converged"); rows[1:] = [r[:k] + r[k + 1:] for r in rows[1:]]'
expect2 m_csv_col "map.csv: column converged missing" "$tmp/m_csv"
cp "$tmp/m/map.csv" "$tmp/m_csv/map.csv"; csvedit "$tmp/m_csv/map.csv" 'rows[3][rows[1].index("x")] = "abc"'
expect2 m_csv_num "map.csv: line 4: x: must be a number" "$tmp/m_csv"
cp "$tmp/m/map.csv" "$tmp/m_csv/map.csv"; csvedit "$tmp/m_csv/map.csv" 'rows[2] = rows[2][:5]'
expect2 m_csv_short "map.csv: line 3: must have [0-9]+ fields" "$tmp/m_csv"
cp "$tmp/m/map.csv" "$tmp/m_csv/map.csv"; csvedit "$tmp/m_csv/map.csv" 'rows[2][rows[1].index("ix")] = "7"'
expect2 m_csv_ix "map.csv: line 3: ix: must be a grid index" "$tmp/m_csv"
cp "$tmp/m/map.csv" "$tmp/m_csv/map.csv"; printf '\xff\xfe\n' >> "$tmp/m_csv/map.csv"
expect2 m_csv_utf8 "map.csv: not UTF-8" "$tmp/m_csv"

# A run folder: summary.json (read by esv and by the page's script), cases.csv, counterexamples.
sed -e 's/^cases = .*/cases = 4/' "$root"/campaigns/ci/ci_cor3_ex41.toml > "$tmp/c41.toml"
timeout 120 "$esv" run "$tmp/c41.toml" --out "$tmp/r" --progress never > /dev/null
edit r_array r summary.json 'j = []'
expect2 r_array "summary.json: must be a JSON object" "$tmp/r_array"
edit r_worst r summary.json 'j["statistics"]["worst_cases"] = "3"'
expect2 r_worst "summary.json: statistics.worst_cases: must be an array" "$tmp/r_worst"
edit r_worst_id r summary.json 'j["statistics"]["worst_cases"][0]["id"] = "3"'
expect2 r_worst_id "summary.json: statistics.worst_cases\[0\].id: must be a case id" "$tmp/r_worst_id"
edit r_worst_obj r summary.json 'j["statistics"]["worst_cases"][0] = 3'
expect2 r_worst_obj "summary.json: statistics.worst_cases\[0\]: must be an object" "$tmp/r_worst_obj"
edit r_name r summary.json 'j["statistics"]["campaign"] = 5'
expect2 r_name "summary.json: statistics.campaign: must be a string" "$tmp/r_name"
edit r_counts r summary.json 'j["statistics"]["counts"] = [4]'
expect2 r_counts "summary.json: statistics.counts: must be an object" "$tmp/r_counts"
edit r_run r summary.json 'j["run"] = 5'
expect2 r_run "summary.json: run: must be an object" "$tmp/r_run"
edit r_quantile r summary.json 'j["statistics"]["coordinates"][0]["conservatism"]["quantiles"][0]["p"] = "x"'
expect2 r_quantile "summary.json: statistics.coordinates\[0\].conservatism.quantiles\[0\].p: must be a number" "$tmp/r_quantile"
edit r_ci r summary.json 'j["statistics"]["worst_ratio"]["quantiles"][1]["ci"] = [1]'
expect2 r_ci "summary.json: statistics.worst_ratio.quantiles\[1\].ci: must hold two numbers" "$tmp/r_ci"
edit r_tight r summary.json 'del j["statistics"]["tightness"]["envelope"]["ratio"]'
expect2 r_tight "summary.json: statistics.tightness.envelope.ratio: missing" "$tmp/r_tight"
edit r_tag r summary.json 'j["statistics"]["worst_cases"][1]["tag"] = 7'
expect2 r_tag "summary.json: statistics.worst_cases\[1\].tag: must be a string" "$tmp/r_tag"
edit r_deep r summary.json 'pass'
/usr/bin/python3 -c 'print("[" * 100000 + "]" * 100000)' > "$tmp/r_deep/summary.json"
expect2 r_deep "summary.json: nested deeper than 512 levels" "$tmp/r_deep"
rm -rf "$tmp/r_csv"; cp -r "$tmp/r" "$tmp/r_csv"; rm -rf "$tmp/r_csv/report"
csvedit "$tmp/r_csv/cases.csv" 'rows[3][rows[1].index("worst_ratio")] = "big"'
expect2 r_csv_num "cases.csv: line 4" "$tmp/r_csv"
cp "$tmp/r/cases.csv" "$tmp/r_csv/cases.csv"; csvedit "$tmp/r_csv/cases.csv" 'rows[1][rows[1].index("status")] = "state"'
expect2 r_csv_header "cases.csv" "$tmp/r_csv"
rm -rf "$tmp/r_cx"; cp -r "$tmp/r" "$tmp/r_cx"; rm -rf "$tmp/r_cx/report" "$tmp/r_cx/campaign.toml"
mkdir -p "$tmp/r_cx/counterexamples"; echo '{"source_file": ' > "$tmp/r_cx/counterexamples/case_3.json"
expect2 r_cx_json "counterexamples/case_3.json: not valid JSON" "$tmp/r_cx"
echo '{"source_file": 5}' > "$tmp/r_cx/counterexamples/case_3.json"
expect2 r_cx_source "counterexamples/case_3.json: source_file: must be a string" "$tmp/r_cx"

[ "$failures" -eq 0 ] || { echo "$failures failure(s)"; exit 1; }
echo ok
