#!/usr/bin/env bash
# The mission API benchmarks of docs/BENCHMARKS.md: wrk on 127.0.0.1 against
# bondline_api_bench_server (fake backend, then the journaled orchestrator).
# Usage: bench/api_bench.sh [BUILD_DIR]   (needs wrk: apt-get install wrk)
set -euo pipefail
build=${1:-build}
port=${PORT:-18080}
seconds=${SECONDS_PER_RUN:-10}
here=$(cd "$(dirname "$0")" && pwd)
command -v wrk >/dev/null || { echo "api_bench: wrk is not installed (apt-get install wrk)" >&2; exit 1; }

serve() {  # serve KIND: starts the server, waits until it listens
  "$build/bondline_api_bench_server" --port "$port" --threads 2 --service "$1" > /tmp/bondline-api-bench.log 2>&1 &
  server=$!
  for _ in $(seq 50); do
    grep -q serving /tmp/bondline-api-bench.log && return 0
    sleep 0.1
  done
  cat /tmp/bondline-api-bench.log >&2
  exit 1
}
stop() { kill -TERM "$server"; wait "$server" || true; server=; }
trap '[ -n "${server:-}" ] && kill -TERM "$server"' EXIT
get() { wrk -t"$(( $1 < 2 ? 1 : 2 ))" -c"$1" -d"${seconds}s" --latency "http://127.0.0.1:$port/v1/missions/bench-1"; }
post() { wrk -t2 -c"$1" -d"${seconds}s" --latency -s "$here/wrk/post_mission.lua" "http://127.0.0.1:$port"; }

for kind in fake journal; do
  serve "$kind"
  echo "=== $kind: GET /v1/missions/bench-1, 1 connection";   get 1
  echo "=== $kind: GET /v1/missions/bench-1, 64 connections"; get 64
  echo "=== $kind: POST /v1/missions, 64 connections";        post 64
  echo "=== $kind: POST /v1/missions, 4 connections";         post 4
  stop
done
