#!/usr/bin/env bash
# make fuzz: schemathesis against a live `affirl serve` and its own OpenAPI document.
#
# Starts the service on a free loopback port with a temporary model store, a symbolic-only
# default model and a write key, waits for /ready, then lets schemathesis generate a bounded
# number of examples for every operation (positive and negative data) and checks that no
# answer is a 5xx and that every answer matches the documented status codes, media type and
# schema. The server is stopped on exit; the exit status is non-zero on any failure.
#
# Knobs (environment): VENV (default .venv), FUZZ_EXAMPLES (per operation, default 25),
# FUZZ_MAX_TIME (hard limit in seconds for the schemathesis run, default 600; reaching it
# is a failure), FUZZ_SEED (reproduce a run), FUZZ_CHECKS (schemathesis checks, comma
# separated; e.g. all), FUZZ_REPORT_DIR (keep the JUnit and NDJSON reports there).
set -euo pipefail

REPORT_DIR=${FUZZ_REPORT_DIR:+$(realpath -m "$FUZZ_REPORT_DIR")}
cd "$(dirname "$0")/.."
VENV=${VENV:-.venv}
BIN=$(realpath -m "$VENV")/bin
EXAMPLES=${FUZZ_EXAMPLES:-25}
MAX_TIME=${FUZZ_MAX_TIME:-600}
READY_TIMEOUT=${FUZZ_READY_TIMEOUT:-300}
CHECKS=${FUZZ_CHECKS:-not_a_server_error,response_schema_conformance,status_code_conformance,content_type_conformance}

for tool in "$BIN/affirl" "$BIN/st" "$BIN/python"; do
    [[ -x $tool ]] || { echo "fuzz: $tool missing: run make install" >&2; exit 2; }
done

WORK=$(mktemp -d "${TMPDIR:-/tmp}/affirl-fuzz.XXXXXX")
SERVER_PID=""
cleanup() {
    local rc=$?
    if [[ -n $SERVER_PID ]] && kill -0 "$SERVER_PID" 2>/dev/null; then
        kill "$SERVER_PID" 2>/dev/null || true
        for _ in $(seq 50); do kill -0 "$SERVER_PID" 2>/dev/null || break; sleep 0.1; done
        kill -9 "$SERVER_PID" 2>/dev/null || true
        wait "$SERVER_PID" 2>/dev/null || true
    fi
    if [[ $rc -ne 0 && -s $WORK/server.log ]]; then
        echo "fuzz: last lines of the server log:" >&2
        tail -n 40 "$WORK/server.log" >&2
    fi
    rm -rf "$WORK"
    exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

PORT=$("$BIN/python" -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
BASE=http://127.0.0.1:$PORT
KEY=fuzz-$("$BIN/python" -c 'import secrets; print(secrets.token_hex(16))')

# Only the key travels through the environment; nothing else of the caller's AFFIRL_* does.
env -u AFFIRL_READ_KEY -u AFFIRL_ADVISOR_URL -u AFFIRL_WORKERS AFFIRL_API_KEY="$KEY" \
    "$BIN/affirl" serve --host 127.0.0.1 --port "$PORT" --models "$WORK/models" \
    --default-levels symbolic --log-level warning >"$WORK/server.log" 2>&1 &
SERVER_PID=$!

echo "fuzz: affirl serve on $BASE (pid $SERVER_PID), waiting for /ready..." >&2
deadline=$((SECONDS + READY_TIMEOUT))
until [[ $(curl -s -o /dev/null -w '%{http_code}' "$BASE/ready" || true) == 200 ]]; do
    kill -0 "$SERVER_PID" 2>/dev/null || { echo "fuzz: the server exited" >&2; exit 1; }
    (( SECONDS < deadline )) || { echo "fuzz: not ready after ${READY_TIMEOUT}s" >&2; exit 1; }
    sleep 0.5
done
echo "fuzz: ready after ${SECONDS}s; schemathesis, $EXAMPLES examples per operation" >&2

args=(
    run "$BASE/openapi.json"
    --checks "$CHECKS"
    --phases examples,coverage,fuzzing
    --max-examples "$EXAMPLES"
    --request-timeout 60
    --workers 1
    --header "X-API-Key: $KEY"
    --generation-database none
    --no-color
)
[[ -n ${FUZZ_SEED:-} ]] && args+=(--seed "$FUZZ_SEED")
if [[ -n $REPORT_DIR ]]; then
    args+=(--report junit,ndjson --report-dir "$REPORT_DIR")
fi

start=$SECONDS
rc=0
# Not st's --max-time: with it, fuzzing repeats until the time is spent. The run is bounded
# by --max-examples; timeout only stops a run that hangs (SIGINT: st still prints a summary).
# st runs in the temporary folder: its .schemathesis/ and .hypothesis/ caches stay out of
# the repo.
(cd "$WORK" && timeout -s INT -k 15 "$MAX_TIME" "$BIN/st" "${args[@]}") || rc=$?
[[ $rc -eq 124 ]] && echo "fuzz: schemathesis stopped after ${MAX_TIME}s" >&2
echo "fuzz: schemathesis finished in $((SECONDS - start))s with exit status $rc" >&2
kill -0 "$SERVER_PID" 2>/dev/null || { echo "fuzz: the server died during the run" >&2; rc=1; }
exit "$rc"
