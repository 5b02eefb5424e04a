# Shared by the CLI tests: sourced, not run (the runner only runs tests/cli/*.sh that
# are tests; this file is skipped by name in tests/CMakeLists.txt).
set -euo pipefail
: "${PICKPLACE:?PICKPLACE must point at the pickplace binary}"
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
failures=0
check() {  # check DESCRIPTION COMMAND...: the command must succeed
  local what=$1; shift
  if "$@"; then echo "ok: $what"; else echo "FAIL: $what"; failures=$((failures + 1)); fi
}
expect_fail() {  # expect_fail DESCRIPTION PATTERN COMMAND...: must exit non-zero, stderr matching PATTERN
  local what=$1 pattern=$2; shift 2
  if "$@" >"$WORK/out" 2>"$WORK/err"; then
    echo "FAIL: $what (exit 0)"; failures=$((failures + 1)); return
  fi
  if grep -qE -- "$pattern" "$WORK/err"; then echo "ok: $what"; else
    echo "FAIL: $what: stderr was: $(cat "$WORK/err")"; failures=$((failures + 1)); fi
}
code_of() {  # code_of COMMAND...: prints its exit code; its stdout, stderr in $WORK/out, err
  set +e; "$@" >"$WORK/out" 2>"$WORK/err"; echo $?; set -e
}
expect_code() {  # expect_code DESCRIPTION CODE PATTERN COMMAND...: exit CODE, stderr matching
  local what=$1 code=$2 pattern=$3; shift 3
  local got; got=$(code_of "$@")
  if [ "$got" = "$code" ] && grep -qE -- "$pattern" "$WORK/err"; then echo "ok: $what"; else
    echo "FAIL: $what: exit $got (expected $code), stderr: $(head -c 600 "$WORK/err")"
    failures=$((failures + 1)); fi
}
finish() {
  if ((failures)); then echo "$failures check(s) failed"; exit 1; fi
  echo "all checks passed"
}
