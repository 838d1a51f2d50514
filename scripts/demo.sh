#!/usr/bin/env bash
# The main job on the project's own input: start the broker with the example module
# (examples/demo.conf), show its blackboard from a second process, call a bound method, then stop
# the broker with SIGINT and say what happened. Usage: scripts/demo.sh [BUILD_DIR]  (make demo)
set -euo pipefail
build=${1:-build/native}
root=$(cd "$(dirname "$0")/.." && pwd)
naokit="$build/tools/naokit/naokit"
broker="$build/tools/naokit-broker/naokit-broker"
instance="demo-$$"
export NAOKIT_INSTANCE="$instance"

"$naokit" version

log=$(mktemp /tmp/naokit-demo-XXXXXX.log)
echo
echo "== starting: naokit-broker --config examples/demo.conf --instance $instance"
"$broker" --config "$root/examples/demo.conf" --instance "$instance" \
  --module-path "$build/examples/hello_module" 2>>"$log" &
pid=$!
cleanup() {
  if kill -0 "$pid" 2>/dev/null; then kill -TERM "$pid" 2>/dev/null || true; wait "$pid" 2>/dev/null || true; fi
  rm -f "$log"
}
trap cleanup EXIT

# Up when its control socket answers (at most 10 s).
up=0
for _ in $(seq 100); do
  if "$naokit" call --instance "$instance" --list >/dev/null 2>&1; then up=1; break; fi
  if ! kill -0 "$pid" 2>/dev/null; then break; fi
  sleep 0.1
done
if [ "$up" != 1 ]; then
  echo "the broker did not come up:"; cat "$log"; exit 1
fi
cat "$log"
sleep 1.2  # let the threads publish their first timing figures (once a second)

echo
echo "== from a second process: the running modules and their methods"
"$naokit" call --instance "$instance" --list
"$naokit" call --instance "$instance" hello

echo
if "$naokit" --help 2>&1 | grep -qw memory; then
  echo "== the blackboard from a second process: naokit memory list / get"
  "$naokit" memory list --instance "$instance"
  echo "Hello/hello/Counter = $("$naokit" memory get Hello/hello/Counter --instance "$instance")"
  echo "Broker/Threads/motion/WakeLatencyP99Us = $("$naokit" memory get Broker/Threads/motion/WakeLatencyP99Us --instance "$instance")"
else
  echo "== (naokit memory is not built in this tree yet: blackboard listing skipped)"
fi

echo
echo "== naokit call: methods bound by the example module, run on its motion thread"
"$naokit" call --instance "$instance" hello greet --help
echo "hello.greet Nao      -> $("$naokit" call --instance "$instance" hello greet Nao)"
echo "hello.getCounter     -> $("$naokit" call --instance "$instance" hello getCounter)"
"$naokit" call --instance "$instance" hello setStep 100
sleep 0.2
echo "hello.setStep 100; hello.getCounter -> $("$naokit" call --instance "$instance" hello getCounter)"
echo "hello.getCounter bad -> (expected error)"
"$naokit" call --instance "$instance" hello getCounter extra 2>&1 || true

echo
echo "== stopping the broker with SIGINT"
: >"$log"
kill -INT "$pid"
rc=0
wait "$pid" || rc=$?
cat "$log"
echo "naokit-broker exited with status $rc (0: clean shutdown, modules stopped in reverse order)"
if [ "$("$naokit" call --instance "$instance" --list 2>/dev/null | wc -l)" != 0 ]; then
  echo "unexpected: the control socket still answers"; exit 1
fi
echo "its control socket and blackboard segment are gone"
exit "$rc"
