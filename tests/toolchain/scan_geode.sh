#!/bin/sh
# scan_geode.sh OBJDUMP FILE...: fails if any FILE contains an instruction the Geode LX cannot run
# that qemu would not catch: SSE (xmm registers) or the multi-byte NOP (nopl/nopw, opcode 0f 1f).
objdump=$1; shift
bad=0
for f in "$@"; do
  hits=$("$objdump" -d --no-show-raw-insn "$f" | grep -E '%xmm|[[:space:]]nop[lw][[:space:]]' | head -5)
  if [ -n "$hits" ]; then
    echo "$f: instructions the Geode lacks:"; echo "$hits"; bad=1
  else
    echo "$f: clean"
  fi
done
exit $bad
