#!/usr/bin/env bash
# The main job on the project's own input: make a log of rendered frames (`naovi render`, a LUT from
# `naovi lut calibrate` on them, `naokit log convert`), start the broker with examples/demo.conf (the
# example module, and the player replaying that log through NaoVi and the recorder), show from a
# second process what the modules published (`naokit memory list/get`, `naokit call`), stop the broker
# with SIGINT and show what the recorder wrote (`naokit log info`).
# Usage: scripts/demo.sh [BUILD_DIR]  (make demo). DEMO_INPUT=bhuman2009 replays the B-Human 2009 log
# of ../shared/data (converted with `naokit log convert`) instead of rendered frames.
set -euo pipefail
build=${1:-build/native}
root=$(cd "$(dirname "$0")/.." && pwd)
naokit="$build/tools/naokit/naokit"
broker="$build/tools/naokit-broker/naokit-broker"
naovi="$build/tools/naovi/naovi"
instance="demo-$$"
export NAOKIT_INSTANCE="$instance"
export NAOMO_MODEL_DIR="$root/data/robots"  # NaoVi's kinematics (used when a log has joint sensors)

"$naokit" version

log=$(mktemp /tmp/naokit-demo-XXXXXX.log)
work=$(mktemp -d /tmp/naokit-demo-XXXXXX)
pid=
cleanup() {
  if [ -n "$pid" ] && kill -0 "$pid" 2>/dev/null; then kill -TERM "$pid" 2>/dev/null || true; wait "$pid" 2>/dev/null || true; fi
  rm -f "$log"
  rm -rf "$work"
}
trap cleanup EXIT

# The replay's input: the project's own rendered frames (default), or the B-Human 2009 log.
input=${DEMO_INPUT:-rendered}
echo
if [ "$input" = bhuman2009 ]; then
  data=${NAOKIT_DATA_DIR:-$root/../shared/data}
  echo "== input: the B-Human 2009 log, converted: naokit log convert $data/bhuman2009/logfile.log"
  "$naokit" log convert "$data/bhuman2009/logfile.log" --out "$work/demo-input.nklog" 2>&1 | tail -1
  cp "$root/data/luts/field2009.lut" "$work/demo.lut"
elif [ -x "$naovi" ]; then
  echo "== input: 20 rendered frames (naovi render: 2009 field, ball, camera 0.5 m high, pitch 0.25 rad)"
  "$naovi" render --out "$work/render" --count 20 --seed 7 --pitch 0.25 --yaw 0 --camera-height 0.5
  mkdir "$work/frames"
  mv "$work"/render/frame_???.yuyv "$work/frames/"
  # All the frames: the ball is in view in only some of them, and a class that no calibration frame
  # shows is left empty (three frames without the ball gave a LUT without orange, and no ball).
  echo "== a LUT for them: naovi lut calibrate on all 20 (k-means seeded with the field colours)"
  "$naovi" lut calibrate --input "$work/frames" --out "$work/demo.lut" --quiet 2>&1 | tail -1
  echo "== naokit log convert: frames -> $work/demo-input.nklog"
  "$naokit" log convert "$work/frames" --out "$work/demo-input.nklog" 2>&1 | tail -1
else
  echo "== ($naovi is not built: no replay input, the replay modules will be left out)"
fi
cp "$root/examples/demo.conf" "$work/demo.conf"  # its relative paths point at the input next to it

echo
echo "== starting: naokit-broker --config examples/demo.conf --instance $instance"
modpath=()
for m in examples/hello_module modules/player modules/naovi modules/recorder modules/camera; do
  modpath+=(--module-path "$build/$m")
done
"$broker" --config "$work/demo.conf" --instance "$instance" "${modpath[@]}" 2>>"$log" &
pid=$!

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
if "$naokit" call --instance "$instance" --list 2>/dev/null | grep -qw naovi; then
  echo "== the replay: player -> Camera/<C>/Image + Camera/NewFrame -> NaoVi on the vision thread"
  sleep 1.5  # about 45 frames at the recorded 30 fps
  echo "player.info -> $("$naokit" call --instance "$instance" player info)"
  "$naokit" memory list --instance "$instance" | grep -E "^(NaoVi|Camera|Player|Recorder)/" || true
  for k in NaoVi/Top/Frames NaoVi/Top/FrameSequence NaoVi/Top/Horizon NaoVi/Top/FieldBoundary NaoVi/Top/Runs \
    NaoVi/Top/Blobs NaoVi/Top/TimeUs NaoVi/Top/Ball NaoVi/Top/DetectUs NaoVi/Top/PoseSource \
    Recorder/recorder/Records Recorder/recorder/Dropped; do
    if "$naokit" memory get "$k" --instance "$instance" >/dev/null 2>&1; then
      echo "$k = $("$naokit" memory get "$k" --instance "$instance")"
    fi
  done
  p=$("$naokit" memory get NaoVi/Top/Percepts --instance "$instance" 2>/dev/null || true)
  echo "NaoVi/Top/Percepts = ${p:0:400}..."
  frames=$("$naokit" memory get NaoVi/Top/Frames --instance "$instance" 2>/dev/null || \
    "$naokit" memory get NaoVi/Bottom/Frames --instance "$instance" 2>/dev/null || echo 0)
  if [ "${frames//[^0-9]/}" -gt 0 ] 2>/dev/null; then
    echo "NaoVi processed $frames frames of the replayed log"
  else
    echo "unexpected: NaoVi published no frame"; cat "$log"; exit 1
  fi
  echo "== stepping: player.setMode stepped; player.seekIndex 3; player.step 1"
  "$naokit" call --instance "$instance" player setMode stepped 1
  "$naokit" call --instance "$instance" player seekIndex 3
  "$naokit" call --instance "$instance" player step 1
  sleep 0.3
  echo "NaoVi/Top/FrameSequence = $("$naokit" memory get NaoVi/Top/FrameSequence --instance "$instance" 2>/dev/null || echo -)"
else
  echo "== (the replay modules are not running: see the broker's messages above)"
fi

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
if [ -f "$work/demo-recorded.nklog" ]; then
  echo
  echo "== what the recorder wrote: naokit log info demo-recorded.nklog"
  "$naokit" log info "$work/demo-recorded.nklog"
fi
exit "$rc"
