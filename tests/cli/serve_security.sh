#!/usr/bin/env bash
# pickplace serve against issue 18's attacks, over real sockets (curl and bash's /dev/tcp):
# Range, Content-Length, pipelining, slow clients, body bombs, duplicate robot keys, a FIFO, path
# traversal; and what held: loopback by default, no file written, the body limit. Every wait is
# for a condition with a generous bound; "--max-time 8" stands for "before the 10 s read timeout
# the server had".
source "$(dirname "$0")/lib.sh"
command -v curl >/dev/null || { echo "skipped: no curl"; exit 0; }

server_pid=""
slow_pids=()
cleanup() {
  for pid in "${slow_pids[@]}"; do kill "$pid" 2>/dev/null || true; done
  if [ -n "$server_pid" ]; then kill "$server_pid" 2>/dev/null || true; fi
  rm -rf "$WORK"
}
trap cleanup EXIT
trap 'exit 1' INT TERM

# The server runs in an empty folder of its own: no request may write a file anywhere there.
mkdir -p "$WORK/cwd"
PICKPLACE=$(realpath "$PICKPLACE")
# At most 4 GB of address space: a server that lets a body bomb grow it fails here instead of
# taking the machine's memory (the alias bomb reached 3 GB, and 21 GB on a larger machine).
(cd "$WORK/cwd" && ulimit -v 4000000 && exec "$PICKPLACE" serve --port 0 >"$WORK/out" 2>"$WORK/err") &
server_pid=$!
for _ in $(seq 1 300); do
  grep -q 'http://' "$WORK/out" 2>/dev/null && break
  kill -0 "$server_pid" 2>/dev/null || break
  sleep 0.1
done
url=$(grep -o 'http://[^ ]*' "$WORK/out" | head -1)
port=${url##*:}; port=${port%/}
check "it listens on 127.0.0.1 unless told" bash -c "[[ '$url' == http://127.0.0.1:* ]]"

status() {  # status ARGS...: the HTTP status curl gets (body in $WORK/body)
  curl -s --max-time 60 -o "$WORK/body" -w '%{http_code}' "$@"
}
json='Content-Type: application/json'
yaml='Content-Type: text/yaml'
alive() { [ "$(status "${url}api/health")" = 200 ]; }
# --- Range: never past the body (was 4001 bytes of heap, and a 2^64 Content-Length).
check "Range on /api/health answers the whole 29-byte body" bash -c \
  "[ \"\$(curl -s -H 'Range: bytes=0-4000' '${url}api/health')\" = '$(curl -s "${url}api/health")' ]"
size=$(curl -s "${url}app.js" | wc -c)
check "Range past the end of app.js answers 200 and the file" bash -c \
  "[ \"\$(curl -s -o /dev/null -w '%{http_code} %{size_download}' -H 'Range: bytes=99999999-' '${url}app.js')\" = '200 $size' ]"

# --- Content-Length: refused at once (was: after the 10 s read timeout).
for length in 99999999999999999999999 4194305 -1; do
  check "Content-Length $length is refused at once" bash -c \
    "printf 'POST /api/plan HTTP/1.1\r\nContent-Length: $length\r\n\r\n' | timeout 8 bash -c 'exec 3<>/dev/tcp/127.0.0.1/$port; cat >&3; head -1 <&3' | grep -qE 'HTTP/1.1 (413|400)'"
done
check "the 4 MiB body limit holds" bash -c \
  "head -c 4194305 /dev/zero | tr '\\0' ' ' >'$WORK/big'; [ \"\$(curl -s -o /dev/null -w '%{http_code}' --data-binary @'$WORK/big' '${url}api/fk')\" = 413 ]"
check "a 20 kB form-encoded body is read (not 413)" bash -c \
  "[ \"\$(curl -s -o /dev/null -w '%{http_code}' -d \"\$(head -c 20000 /dev/zero | tr '\\0' a)\" '${url}api/fk')\" = 400 ]"

# --- Pipelining: three requests in one write, three answers (was: one).
pipelined='GET /api/health HTTP/1.1\r\nHost: t\r\n\r\nGET /api/robots HTTP/1.1\r\nHost: t\r\n\r\nGET /api/health HTTP/1.1\r\nHost: t\r\nConnection: close\r\n\r\n'
check "three pipelined requests get three answers" bash -c \
  "[ \"\$( (exec 3<>/dev/tcp/127.0.0.1/$port; printf '$pipelined' >&3; timeout 8 cat <&3) | grep -o 'HTTP/1.1 200' | wc -l)\" = 3 ]"

# --- Slow clients: eight connections trickling header lines do not hold the workers.
for _ in 1 2 3 4 5 6 7 8; do
  (
    exec 3<>"/dev/tcp/127.0.0.1/$port"
    printf 'GET /api/health HTTP/1.1\r\n' >&3
    while printf 'X-Slow: 1\r\n' >&3 2>/dev/null; do sleep 0.5; done
  ) 2>/dev/null &
  slow_pids+=($!)
done
check "/api/health answers while slow clients hold connections" \
  curl -sf --max-time 8 -o /dev/null "${url}api/health"
for pid in "${slow_pids[@]}"; do kill "$pid" 2>/dev/null || true; done
slow_pids=()

# --- Body bombs: refused with 413, the server stays up and small.
nest() {  # nest N OPEN CLOSE: OPEN N times, 1, CLOSE N times
  printf "$2%.0s" $(seq "$1"); printf 1; printf "$3%.0s" $(seq "$1")
}
nest 100000 '{"a":' '}' >"$WORK/deep.json"
check "a 100 000 deep JSON body is refused with 413" bash -c \
  "[ \"\$(curl -s --max-time 60 -o /dev/null -w '%{http_code}' -H '$json' --data-binary @'$WORK/deep.json' '${url}api/task/yaml')\" = 413 ]"
check "... and the server is still up" alive
nest 10000 '[' ']' | sed 's/^/{"a": /; s/$/}/' >"$WORK/deep10k.json"
check "10 000 deep on /api/task/yaml: 413 with a short answer" bash -c \
  "[ \"\$(curl -s --max-time 60 -o '$WORK/deep.out' -w '%{http_code}' -H '$json' --data-binary @'$WORK/deep10k.json' '${url}api/task/yaml')\" = 413 ] && [ \$(wc -c <'$WORK/deep.out') -lt 1000 ]"
{
  echo 'a: &a ["lol","lol","lol","lol","lol","lol","lol","lol","lol"]'
  prev=a
  for c in b c d e f g h i; do
    echo "$c: &$c [*$prev,*$prev,*$prev,*$prev,*$prev,*$prev,*$prev,*$prev,*$prev]"
    prev=$c
  done
} >"$WORK/bomb.yaml"
check "a YAML alias bomb to /api/task/parse is refused with 413" bash -c \
  "[ \"\$(curl -s --max-time 60 -o /dev/null -w '%{http_code}' -H '$yaml' --data-binary @'$WORK/bomb.yaml' '${url}api/task/parse')\" = 413 ]"
check "... and the server is still up" alive
check "... and has not grown past 500 MB" bash -c \
  "[ \$(awk '/VmHWM/ {print \$2}' /proc/$server_pid/status) -lt 500000 ]"
check "1e400 is a 400 naming the field" bash -c \
  "[ \"\$(curl -s --max-time 60 -o '$WORK/e.out' -w '%{http_code}' -H '$json' -d '{\"q\": [0, 1e400, 0, 0, 0, 0]}' '${url}api/fk')\" = 400 ] && grep -q 'q\[1\]' '$WORK/e.out'"

# --- Files: a request never makes the server open one.
printf 'a private first line\n' >"$WORK/private.yaml"
printf 'robot: %s\nrobot: seed6r\n' "$WORK/private.yaml" >"$WORK/dup.yaml"
for route in plan plan/csv simulate task/parse; do
  check "a duplicate robot key on /api/$route is refused and quotes no file" bash -c \
    "[ \"\$(curl -s --max-time 60 -o '$WORK/dup.out' -w '%{http_code}' -H '$yaml' --data-binary @'$WORK/dup.yaml' '${url}api/$route')\" = 400 ] && ! grep -q private '$WORK/dup.out'"
done
mkfifo "$WORK/robot.yaml"
for _ in 1 2 3 4 5; do
  curl -s --max-time 60 -o /dev/null -H "$yaml" --data-binary "robot: $WORK/robot.yaml
robot: seed6r" "${url}api/plan" &
done
wait_fifo_clients=$(jobs -p)
check "requests naming a FIFO do not block the workers" \
  curl -sf --max-time 8 -o /dev/null "${url}api/health"
for pid in $wait_fifo_clients; do
  [ "$pid" = "$server_pid" ] || wait "$pid" 2>/dev/null || true
done

# --- Path traversal on static files: every variant is a 404.
traversals=(
  '../etc/passwd' '../../etc/passwd' '../../../../../../etc/passwd' '..%2fetc%2fpasswd'
  '%2e%2e/etc/passwd' '%2e%2e%2fetc%2fpasswd' '%2E%2E/%2E%2E/etc/passwd' '.%2e/etc/passwd'
  '%2e./etc/passwd' '..%252f..%252fetc%252fpasswd' '%252e%252e/etc/passwd' '..\\etc\\passwd'
  '..%5cetc%5cpasswd' '%2e%2e%5cetc%5cpasswd' '....//....//etc/passwd' '..;/etc/passwd'
  '/etc/passwd' '//etc/passwd' '///etc/passwd' 'a/../../etc/passwd' 'a/b/../../../etc/passwd'
  './../etc/passwd' '.././.././etc/passwd' '%00../etc/passwd' '..%00/etc/passwd'
  'index.html%00.js' '..%c0%afetc%c0%afpasswd' '..%c1%9cetc%c1%9cpasswd' '%c0%ae%c0%ae/etc/passwd'
  'C:/Windows/win.ini' 'c:%5cwindows%5cwin.ini' 'file:///etc/passwd' '%u002e%u002e/etc/passwd'
  '..%u2215etc%u2215passwd' '.../etc/passwd' '..../etc/passwd' '%2e%2e%2f%2e%2e%2fetc/shadow'
  'proc/self/environ' '../proc/self/environ' '%2e%2e/proc/self/cmdline' '..%2f..%2fproc%2fself%2fmaps'
  '.git/config'
)
bad=0
for path in "${traversals[@]}"; do
  code=$(curl -s --path-as-is -o "$WORK/t.out" -w '%{http_code}' "${url}${path}")
  if [ "$code" != 404 ] || grep -q 'root:' "$WORK/t.out"; then echo "  $path -> $code"; bad=$((bad + 1)); fi
done
check "${#traversals[@]} path traversal variants are all 404" [ "$bad" = 0 ]

check "no request wrote a file" bash -c "[ -z \"\$(ls -A '$WORK/cwd')\" ]"
check "the server is still up at the end" alive

kill "$server_pid"
wait "$server_pid" 2>/dev/null || true
server_pid=""
finish
