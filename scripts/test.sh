#!/usr/bin/env bash
# The README's second command: make sure the dependencies are there, build, run every test.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
ctest --preset release
