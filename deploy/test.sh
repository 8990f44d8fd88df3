#!/usr/bin/env bash
# Sets everything up (deploy/setup.sh) and runs the whole test suite with CTest.
# Extra arguments go to ctest, e.g. deploy/test.sh -L interop
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${ECE_BUILD_DIR:-$here/build}
"$here/deploy/setup.sh"
# Leftover Fast DDS shared-memory segments of killed processes would only cost memory.
fastdds shm clean >/dev/null 2>&1 || true
cd "$build"
ctest --output-on-failure -j "${ECE_TEST_JOBS:-2}" "$@"
