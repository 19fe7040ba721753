#!/usr/bin/env bash
# Hostile and careless input to every subcommand: each must end with exit 2 and one
# line on stderr naming the file or option and the reason, within a time limit, without a signal,
# and without writing anything outside the results folder it was given (the commands run in an
# empty working directory, which must stay empty). Classes: a horizon shorter than a step (was a
# SIGSEGV), shell metacharacters in names and paths (was a command run by --plot), names that
# escape results/, nonsense steps and strides, work/memory/disk beyond the limits, parse errors
# of the command line (were CLI11's exit codes 104-114 on two lines).
set -euo pipefail
esv="$1"; root="$2"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
cwd="$tmp/cwd"; mkdir "$cwd"; cd "$cwd"
ex32="$root/campaigns/paper/ex3_2_theorem1.toml"
ci="$root/campaigns/ci/ci_thm1_known_ex32.toml"
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

# expect2 NAME PATTERN esv-args...: exit 2, one line containing PATTERN, within 120 s (a refusal
# takes milliseconds: the limit catches a hang, with room for a loaded one-core machine).
expect2() {
  local name="$1" pattern="$2"; shift 2
  set +e; timeout 120 "$esv" "$@" > "$tmp/$name.out" 2> "$tmp/$name.err"; local rc=$?; set -e
  if [ "$rc" -ne 2 ]; then fail "$name: exit $rc, expected 2: $(head -c 300 "$tmp/$name.err")"; return; fi
  [ "$(wc -l < "$tmp/$name.err")" -eq 1 ] || { fail "$name: not one line: $(cat "$tmp/$name.err")"; return; }
  grep -q -- "$pattern" "$tmp/$name.err" || fail "$name: message lacks '$pattern': $(cat "$tmp/$name.err")"
  [ -z "$(ls -A "$cwd")" ] || { fail "$name: wrote into the working directory: $(ls -A "$cwd")"; rm -rf "${cwd:?}"/* "$cwd"/.[!.]* 2>/dev/null || true; }
}
edit() {  # edit OUT SED-EXPR...: a copy of ex32 with the edits
  local out="$tmp/$1"; shift
  local args=(); for e in "$@"; do args+=(-e "$e"); done
  sed "${args[@]}" "$ex32" > "$out"
}

# 1. Crash: a horizon shorter than one step (file and command line), for simulate and run.
expect2 horizon_cli "simulation.horizon" simulate "$ex32" --out "$tmp/o1" --horizon 1e-3
edit short.toml 's/^horizon = .*/horizon = 1e-3/'
expect2 horizon_file_sim "simulation.horizon" simulate "$tmp/short.toml" --out "$tmp/o2"
expect2 horizon_file_run "simulation.horizon" run "$tmp/short.toml" --out "$tmp/o3"

# 2. Injection: a name with shell syntax is refused by every command that reads the file; a
#    results path with shell syntax is only a path (--plot spawns python with an argument vector).
edit inject.toml "s/^name = .*/name = \"q'\$(touch\${IFS}INJECTED)'\"/"
for cmd in bounds simulate run; do
  expect2 "inject_$cmd" "name" "$cmd" "$tmp/inject.toml"
done
odd="$tmp/o'\$(touch INJECTED)'; touch INJECTED2 #"
set +e; timeout 60 "$esv" simulate "$ex32" --horizon 5 --stride 64 --out "$odd" --plot > /dev/null 2>&1; set -e
[ ! -e INJECTED ] && [ ! -e INJECTED2 ] && [ ! -e "$tmp/INJECTED" ] || fail "a path ran as a command"
[ -f "$odd/trajectory.csv" ] || fail "the odd but legal --out path was not used"
rm -f "$cwd"/* 2>/dev/null || true

# 3. Names that escape results/: ".", "..", a newline, a leading dot or dash, a slash.
k=0
for bad in '.' '..' 'a\\nb' '.hidden' '-rf' 'a/b' ''; do
  k=$((k + 1))
  edit name.toml "s|^name = .*|name = \"$bad\"|"
  expect2 "name_$k" "name" run "$tmp/name.toml" --out "$tmp/o4"
done
edit outdir.toml 's/^\[checks\]/[output]\ndir = "a\\tb"\n\n[checks]/'
expect2 output_dir_control "output.dir" run "$tmp/outdir.toml"
expect2 out_control "\-\-out" run "$ci" --out "$(printf 'a\nb')"

# 4. Nonsense: a step above a quarter dither period, steps per period below the file's minimum,
#    a stride beyond 32 bits, a grid of 2^40 steps.
edit coarse.toml 's/^steps_per_period = .*/dt = 0.6/'
expect2 dt_above_period "simulation.dt" simulate "$tmp/coarse.toml" --out "$tmp/o5"
expect2 dt_above_period_run "simulation.dt" run "$tmp/coarse.toml" --out "$tmp/o6"
expect2 spp_2 "\-\-steps-per-period" simulate "$ex32" --out "$tmp/o7" --horizon 5 --steps-per-period 2
expect2 stride_wrap "\-\-stride" simulate "$ex32" --out "$tmp/o8" --horizon 5 --stride 4294967297
edit stride.toml 's/^theta_hat0 = .*/theta_hat0 = [0.5, -0.5]\nstride = 4294967297/'
expect2 stride_file "simulation.stride" simulate "$tmp/stride.toml" --out "$tmp/o9"
#    theta_hat0 outside sigma0: `run` refuses, `simulate` warns and runs.
edit far.toml 's/^theta_hat0 = .*/theta_hat0 = [0.9, -0.5]/'
expect2 far_run "guarantee.sigma0" run "$tmp/far.toml" --out "$tmp/o10"
set +e; timeout 30 "$esv" simulate "$tmp/far.toml" --horizon 5 --out "$tmp/o11" > /dev/null 2> "$tmp/far.err"; rc=$?; set -e
[ "$rc" -ne 2 ] && grep -q "warning.*sigma0" "$tmp/far.err" || fail "simulate: no warning for theta_hat0 outside sigma0 (rc $rc)"

# 5. Work, memory and disk beyond the limits: refused before anything is simulated or written.
expect2 horizon_huge "allow-large" simulate "$ex32" --out "$tmp/o12" --horizon 1e12
[ ! -e "$tmp/o12/trajectory.csv" ] || fail "horizon_huge: a trajectory was started"
expect2 trajectory_huge "\-\-stride" simulate "$ex32" --out "$tmp/o13" --horizon 1e6 --stride 1
edit deep.toml 's/^output_delay = .*/output_delay = 100.0/' 's/^steps_per_period = .*/dt = 1e-6/' 's/^horizon = .*/horizon = 102.0/'
expect2 history_huge "simulation.dt.*history" simulate "$tmp/deep.toml" --out "$tmp/o14"
edit tiny_eps.toml 's/^epsilon = .*/epsilon = 1e-9/'
expect2 epsilon_tiny "allow-large" run "$tmp/tiny_eps.toml" --out "$tmp/o15"
expect2 epsilon_tiny_sim "allow-large" simulate "$tmp/tiny_eps.toml" --out "$tmp/o16"
edit many.toml 's/^cases = .*/cases = 1000000000/'
expect2 cases_huge "sampling.cases" run "$tmp/many.toml" --out "$tmp/o17"
[ ! -e "$tmp/o17/cases.csv" ] || fail "cases_huge: cases.csv was started"

# 6. The command line: every CLI11 parse error is exit 2 on one line.
expect2 threads "\-\-threads" run "$ci" --threads 10000 --out "$tmp/o18"
expect2 force_resume "force\|resume" run "$ci" --force --resume --out "$tmp/o19"
expect2 unknown_option "nonsense" run "$ci" --nonsense
expect2 no_subcommand "subcommand" 
expect2 unknown_subcommand "frobnicate" frobnicate
expect2 bounds_missing "does not exist\|no such file" bounds "$tmp/missing.toml"
expect2 bounds_dir "directory\|not a regular file" bounds "$tmp"
expect2 simulate_missing "no such file" simulate "$tmp/missing.toml"
expect2 replay_missing "\-\-replay" simulate --replay "$tmp/missing.json"
expect2 run_missing "no such file" run "$tmp/missing.toml"
expect2 report_missing "missing\|no such\|summary.json" report "$tmp/nothing"
expect2 regress_missing "campaigns" regress --campaigns "$tmp/nothing" --baselines "$tmp/nothing2"
expect2 reproduce_bad "\-\-out" reproduce --out "$(printf 'x\ny')"
expect2 kernel_bad "\-\-kernel" run "$ci" --kernel fastest --out "$tmp/o20"

# 7. The controls: the same inputs without the planted error are accepted (so each refusal
#    above has its planted cause), with --allow-large lifting a limit.
timeout 60 "$esv" simulate "$ex32" --out "$tmp/ok1" --horizon 5 --stride 64 > /dev/null
timeout 60 "$esv" bounds "$ex32" > /dev/null
set +e; timeout 5 "$esv" simulate "$ex32" --out "$tmp/ok2" --horizon 1e12 --stride 1000000 --allow-large > /dev/null 2>&1; rc=$?; set -e
[ "$rc" -eq 124 ] || fail "--allow-large did not lift the step limit (exit $rc, expected the 5 s timeout)"
[ -z "$(ls -A "$cwd")" ] || fail "the controls wrote into the working directory"

[ "$failures" -eq 0 ] || { echo "$failures failure(s)"; exit 1; }
echo ok
