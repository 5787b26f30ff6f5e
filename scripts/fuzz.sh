#!/usr/bin/env bash
# Builds the libFuzzer harnesses (tests/fuzz) with Debian's clang, AddressSanitizer
# and UBSan in build-fuzz/ (the GCC tree, build/, is not touched) and runs each
# for a bounded time from its seed corpus (tests/fuzz/corpus/<harness>/).
#   scripts/fuzz.sh                          every harness, FUZZ_SECONDS (60) each
#   scripts/fuzz.sh http_request sse_parser  only those
#   FUZZ_SECONDS=600 scripts/fuzz.sh         longer runs
# Fails on a crash, a sanitizer report, a leak, an input slower than 10 s or a
# process over 2 GiB; the input that did it is left in build-fuzz/findings/<harness>/
# (replay it: build-fuzz/tests/fuzz/<harness>_fuzzer <file>). What the runs
# found grows in build-fuzz/corpus/<harness>/, kept between runs, never in git.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${FUZZ_SECONDS:-60}"
all=(http_request sse_parser mission_request scenario_loader)
harnesses=("${all[@]}")
[ $# -gt 0 ] && harnesses=("$@")
for harness in "${harnesses[@]}"; do
  [[ " ${all[*]} " == *" $harness "* ]] || { echo "fuzz: unknown harness '$harness' (one of: ${all[*]})" >&2; exit 2; }
done
command -v clang++ >/dev/null || { echo "fuzz: clang++ not found: run scripts/setup.sh" >&2; exit 1; }

started=$SECONDS
mkdir -p build-fuzz
targets=()
for harness in "${harnesses[@]}"; do targets+=(--target "${harness}_fuzzer"); done
echo "fuzz: building ${harnesses[*]} with clang, ASan and UBSan (log: build-fuzz/build.log)"
if ! { CC=clang CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DBONDLINE_FUZZ=ON \
         -DBONDLINE_BUILD_TESTS=OFF -DBONDLINE_BUILD_BENCHMARKS=OFF &&
       cmake --build build-fuzz --parallel "$(nproc)" "${targets[@]}"; } >build-fuzz/build.log 2>&1; then
  tail -n 40 build-fuzz/build.log >&2
  echo "fuzz: the build failed; the whole log is build-fuzz/build.log" >&2
  exit 1
fi
echo "fuzz: built in $((SECONDS - started)) s"

# The longest input worth trying: a header over its 8 KiB limit plus a body.
declare -A max_len=([http_request]=16384 [sse_parser]=4096 [mission_request]=4096 [scenario_loader]=8192)
failed=()
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:allocator_may_return_null=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
for harness in "${harnesses[@]}"; do
  corpus="build-fuzz/corpus/$harness" findings="build-fuzz/findings/$harness" log="build-fuzz/logs/$harness.log"
  mkdir -p "$corpus" "$findings" "$(dirname "$log")"
  seeds=("tests/fuzz/corpus/${harness}_fuzzer")
  [ "$harness" = scenario_loader ] && seeds+=(configs/scenarios)
  dictionary=()
  [ -f "tests/fuzz/$harness.dict" ] && dictionary=(-dict="tests/fuzz/$harness.dict")
  if "build-fuzz/tests/fuzz/${harness}_fuzzer" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
       -max_len="${max_len[$harness]}" -artifact_prefix="$findings/" -print_final_stats=1 \
       "${dictionary[@]}" "$corpus" "${seeds[@]}" >"$log" 2>&1; then
    runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
    echo "fuzz: $harness: no finding in ${seconds} s (${runs:-?} runs, corpus $(ls "$corpus" | wc -l) inputs)"
  else
    failed+=("$harness")
    grep -m1 -E "ERROR: |runtime error|deadly signal|timeout|out-of-memory" "$log" >&2 || tail -n 20 "$log" >&2
    echo "fuzz: $harness: FOUND A PROBLEM: the input is in $findings/, the run's log is $log" >&2
  fi
done
echo "fuzz: done in $((SECONDS - started)) s"
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz: failed: ${failed[*]}" >&2
  exit 1
fi
