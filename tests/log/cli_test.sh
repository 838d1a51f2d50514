#!/usr/bin/env bash
# `naokit log` end to end on the real B-Human 2009 log: convert, info (text and JSON), extract, cut,
# and a damaged copy. Usage: cli_test.sh NAOKIT_BINARY DATA_DIR [EMULATOR...]
set -euo pipefail
tool=$1
data=$2
shift 2
naokit() { "${emu[@]}" "$tool" "$@"; }
emu=("$@")
log=$data/bhuman2009/logfile.log
[ -f "$log" ] || { echo "missing $log (NAOKIT_DATA_DIR)"; exit 1; }
tmp=$(mktemp -d /tmp/naokit-log-cli.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

naokit log convert "$log" --out "$tmp/b.nklog" 2>"$tmp/convert.err" || { cat "$tmp/convert.err"; fail convert; }
naokit log info "$tmp/b.nklog" --json >"$tmp/info.json"
grep -q '"name": "camera/bottom", "type": "frame", "camera": 1, "count": 160' "$tmp/info.json" || { cat "$tmp/info.json"; fail "160 frames"; }
grep -q '"name": "bhuman2009/JointData", "type": "value", "camera": 0, "count": 274' "$tmp/info.json" || fail "274 joint records"
grep -q '"damage": \[\]' "$tmp/info.json" || fail "no damage expected"
naokit log info "$tmp/b.nklog" | grep -q "damage: none" || fail "text info"

# Frames equal the decoded reference frames of the data set (first and last).
naokit log extract "$tmp/b.nklog" --out "$tmp/x" --raw --stream camera/bottom 2>/dev/null
raw=("$tmp/x"/*.yuyv)
refs=("$data"/bhuman2009/yuyv_640x240/*.yuyv)
[ "${#raw[@]}" = 160 ] || fail "160 raw frames extracted, got ${#raw[@]}"
for i in 0 1 80 159; do cmp "${raw[$i]}" "${refs[$i]}" || fail "frame $i differs from ${refs[$i]}"; done
[ "$(wc -l <"$tmp/x/camera_bottom.csv")" = 161 ] || fail "frame CSV rows"

# PNG and CSV for the sensor streams.
naokit log extract "$tmp/b.nklog" --out "$tmp/p" --stream fsr 2>/dev/null
[ "$(wc -l <"$tmp/p/fsr.csv")" -gt 100 ] || fail "fsr CSV"
# Cut the first 2 s.
naokit log cut "$tmp/b.nklog" --from +0 --to +2 --out "$tmp/c.nklog" 2>/dev/null
naokit log info "$tmp/c.nklog" --json >"$tmp/c.json"
grep -q '"damage": \[\]' "$tmp/c.json" || fail "cut log damaged"
n=$(grep -o '"name": "camera/bottom", "type": "frame", "camera": 1, "count": [0-9]*' "$tmp/c.json" | grep -o '[0-9]*$')
[ "$n" -gt 5 ] && [ "$n" -lt 160 ] || fail "cut kept $n frames"

# PNGs (from the cut log: PNG compression is slow under the emulator).
naokit log extract "$tmp/c.nklog" --out "$tmp/png" --stream camera/bottom 2>/dev/null
png=("$tmp/png"/*.png)
[ "${#png[@]}" = "$n" ] || fail "$n PNGs expected, got ${#png[@]}"
od -An -tx1 -N8 "${png[0]}" | grep -q "89 50 4e 47" || fail "PNG signature"

# A copy cut mid-chunk: damage reported with the offset, earlier chunks still read.
size=$(stat -c %s "$tmp/b.nklog")
head -c $((size - 1000)) "$tmp/b.nklog" >"$tmp/d.nklog"
naokit log info "$tmp/d.nklog" >"$tmp/d.txt"
grep -q "damage: 1 region" "$tmp/d.txt" || { cat "$tmp/d.txt"; fail "damage not reported"; }
grep -q "d.nklog: byte [0-9]*: cut chunk" "$tmp/d.txt" || fail "damage message"

# Bad input: a clear message and a non-zero exit.
if naokit log info "$log" 2>"$tmp/bad.err"; then fail "B-Human log accepted as a naokit log"; fi
grep -q "not a naokit log" "$tmp/bad.err" || fail "bad magic message"
echo "cli ok"
