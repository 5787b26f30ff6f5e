#!/usr/bin/env bash
# Configures (once) and builds into ./build. Extra arguments go to cmake's
# configure step; BUILD_TARGETS (space-separated) builds only those targets.
# With BUILD_QUIET=1 the compiler's lines go to build/build.log and one line
# says how it went (the log's end is shown if it fails).
set -euo pipefail
cd "$(dirname "$0")/.."
generator=()
command -v ninja >/dev/null && [ ! -f build/CMakeCache.txt ] && generator=(-G Ninja)
targets=()
for target in ${BUILD_TARGETS:-}; do targets+=(--target "$target"); done
if [ "${BUILD_QUIET:-0}" = 1 ]; then
  mkdir -p build
  started=$SECONDS
  echo "build: configuring and compiling ${BUILD_TARGETS:-everything} (log: build/build.log)"
  if ! { cmake -S . -B build "${generator[@]}" -DCMAKE_BUILD_TYPE=Release "$@" &&
         cmake --build build --parallel "$(nproc)" "${targets[@]}"; } >build/build.log 2>&1; then
    tail -n 40 build/build.log >&2
    echo "build: failed; the whole log is build/build.log" >&2
    exit 1
  fi
  echo "build: done in $((SECONDS - started)) s"
else
  cmake -S . -B build "${generator[@]}" -DCMAKE_BUILD_TYPE=Release "$@"
  cmake --build build --parallel "$(nproc)" "${targets[@]}"
fi
