#!/usr/bin/env bash
# Installs what is missing (Debian 12 packages only) and builds esv (release preset).
# Idempotent: a second run installs nothing and rebuilds only what changed.
set -euo pipefail
cd "$(dirname "$0")/.."
packages=(build-essential cmake libeigen3-dev libfmt-dev catch2 libbenchmark-dev
          libtomlplusplus-dev libcli11-dev nlohmann-json3-dev librandom123-dev
          python3-matplotlib python3-numpy python3-pandas python3-pytest python3-junitparser
          python3-dev pybind11-dev libopenmpi-dev openmpi-bin r-base-core r-cran-desolve)
bash scripts/install_packages.sh setup "${packages[@]}"
[ "${1:-}" = "--deps-only" ] && exit 0
cmake --preset release >/dev/null
# What the main job, the tests and the Python module (PYTHONPATH=build/release/python) need; the
# benchmark binary (esv_bench) is built on demand by
# bench/run_all.sh, so that a set-up does not pay for it (README "Set-up").
cmake --build --preset release --target esv esv_tests esv_python
