#!/usr/bin/env bash
# The variant suite's representative subset (test/host_sim/variants/variants.py --subset): one or
# two nearby values of each paper task's defining parameters at 10 ms and 1 ms, each asserting
# the outcome the change implies. `make variants` runs all of them.
set -u
default=build/host/bin/gcmsc-sim
[ -n "${TEST_LOG_DIR:-}" ] && default=${TEST_LOG_DIR%/test-logs}/host/bin/gcmsc-sim
bin=${GCMSC_SIM:-$default}
[ -x "$bin" ] || { echo "no gcmsc-sim binary"; echo "0 passed, 1 failed"; exit 1; }
exec python3 test/host_sim/variants/variants.py --subset -j "${TEST_JOBS:-2}" --bin "$bin"
