#!/usr/bin/env bash
# Every test, in four parts; fails if any part fails, and prints the wall time of each step.
set -uo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
summary=()
failed=0
step() {
  local name=$1; shift
  local t0=$SECONDS
  echo "=== $name: $*"
  if "$@"; then
    summary+=("$(printf '%-28s ok     %4ds' "$name" $((SECONDS - t0)))")
  else
    summary+=("$(printf '%-28s FAILED %4ds' "$name" $((SECONDS - t0)))")
    failed=1
  fi
}
step "1. format check" make --no-print-directory format
step "2. native -Werror build" make --no-print-directory native
step "2. native tests" make --no-print-directory test-native
step "3. ASan+UBSan build" make --no-print-directory asan
step "3. ASan+UBSan tests" make --no-print-directory test-asan
step "4. Geode cross build" make --no-print-directory geode
step "4. Geode tests (qemu)" make --no-print-directory test-geode
step "5. fuzz (log readers)" bash scripts/fuzz.sh
echo "=== summary"
printf '%s\n' "${summary[@]}"
exit $failed
