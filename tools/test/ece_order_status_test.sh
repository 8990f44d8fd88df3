#!/usr/bin/env bash
# `ece order pick` and `ece status` exit codes: bad flags (2), no task manager (3), an order
# the task manager refuses (4, reason on stderr and in the status line), an accepted order
# that fails later (order 0, status 4), and a status stream that ends in TASK_DONE (0),
# followed across vendors. The task manager is the other vendor's build.
# Usage: ece_order_status_test.sh ECE ECE_OTHER_VENDOR TASK_MANAGER DOMAIN
set -u
ece=$1; ece2=$2; tm=$3; domain=$4
tmp=$(mktemp -d); pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done; wait 2>/dev/null; rm -rf "$tmp"; }
trap cleanup EXIT
fail() { echo "FAIL: $*"; [ -f "$tmp/tm.log" ] && tail -20 "$tmp/tm.log"; exit 1; }
d=(--domain "$domain")

# Bad flags: 2.
"$ece" order pick --object tennis_ball_60g "${d[@]}" 2> "$tmp/e"; rc=$?
[ $rc = 2 ] || fail "missing --count: exit $rc"
"$ece" order pick --object tennis_ball_60g --count 0 "${d[@]}" 2> "$tmp/e"; rc=$?
[ $rc = 2 ] || fail "--count 0: exit $rc"
"$ece" status --timeout -1 "${d[@]}" 2> "$tmp/e"; rc=$?
[ $rc = 2 ] || fail "status --timeout -1: exit $rc"

# No task manager: 3, naming the topic.
"$ece" order pick --object tennis_ball_60g --count 1 --timeout 1 "${d[@]}" > "$tmp/o" 2> "$tmp/e"; rc=$?
[ $rc = 3 ] || fail "no task manager: exit $rc: $(cat "$tmp/e")"
grep -q "ece/task/order within 1 s" "$tmp/e" || fail "no task manager message: $(cat "$tmp/e")"
[ -s "$tmp/o" ] && fail "printed an id without a task manager"
"$ece" status --order-id nothing --timeout 1 "${d[@]}" 2> "$tmp/e"; rc=$?
[ $rc = 3 ] || fail "status without a task manager: exit $rc"

# A status stream that ends in TASK_DONE: one line per change (the repeat is not a change), 0.
"$ece2" status --order-id x --timeout 20 "${d[@]}" > "$tmp/s" 2> "$tmp/se" & sp=$!
sleep 1.5
for st in '{"order_id":"x","state":"TASK_DETECT","count":4,"picked":1,"attempts":2,"detail":"attempt 3: waiting"}' \
          '{"order_id":"other","state":"TASK_FAILED","detail":"refused: busy"}' \
          '{"order_id":"x","state":"TASK_DETECT","count":4,"picked":1,"attempts":2,"detail":"attempt 3: waiting"}' \
          '{"order_id":"x","state":"TASK_DONE","count":4,"picked":4,"attempts":5,"detail":"done: picked 4"}'; do
  # Three copies: a repeat is not a change, and the writer lives longer for a late reader.
  "$ece" topic pub ece/task/status "$st" --count 3 --rate 10 "${d[@]}" 2> /dev/null || fail "pub $st"
done
wait $sp; rc=$?
[ $rc = 0 ] || fail "status of a done order: exit $rc: $(cat "$tmp/se")"
printf 'x TASK_DETECT picked 1/4 attempts 2: attempt 3: waiting\nx TASK_DONE picked 4/4 attempts 5: done: picked 4\n' > "$tmp/want"
diff "$tmp/want" "$tmp/s" || fail "status lines"

"$tm" --domain "$domain" --set timeouts.detect_s=2 > "$tmp/tm.log" 2>&1 & pids+=($!)

# Refused: 4, the id on stdout, the reason on stderr.
"$ece" order pick --object banana --count 1 --order-id bad --timeout 20 "${d[@]}" > "$tmp/o" 2> "$tmp/e"; rc=$?
[ $rc = 4 ] || fail "refused order: exit $rc: $(cat "$tmp/e")"
[ "$(cat "$tmp/o")" = bad ] || fail "refused order printed: $(cat "$tmp/o")"
grep -q 'bad TASK_FAILED picked 0/1 attempts 0: refused: object_type "banana" is not in the object catalog' "$tmp/e" ||
  fail "refusal: $(cat "$tmp/e")"
"$ece2" status --order-id bad --timeout 10 "${d[@]}" > "$tmp/s" 2> "$tmp/se"; rc=$?
[ $rc = 4 ] || fail "status of a refused order: exit $rc: $(cat "$tmp/se")"
grep -q "refused: object_type" "$tmp/s" || fail "refused status line: $(cat "$tmp/s")"

# Accepted (0, a generated id), then it fails: no perception within detect_s = 2 s -> status 4.
"$ece" order pick --object tennis_ball_60g --count 2 --timeout 20 "${d[@]}" > "$tmp/o" 2> "$tmp/e"; rc=$?
[ $rc = 0 ] || fail "accepted order: exit $rc: $(cat "$tmp/e")"
id=$(cat "$tmp/o")
case "$id" in order-*) ;; *) fail "generated id: '$id'";; esac
"$ece" status --timeout 20 "${d[@]}" > "$tmp/s" 2> "$tmp/se"; rc=$?
[ $rc = 4 ] || fail "status of the failing order: exit $rc: $(cat "$tmp/s" "$tmp/se")"
grep -q "^$id TASK_DETECT picked 0/2 attempts 0: attempt 1; waiting for a new ECE graph" "$tmp/s" ||
  grep -q "^$id TASK_FAILED" "$tmp/s" || fail "status lines of $id: $(cat "$tmp/s")"
tail -1 "$tmp/s" | grep -q "^$id TASK_FAILED picked 0/2 attempts 0: no ECE graph newer than the last scene change within timeouts.detect_s = 2 s" ||
  fail "last status line: $(cat "$tmp/s")"
echo "ece order / ece status: flags, no task manager, refused, accepted-then-failed, done: ok"
