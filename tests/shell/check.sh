# Shared by the shell tests (sourced): a scratch folder and named checks.
#   . "$SRC/tests/shell/check.sh"; scratch NAME; check "what" command args...; exit $fail
# scratch sets T to a new folder, removed at exit unless KEEP is set; check runs the command
# and prints "ok: what" or "FAIL: what" (the test then exits 1).
fail=0
scratch() {
  T=$(mktemp -d "${TMPDIR:-/tmp}/flexmb_$1.XXXXXX")
  trap '[ -n "${KEEP:-}" ] || rm -rf "$T"' EXIT
}
check() { # what, command...
  what=$1
  shift
  if "$@"; then echo "ok: $what"; else echo "FAIL: $what"; fail=1; fi
}
