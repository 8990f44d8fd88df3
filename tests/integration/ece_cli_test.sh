#!/usr/bin/env bash
# The `ece` tool across vendors: pub (Fast DDS build) -> echo (Cyclone DDS build) decodes
# every field as JSON; list shows the writer with its type and vendor; bad JSON is refused
# naming the field. Usage: ece_cli_test.sh ECE ECE_CYCLONEDDS DOMAIN
set -u
ece=$1; ece_c=$2; export ECE_DOMAIN_ID=$3
tmp=$(mktemp -d); pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done; wait 2>/dev/null; rm -rf "$tmp"; }
trap cleanup EXIT
fail() { echo "FAIL: $*"; exit 1; }

# pub repeats the order until echo has two: a writer that has matched echo's reader cannot
# tell whether the Cyclone reader has matched it yet, and a volatile reader drops what a writer
# it has not discovered sent (0 of 5 samples once in CI on a loaded machine).
"$ece_c" topic echo ece/task/order --count 2 --timeout 30 > "$tmp/echo.out" 2> "$tmp/echo.err" & echo_pid=$!; pids+=($echo_pid)
"$ece" topic pub ece/task/order '{"order_id":"o-17","object_type":"tennis_ball","count":4,"source":"bin"}' \
  --count 300 --rate 10 --timeout 30 2> "$tmp/pub.err" & pub_pid=$!; pids+=($pub_pid)
wait $echo_pid || fail "echo did not get 2 samples: $(cat "$tmp/echo.err") / pub: $(cat "$tmp/pub.err")"
kill $pub_pid 2>/dev/null
[ "$(grep -c '"order_id":"o-17"' "$tmp/echo.out")" = 2 ] || fail "echo output: $(cat "$tmp/echo.out")"
grep -q '"count":4' "$tmp/echo.out" && grep -q '"object_type":"tennis_ball"' "$tmp/echo.out" && grep -q '"destination":""' "$tmp/echo.out" \
  || fail "fields missing: $(cat "$tmp/echo.out")"

"$ece" topic pub ece/task/order '{"count":"four"}' --timeout 1 2> "$tmp/bad.err" && fail "bad JSON accepted"
grep -q "count" "$tmp/bad.err" || fail "error does not name the field: $(cat "$tmp/bad.err")"
"$ece" topic pub ece/no/such/topic '{}' --timeout 1 2> "$tmp/unknown.err" && fail "unknown topic accepted"
grep -q "pass --type" "$tmp/unknown.err" || fail "unknown topic error: $(cat "$tmp/unknown.err")"

"$ece" topic pub ece/heartbeat '{"process":"cli-test"}' --count 100 --rate 20 --timeout 0.1 2>/dev/null & pids+=($!)
sleep 1
"$ece_c" topic list --wait 2 > "$tmp/list.out" || fail "list failed"
grep -E '^ece/heartbeat +ece::msg::Heartbeat +writers=1 .*vendors=fastdds' "$tmp/list.out" >/dev/null || fail "list: $(cat "$tmp/list.out")"
"$ece" topic hz ece/heartbeat --duration 2 > "$tmp/hz.out"
rate=$(tail -1 "$tmp/hz.out" | sed -E 's/.*"rate_hz":([0-9]+).*/\1/')
[ "$rate" -ge 10 ] && [ "$rate" -le 30 ] || fail "hz rate $rate: $(cat "$tmp/hz.out")"
echo "ece tool: pub/echo across vendors, list, hz, bad input: ok"
