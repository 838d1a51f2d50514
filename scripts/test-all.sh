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
# counted NAME CMD...: runs a ctest step and keeps its "out of N" line for the totals.
passed=0
total_failed=0
counted() {
  local name=$1; shift
  local log="build/ctest-$name.log"
  mkdir -p build
  "$@" 2>&1 | tee "$log"
  local rc=${PIPESTATUS[0]}
  local line
  line=$(grep -E '^[0-9]+% tests passed, [0-9]+ tests failed out of [0-9]+' "$log" | tail -n 1)
  if [ -n "$line" ]; then
    local nfail ntotal
    nfail=$(sed -E 's/.* ([0-9]+) tests failed out of ([0-9]+).*/\1/' <<<"$line")
    ntotal=$(sed -E 's/.* ([0-9]+) tests failed out of ([0-9]+).*/\2/' <<<"$line")
    passed=$((passed + ntotal - nfail))
    total_failed=$((total_failed + nfail))
  elif [ "$rc" -ne 0 ]; then
    total_failed=$((total_failed + 1))  # the step failed before its tests ran
  fi
  return "$rc"
}
step "1. format check" make --no-print-directory format
step "2. native -Werror build" make --no-print-directory native
step "2. native tests" counted native make --no-print-directory test-native
step "3. ASan+UBSan build" make --no-print-directory asan
step "3. ASan+UBSan tests" counted asan make --no-print-directory test-asan
step "4. Geode cross build" make --no-print-directory geode
step "4. Geode tests (qemu)" counted geode make --no-print-directory test-geode
step "5. fuzz (log readers)" bash scripts/fuzz.sh
echo "=== summary"
printf '%s\n' "${summary[@]}"
echo "ctest, all three builds:"
echo "tests: $passed passed, $total_failed failed"
exit $failed
