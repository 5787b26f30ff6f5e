#!/usr/bin/env bash
# Durable POST /v1/missions against `bondline serve` (issue 15, docs/BENCHMARKS.md):
# wrk on 127.0.0.1 with bench/wrk/post_mission.lua (a valid mission, named by
# the server), a fresh journal per run, the embedded world at --rtf 1.
# Usage: bench/serve_post_bench.sh [BONDLINE_BINARY...]   (default build/bondline)
# Several binaries (say, before and after a change) run interleaved, each on the
# same connection counts, so that they see the same load.
# Environment: PORT (18090), SECONDS_PER_RUN (10), CONNECTIONS ("1 4 64"),
# ROUNDS (1), JOURNAL_DIR (a fresh temporary folder).
set -euo pipefail
port=${PORT:-18090}
seconds=${SECONDS_PER_RUN:-10}
connections=${CONNECTIONS:-"1 4 64"}
rounds=${ROUNDS:-1}
here=$(cd "$(dirname "$0")" && pwd)
command -v wrk >/dev/null || { echo "serve_post_bench: wrk is not installed (apt-get install wrk)" >&2; exit 1; }
[ $# -gt 0 ] || set -- build/bondline
if [ -n "${JOURNAL_DIR:-}" ]; then folder=$JOURNAL_DIR; own_folder=; else folder=$(mktemp -d /tmp/bondline-serve-bench.XXXXXX); own_folder=$folder; fi
log="$folder/serve.log"
server=

serve() {  # serve BINARY JOURNAL: starts serve, waits until health answers 200
  "$1" serve --listen "127.0.0.1:$port" --journal "$2" --quiet > "$log" 2>&1 &
  server=$!
  for _ in $(seq 300); do
    if curl -sf "http://127.0.0.1:$port/v1/health" > /dev/null 2>&1; then return 0; fi
    sleep 0.1
  done
  cat "$log" >&2
  exit 1
}
stop() { kill -TERM "$server"; wait "$server" || true; server=; }
trap '[ -n "$server" ] && kill -TERM "$server"; [ -n "$own_folder" ] && rm -rf "$own_folder"; true' EXIT

for round in $(seq "$rounds"); do
  for c in $connections; do
    for binary in "$@"; do
      journal="$folder/journal-$round-$c-$(basename "$(dirname "$binary")")-$$.sqlite"
      rm -f "$journal" "$journal-wal" "$journal-shm"
      serve "$binary" "$journal"
      echo "=== round $round, $binary: POST /v1/missions, $c connection(s), ${seconds} s"
      wrk -t"$(( c < 2 ? 1 : 2 ))" -c"$c" -d"${seconds}s" --latency -s "$here/wrk/post_mission.lua" \
        "http://127.0.0.1:$port"
      stop
      rm -f "$journal" "$journal-wal" "$journal-shm"
    done
  done
done
