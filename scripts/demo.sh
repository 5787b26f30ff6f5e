#!/usr/bin/env bash
# Quick start 1: set up, build, and run the main job (the embedded default
# scenario) with a live progress line; the report and plots land in runs/.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh
./build/bondline run "$@"
