#!/usr/bin/env bash
# `ece call` against a real motion planner process of the other vendor: a request the
# planner rejects at once ("invalid request: ..."), then one it solves; each reply is one
# JSON line carrying our request id. Then the time-out exit code with no server.
# Usage: ece_call_test.sh ECE MOTION_PLANNER DOMAIN
set -u
ece=$1; planner=$2; domain=$3
tmp=$(mktemp -d); pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done; wait 2>/dev/null; rm -rf "$tmp"; }
trap cleanup EXIT
fail() { echo "FAIL: $*"; [ -f "$tmp/planner.log" ] && tail -20 "$tmp/planner.log"; exit 1; }

# With no server the call times out: exit 3, the topic and the timeout named.
"$ece" call ece/plan/request '{"scene":"grasping-pomdp"}' --timeout 1 --domain "$domain" > "$tmp/none.out" 2> "$tmp/none.err"
rc=$?
[ $rc = 3 ] || fail "no server: exit $rc, expected 3: $(cat "$tmp/none.err")"
grep -q "ece/plan/request" "$tmp/none.err" && grep -q "within 1 s" "$tmp/none.err" || fail "time-out message: $(cat "$tmp/none.err")"
[ -s "$tmp/none.out" ] && fail "time-out printed a reply: $(cat "$tmp/none.out")"

"$planner" --domain "$domain" > "$tmp/planner.log" 2>&1 & pids+=($!)

# Rejected at once: an unknown planner (the grasp planner test's connection check).
"$ece" call ece/plan/request '{"scene":"grasping-pomdp","planner":"connection_check","particles":20,"time_limit":15}' \
  --timeout 30 --domain "$domain" > "$tmp/bad.out" 2> "$tmp/bad.err" || fail "call (rejected request) exit $?: $(cat "$tmp/bad.err")"
python3 - "$tmp/bad.out" <<'PY' || fail "rejected reply: $(head -c 2000 "$tmp/bad.out")"
import json, sys
lines = open(sys.argv[1]).read().splitlines()
assert len(lines) == 1, f"{len(lines)} lines"
r = json.loads(lines[0])
assert r["request"]["sequence_number"] == 1, r["request"]
assert r["request"]["client_id"].startswith("ece-cli-"), r["request"]
assert r["success"] is False and r["error"].startswith("invalid request:"), (r["success"], r["error"])
PY

# Solved: grasping-pomdp by name with ceet_b (well under a second); the request comes
# from stdin and the policy's arrays are printed in full.
echo '{"scene":"grasping-pomdp","planner":"ceet_b","particles":20,"time_limit":15,"seed":3}' |
  "$ece" call ece/plan/request - --timeout 60 --domain "$domain" > "$tmp/ok.out" 2> "$tmp/ok.err" || fail "call (plan) exit $?: $(cat "$tmp/ok.err")"
python3 - "$tmp/ok.out" <<'PY' || fail "plan reply: $(head -c 2000 "$tmp/ok.out")"
import json, sys
r = json.loads(open(sys.argv[1]).read())
assert r["request"]["sequence_number"] == 1 and r["request"]["client_id"].startswith("ece-cli-"), r["request"]
assert r["success"] is True, r["error"]
nodes = r["policy"]["nodes"]
assert len(nodes) >= 2, len(nodes)
q = nodes[0]["belief"]["mean"]["q"]
assert isinstance(q, list) and all(isinstance(x, (int, float)) for x in q), q
PY

# A request type without the field the tool fills is refused; so is a topic with no pair.
"$ece" call ece/task/order '{}' --timeout 1 --domain "$domain" 2> "$tmp/nopair.err"
[ $? = 1 ] && grep -q "not a request topic" "$tmp/nopair.err" || fail "no reply pair: $(cat "$tmp/nopair.err")"
echo "ece call: time-out, rejected request and plan round trips: ok"
