#!/usr/bin/env bash
# Sets everything up (deploy/setup.sh) and runs the whole test suite with CTest.
# Extra arguments go to ctest, e.g. deploy/test.sh -L interop
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${ECE_BUILD_DIR:-$here/build}
"$here/deploy/setup.sh"
# The third-party checks (CTest mcap_third_party_reader, foxglove_schemas_match) run npm
# packages (@mcap/core, @foxglove/schemas: tests/node) on Node.js.
# NodeSource's nodejs package brings npm itself; Debian's needs the npm package beside it.
if [ "${ECE_SKIP_APT:-0}" != 1 ] && { ! command -v node >/dev/null || ! command -v npm >/dev/null; }; then
  sudo_cmd=""
  [ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  command -v node >/dev/null || DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y --no-install-recommends nodejs
  command -v npm >/dev/null || DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y --no-install-recommends npm
fi
# A failure here is not fatal: those tests then fail and say what is missing.
if command -v npm >/dev/null; then
  npm ci --prefix "$here/tests/node" --no-audit --no-fund --loglevel=error >/dev/null ||
    echo "test.sh: npm ci --prefix tests/node failed; the interop tests on Node.js will fail" >&2
else
  echo "test.sh: npm is missing; the interop tests on Node.js will fail" >&2
fi
# Leftover Fast DDS shared-memory segments of killed processes would only cost memory.
fastdds shm clean >/dev/null 2>&1 || true
cd "$build"
ctest --output-on-failure -j "${ECE_TEST_JOBS:-2}" "$@"
