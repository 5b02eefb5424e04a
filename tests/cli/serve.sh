#!/usr/bin/env bash
# pickplace serve from the command line: the URL it prints, 127.0.0.1 by default, the API and
# the page over HTTP, errors for a port in use, a bad web root and a bad task file.
source "$(dirname "$0")/lib.sh"

start_server() {  # start_server OUT ARGS...: starts serve, waits for its URL line
  local out=$1; shift
  "$PICKPLACE" serve "$@" >"$out" 2>"$out.err" &
  server_pid=$!
  for _ in $(seq 1 300); do
    grep -q 'http://' "$out" 2>/dev/null && return 0
    kill -0 "$server_pid" 2>/dev/null || return 1
    sleep 0.1
  done
  return 1
}
server_pid=""
trap 'if [ -n "$server_pid" ]; then kill "$server_pid" 2>/dev/null || true; fi; rm -rf "$WORK"' EXIT

check "serve --help names the options" bash -c '"$PICKPLACE" serve --help | grep -q -- "--web-root"'
check "serve starts on a free port" start_server "$WORK/out" --port 0
url=$(grep -o 'http://[^ ]*' "$WORK/out" | head -1)
check "it listens on 127.0.0.1 unless told" bash -c "[[ '$url' == http://127.0.0.1:* ]]"
port=${url##*:}; port=${port%/}

if command -v curl >/dev/null; then
  check "GET /api/robot has the joints" bash -c "curl -sf '${url}api/robot' | grep -q '\"joints\"'"
  check "POST /api/plan {} answers cycle_time_s" \
    bash -c "curl -sf -X POST -d '{}' '${url}api/plan' | grep -q '\"cycle_time_s\"'"
  check "POST /api/fk with a bad body is a JSON 400" \
    bash -c "[ \"\$(curl -s -o '$WORK/body' -w '%{http_code}' -X POST -d '{\"q\": 1}' '${url}api/fk')\" = 400 ] && grep -q '\"error\"' '$WORK/body'"
  check "GET / serves the page" bash -c "curl -sf '${url}' | grep -q 'pickplace studio'"
  check "paths cannot leave the bundle" \
    bash -c "[ \"\$(curl -s --path-as-is -o /dev/null -w '%{http_code}' '${url}../../etc/passwd')\" = 404 ]"
fi

expect_fail "a port in use is an error" "cannot listen on 127.0.0.1:$port" \
  "$PICKPLACE" serve --port "$port"
expect_fail "a missing web root is an error" "web-root" "$PICKPLACE" serve --port 0 --web-root "$WORK/nope"
printf 'objects: []\ntasks:\n  - pick: nothing\n' >"$WORK/bad.yaml"
expect_fail "an invalid task file is an error with its line" "bad.yaml:3" \
  "$PICKPLACE" serve --port 0 "$WORK/bad.yaml"

kill "$server_pid"
wait "$server_pid" 2>/dev/null || true
check "Ctrl-C/TERM stops it cleanly" grep -q "stopped" "$WORK/out"
server_pid=""
finish
