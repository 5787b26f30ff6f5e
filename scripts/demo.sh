#!/usr/bin/env bash
# Quick start 1: set up, build, and run the main job (the embedded default
# scenario) with a live progress line; the report and plots land in runs/.
# Installs and builds only what `bondline` needs (scripts/test.sh adds the
# tests and benchmarks to the same build folder).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh main-job
if [ -f build/CMakeCache.txt ] && grep -q '^BONDLINE_BUILD_TESTS:BOOL=ON' build/CMakeCache.txt; then
  # A build folder the tests were configured in keeps them (its packages are there).
  BUILD_QUIET=1 BUILD_TARGETS=bondline scripts/build.sh
else
  BUILD_QUIET=1 BUILD_TARGETS=bondline scripts/build.sh -DBONDLINE_BUILD_TESTS=OFF -DBONDLINE_BUILD_BENCHMARKS=OFF
fi
./build/bondline run "$@"
