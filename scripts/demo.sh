#!/usr/bin/env bash
# The main job on the project's own input. It grows with the project: today it prints what was
# built and runs the joint and colour code on values it generates.
set -euo pipefail
build=${1:-build/native}
"$build/tools/naokit/naokit" version
