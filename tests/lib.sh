# The common part of the shell tests (cli, sweep, tune and decide): sourced
# after `set -u` with the test's arguments, it sets qpole and src from them,
# makes and enters a scratch directory $work (removed on exit), and defines
# ok, bad, expect_error and finish.
#
#   source "$(dirname "$0")/lib.sh" "$@"    # QPOLE_BINARY SOURCE_DIR
qpole="$1"
src="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cd "$work" || exit 1
pass=0
fail=0

ok() { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL: $*"; }

# expect_error NAME PATTERN CMD...: exit 2, stderr matches PATTERN.
expect_error() {
  local name="$1" pattern="$2"
  shift 2
  "$@" >"$work/out" 2>"$work/err"
  local rc=$?
  if [[ $rc -ne 2 ]]; then bad "$name: exit $rc, want 2"; cat "$work/err"; return; fi
  if ! grep -qE -- "$pattern" "$work/err"; then
    bad "$name: stderr lacks /$pattern/:"; cat "$work/err"; return
  fi
  ok
}

# finish NAME: prints the count and exits non-zero on any failure.
finish() {
  echo "$1: $pass passed, $fail failed"
  [[ $fail -eq 0 ]]
}
