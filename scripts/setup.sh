#!/usr/bin/env bash
# Installs the Debian 12 packages Bondline builds with. Idempotent: does nothing
# when everything is present. Needs root (or sudo) only when something is missing.
#   scripts/setup.sh            everything: the build, the tests, the benchmarks
#   scripts/setup.sh main-job   only what `bondline` itself needs (scripts/demo.sh)
# One line per step; apt's own output goes to a log, shown only if it fails.
set -euo pipefail

main_job=(
  build-essential cmake ninja-build ccache pkg-config
  libeigen3-dev libode-dev libyaml-cpp-dev nlohmann-json3-dev libcli11-dev
  gnuplot-nox
  cyclonedds-dev cyclonedds-tools
  libopencv-dev libpcl-dev
  libpng-dev
  libboost-dev libsqlite3-dev
  libspdlog-dev
  # The dashboard's plotting library, built into bondline.
  libjs-chart.js
)
tests_and_benchmarks=(
  libgtest-dev libgmock-dev libbenchmark-dev
  # The metrics test's reference parser; the dashboard test's browser.
  python3 python3-prometheus-client
  chromium chromium-driver python3-selenium
  # The fuzzers (scripts/fuzz.sh): clang and its libFuzzer and sanitizer runtimes.
  clang libclang-rt-14-dev
)

case "${1:-all}" in
  main-job) packages=("${main_job[@]}") ;;
  all) packages=("${main_job[@]}" "${tests_and_benchmarks[@]}") ;;
  *) echo "setup: unknown argument '$1' (expected main-job, or nothing for everything)" >&2; exit 2 ;;
esac

missing=()
for package in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" || missing+=("$package")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi

as_root=()
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "setup: run as root to install: ${missing[*]}" >&2; exit 1; }
  as_root=(sudo)
fi
log="$(mktemp -t bondline-setup-XXXXXX.log)"
run_logged() {
  if ! "$@" >>"$log" 2>&1; then
    echo "setup: failed: $*" >&2
    tail -n 40 "$log" >&2
    echo "setup: the whole log is $log" >&2
    exit 1
  fi
}
started=$SECONDS
echo "setup: updating the package lists"
run_logged "${as_root[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -qq
echo "setup: installing ${#missing[@]} packages (log: $log)"
run_logged "${as_root[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "setup: done in $((SECONDS - started)) s"
rm -f "$log"
