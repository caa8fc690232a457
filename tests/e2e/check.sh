# Sourced by the e2e shell tests: a scratch directory $tmp removed on exit,
# check "description" command... (prints ok/FAIL, counts failures), and
# finish (prints the count; fails the test if any check failed).
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failures=0
check() {
  local what=$1; shift
  if "$@"; then echo "ok: $what"; else echo "FAIL: $what"; failures=$((failures + 1)); fi
}
finish() {
  echo "$failures failure(s)"
  test "$failures" -eq 0
}
