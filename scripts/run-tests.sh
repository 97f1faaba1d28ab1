#!/usr/bin/env bash
# One command on a fresh Debian 12 machine: set up, build, run every test
# (unit, property, golden, CLI, and the libFuzzer targets built with clang).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
ctest --test-dir build --output-on-failure --no-tests=error -j "$(nproc)"
# Fuzz targets need clang's libFuzzer: a second, separate build tree.
CC=clang CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DSHOAL_FUZZ=ON >/dev/null
cmake --build build-fuzz -j "$(nproc)" --target shoal_fuzzers
ctest --test-dir build-fuzz --output-on-failure --no-tests=error -L fuzz
