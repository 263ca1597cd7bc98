# SPDX-License-Identifier: Apache-2.0
# Helpers of the CLI test scripts (tests/cli/, sourced): a scratch folder $T removed on exit,
# failures counted in $fails, exit-code checks, JSON numbers and tolerances.
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
# expect_exit CODE CMD...: runs CMD (stdout to $T/out, stderr to $T/err) and checks its exit code.
expect_exit() {
  local want=$1; shift
  "$@" >"$T/out" 2>"$T/err"
  local got=$?
  [ "$got" = "$want" ] || fail "exit $got, wanted $want: $* ($(head -c 300 "$T/err"))"
}
# json_num FIELD: the number of "FIELD": in $T/out.
json_num() { sed -n "s/.*\"$1\":\(-\{0,1\}[0-9.eE+-]*\).*/\1/p" "$T/out"; }
# near A B TOL: |A - B| <= TOL.
near() { awk -v a="$1" -v b="$2" -v t="$3" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(d <= t) }'; }
