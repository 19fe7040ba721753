#!/usr/bin/env bash
# esv report on hand-edited falsify, --outside and map folders: every input file the report reads
# is checked, and a malformed one gives exit 2 and one line on stderr naming the file and the field
# (never exit 3, a json exception or a Python traceback). Runs without matplotlib: the inputs are
# checked before the plotting starts.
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
  python3 - "$tmp/$name/$file" "$code" <<'EOF'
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

[ "$failures" -eq 0 ] || { echo "$failures failure(s)"; exit 1; }
echo ok
