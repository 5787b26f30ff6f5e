#!/usr/bin/env bash
# Quick start 2: set up, build, and run the whole test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh -DBONDLINE_BUILD_TESTS=ON -DBONDLINE_BUILD_BENCHMARKS=ON
ctest --test-dir build --output-on-failure --parallel "$(nproc)" --timeout 900
