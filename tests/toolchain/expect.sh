#!/bin/sh
# expect.sh EXPECTED_STATUS PROGRAM [ARGS...]: runs PROGRAM and passes iff it exits with EXPECTED_STATUS
# (128 + N for death by signal N: SIGILL is 132).
want=$1; shift
"$@"
got=$?
echo "exit status $got (expected $want) from: $*"
[ "$got" -eq "$want" ]
