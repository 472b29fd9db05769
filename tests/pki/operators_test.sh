#!/usr/bin/env bash
# scripts/pki refuses every malformed --operators NAME:ROLE,... list with its reason and
# writes nothing: each case is a hostile value and the exact error it must give.
set -uo pipefail
pki="$(cd "$(dirname "$0")/../.." && pwd)/scripts/pki"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
failed=0
check() {
  local value="$1" expected="$2" out rc
  out="$("$pki" "$work/pki" --operators "$value" 2>&1)"
  rc=$?
  if [ "$rc" -ne 2 ] || [ "$out" != "$expected" ]; then
    echo "FAIL: --operators $(printf '%q' "$value"): status $rc, said: $out"
    echo "      expected: $expected"
    failed=1
  elif [ -e "$work/pki" ]; then
    echo "FAIL: --operators $(printf '%q' "$value") was refused but wrote $work/pki"
    failed=1
  fi
}
name_rule="(letters, digits, '_' and '-', starting with a letter, at most 64 characters)"
long="$(printf 'a%.0s' {1..65})"
# A newline once hid every entry after it from the checks (and the operators were left out).
check $'ana:observer\nb@d:x' "pki: --operators must be one line (got 'ana:observer\\nb@d:x')"
check $'ana:observer\r' "pki: --operators must be one line (got 'ana:observer\\r')"
check 'ana:observer,' "pki: --operators needs NAME:ROLE (got '')"
check 'ana:observer,,ben:fixturer' "pki: --operators needs NAME:ROLE (got '')"
check 'ana' "pki: --operators needs NAME:ROLE (got 'ana')"
check ':observer' "pki: '' is not a valid name $name_rule"
check 'ana:' "pki: unknown role '' for 'ana' (roles: observer, fixturer, supervisor)"
check 'ana:root' "pki: unknown role 'root' for 'ana' (roles: observer, fixturer, supervisor)"
check 'ana:observer:x' "pki: unknown role 'observer:x' for 'ana' (roles: observer, fixturer, supervisor)"
check 'jig-planner:observer' "pki: operator name 'jig-planner' is taken by the services (jig-...)"
check 'ana:observer,ana:fixturer' "pki: operator 'ana' is named twice"
check "$long:observer" "pki: '$long' is not a valid name $name_rule"
check '*:observer' "pki: '*' is not a valid name $name_rule"
check ' ana:observer' "pki: ' ana' is not a valid name $name_rule"
check '../x:observer' "pki: '../x' is not a valid name $name_rule"
check '$(id):observer' "pki: '\$(id)' is not a valid name $name_rule"
[ "$failed" = 0 ] && echo "every hostile operator list was refused"
exit "$failed"
