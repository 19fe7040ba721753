#!/usr/bin/env bash
# The README's main job (after scripts/setup.sh has built esv):
#  1. reproduce the paper's Tables 1-6 and (eq16) -> results/paper/REPRODUCTION.md
#  2. run the default Monte Carlo campaign (Example 3.2, 1000 cases, all ΔD profiles) end to end
#  3. write its report and say where it is.
# Exit status: that of the campaign (0 all pass, 1 a violation or divergence).
set -euo pipefail
cd "$(dirname "$0")/.."
esv=./build/release/esv
campaign=campaigns/paper/ex3_2_theorem1.toml
out=results/ex3_2_theorem1

$esv reproduce --out results/paper
status=0
# --force: the main job always starts afresh (a plain `esv run` refuses to overwrite results).
$esv run "$campaign" --out "$out" --force || status=$?
if [ "$status" -le 1 ]; then
  $esv report "$out"
  echo "main job: report at $out/report.md (summary: $out/summary.json)"
fi
exit "$status"
