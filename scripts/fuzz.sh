#!/usr/bin/env bash
# Builds the libFuzzer targets of fuzz/ in build/fuzz (clang++-14, -fsanitize=fuzzer,address,undefined)
# and runs each for a bounded time. Fails (non-zero exit) when a target finds a crash, a leak or a
# sanitizer report; the reproducer is left in build/fuzz/artifacts/.
#   FUZZ_SECONDS=30 scripts/fuzz.sh          (seconds per target; default 30)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
SECONDS_PER_TARGET=${FUZZ_SECONDS:-30}
CXX=${FUZZ_CXX:-clang++-14}
OUT=build/fuzz
mkdir -p "$OUT/artifacts"
command -v "$CXX" >/dev/null || { echo "fuzz.sh: $CXX not found (Debian: clang-14, libclang-rt-14-dev)"; exit 1; }

LIB_SRCS=(src/common/log/*.cpp src/common/value.cpp src/common/value_codec.cpp src/common/clock.cpp)
FLAGS=(-std=c++17 -O1 -g -Iinclude -fno-omit-frame-pointer)
SAN=(-fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)

# The seed writer and every target are built side by side (each build is one compiler process), then
# the targets run side by side (one a core: each libFuzzer run is one process).
echo "=== fuzz: building into $OUT"
builds=()
"$CXX" "${FLAGS[@]}" fuzz/seed_log.cpp "${LIB_SRCS[@]}" -pthread -o "$OUT/seed_log" &
builds+=($!)
names=()
for src in fuzz/*_fuzz.cpp; do
  name=$(basename "$src" .cpp)
  "$CXX" "${FLAGS[@]}" "${SAN[@]}" "$src" "${LIB_SRCS[@]}" -pthread -o "$OUT/$name" &
  builds+=($!)
  mkdir -p "$OUT/corpus/$name"
  names+=("$name")
done
# Wait for every build, so that no compiler is left running when one of them fails.
build_failed=0
for pid in "${builds[@]}"; do
  wait "$pid" || build_failed=1
done
if [ "$build_failed" -ne 0 ]; then
  echo "fuzz.sh: a build failed (compiler output above)"
  exit 1
fi
rm -rf "$OUT/seeds" && mkdir -p "$OUT/seeds/log_reader_fuzz" "$OUT/seeds/log_codec_fuzz"
"$OUT/seed_log" "$OUT/seeds/log_reader_fuzz/raw.nklog" 0
"$OUT/seed_log" "$OUT/seeds/log_reader_fuzz/compressed.nklog" 1
cp "$OUT/seeds/log_reader_fuzz/raw.nklog" "$OUT/seeds/log_codec_fuzz/"

pids=()
for name in "${names[@]}"; do
  echo "=== fuzz: $name for ${SECONDS_PER_TARGET}s"
  "$OUT/$name" -max_total_time="$SECONDS_PER_TARGET" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$OUT/artifacts/$name-" "$OUT/corpus/$name" "$OUT/seeds/$name" >"$OUT/$name.log" 2>&1 &
  pids+=($!)
done
failed=0
for i in "${!names[@]}"; do
  name=${names[$i]}
  if ! wait "${pids[$i]}"; then
    echo "fuzz.sh: $name FAILED; tail of $OUT/$name.log:"
    tail -40 "$OUT/$name.log"
    failed=1
  else
    echo "=== fuzz: $name"
    grep -E "stat::number_of_executed_units|cov:" "$OUT/$name.log" | tail -2
  fi
done
exit $failed
