#!/usr/bin/env bash
# The README's main job (run after scripts/setup.sh): reproduce the paper's tables.
set -euo pipefail
cd "$(dirname "$0")/.."
./build/release/esv reproduce --out results/paper
