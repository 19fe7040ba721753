#!/usr/bin/env bash
# bench/peers/selftest.sh with this esv: the peer harness (deSolve peers against the reference,
# planted errors, mismatched grids) and esv's side (--grid rows, batched = scalar trajectory,
# kernel_timing, the matched-accuracy rule on planted errors). Skipped (exit 0) without R/deSolve.
set -uo pipefail
esv="$1"; root="$2"
if ! command -v Rscript >/dev/null || ! Rscript -e 'library(deSolve)' >/dev/null 2>&1; then
  echo "SKIP: Rscript or the R package deSolve is missing (apt-get install r-base-core r-cran-desolve)"
  exit 0
fi
ESV_BIN="$esv" bash "$root/bench/peers/selftest.sh"
