#!/usr/bin/env bash
# run_pair.sh DOMAIN BG_CMD... -- FG_CMD...
# Starts the background peer (the one that stays: publisher/server), then the foreground
# peer, whose exit status is the test's. Cleans up the background peer by PID.
set -u
domain=$1; shift
bg=(); while [ $# -gt 0 ] && [ "$1" != "--" ]; do bg+=("$1"); shift; done; shift
export ECE_DOMAIN_ID=$domain
"${bg[@]}" & bg_pid=$!
trap 'kill $bg_pid 2>/dev/null; wait $bg_pid 2>/dev/null' EXIT
"$@"; rc=$?
exit $rc
