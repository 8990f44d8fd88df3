#!/usr/bin/env bash
# `ece topic pub` input: 10 MB point clouds from --file and stdin reach a subscriber
# (of the other vendor for --file) with every byte intact; missing fields (floats included) are
# zero and --strict names the first missing one; bad JSON, a missing file and bad flags
# are refused with a clear message and the documented exit code.
# Usage: ece_cli_input_test.sh ECE ECE_CYCLONEDDS ECE_DEMO DOMAIN
set -u
ece=$1; ece_c=$2; demo=$3; export ECE_DOMAIN_ID=$4
tmp=$(mktemp -d); pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done; wait 2>/dev/null; rm -rf "$tmp"; }
trap cleanup EXIT
fail() { echo "FAIL: $*"; exit 1; }

# ece::msg::PointCloud JSON files: N points of x, y, z, intensity (float32, 16 bytes each).
make_cloud() {  # FILE N
  python3 - "$1" "$2" <<'PY'
import json, sys
n = int(sys.argv[2])
data = bytes((i * 7 + 3) % 251 for i in range(16 * n))
cloud = {"header": {"frame_id": "cli_test_camera"}, "height": 1, "width": n,
         "fields": [{"name": c, "offset": 4 * k, "datatype": 7, "count": 1} for k, c in enumerate("xyz")] +
                   [{"name": "intensity", "offset": 12, "datatype": 7, "count": 1}],
         "point_step": 16, "row_step": 16 * n, "is_dense": True}
with open(sys.argv[1], "w") as f:
    f.write(json.dumps(cloud)[:-1] + ',"data":[' + ",".join(map(str, data)) + "]}")
PY
}
check_cloud() {  # FILE N: one echoed sample with every byte
  python3 - "$1" "$2" <<'PY'
import sys, json
r = json.loads(open(sys.argv[1]).readline())
n = int(sys.argv[2])
assert r["header"]["frame_id"] == "cli_test_camera" and r["width"] == n, (r["header"], r["width"])
assert len(r["data"]) == 16 * n, len(r["data"])
assert r["data"] == [(i * 7 + 3) % 251 for i in range(16 * n)], "data differs"
PY
}
big=655360    # 10 MiB of points
real=300000   # 4.8 MB, the user's camera cloud
make_cloud "$tmp/cloud.json" $big
make_cloud "$tmp/cloud5.json" $real
[ "$(stat -c %s "$tmp/cloud.json")" -gt 30000000 ] || fail "cloud file too small"  # far over the 128 KiB argument limit

# ece/points is best effort: the cloud is repeated until the subscriber has one.
transfer() {  # WHAT N ECHO_TOOL STDIN PUB_TOOL PUB_ARGS...: echo gets one cloud of N points, every byte equal
  local what=$1 n=$2 echo_tool=$3 input=$4; shift 4
  "$echo_tool" topic echo ece/points --count 1 --timeout 90 --max-array 0 > "$tmp/echo.out" 2> "$tmp/echo.err" & local echo_pid=$!; pids+=($echo_pid)
  "$@" --count 20 --rate 2 --timeout 30 < "$input" 2> "$tmp/pub.err" & local pub_pid=$!; pids+=($pub_pid)
  wait $echo_pid || fail "$what: echo got no cloud: $(cat "$tmp/echo.err") / pub: $(cat "$tmp/pub.err")"
  kill $pub_pid 2>/dev/null
  check_cloud "$tmp/echo.out" $n || fail "$what: the echoed cloud differs"
}
# --file, Cyclone DDS publisher -> Fast DDS subscriber, 10 MB.
transfer "--file 10 MB" $big "$ece" /dev/null "$ece_c" topic pub ece/points --file "$tmp/cloud.json"
# stdin ('-'), Fast DDS -> Fast DDS, 10 MB; and --file -, Fast DDS -> Cyclone DDS, 4.8 MB
# (a best-effort 10 MB sample from Fast DDS does not reach a Cyclone reader with the
# loopback profile's socket buffers; that is the bus's limit, not the tool's).
transfer "- 10 MB" $big "$ece" "$tmp/cloud.json" "$ece" topic pub ece/points -
transfer "--file - 4.8 MB" $real "$ece_c" "$tmp/cloud5.json" "$ece" topic pub ece/points --file -

# Missing fields are zero, floats included (they were NaN: "alpha_deg is not finite").
"$ece_c" topic echo ece/grasp/request --count 1 --timeout 20 > "$tmp/grasp.out" 2> "$tmp/grasp.err" & echo_pid=$!; pids+=($echo_pid)
# Repeated until echo has it (see ece_cli_test.sh: the reader may match the writer late).
"$ece" topic pub ece/grasp/request '{"object_type":"tennis_ball_60g","end_effector":"rbo_hand2"}' \
  --count 200 --rate 10 --timeout 20 2> "$tmp/gpub.err" & pub_pid=$!; pids+=($pub_pid)
wait $echo_pid || fail "echo GraspRequest: $(cat "$tmp/grasp.err") / pub: $(cat "$tmp/gpub.err")"
kill $pub_pid 2>/dev/null
python3 - "$tmp/grasp.out" <<'PY' || fail "missing fields: $(cat "$tmp/grasp.out")"
import json, sys
r = json.loads(open(sys.argv[1]).readline())
assert r["object_type"] == "tennis_ball_60g"
for k in ("alpha_deg", "beta_deg", "min_probability"):
    assert r[k] == 0 and r[k] is not None, (k, r[k])
assert r["seed"] == 0 and r["check_motion"] is False and r["start_node"] == "" and r["mode"] == "SELECT_BEST", r
PY

# --strict wants every field and names the first missing one with its path.
"$ece" topic pub ece/grasp/request '{"object_type":"x"}' --strict --timeout 0 2> "$tmp/strict.err"
rc=$?; [ $rc = 1 ] || fail "--strict with missing fields: exit $rc"
grep -q "request: missing" "$tmp/strict.err" || fail "--strict error: $(cat "$tmp/strict.err")"
"$ece" topic pub ece/task/order '{"header":{"stamp":{"sec":1},"frame_id":""},"order_id":"o"}' --strict --timeout 0 2> "$tmp/strict2.err"
grep -q "header.stamp.nanosec: missing" "$tmp/strict2.err" || fail "--strict error: $(cat "$tmp/strict2.err")"
order='{"header":{"stamp":{"sec":1,"nanosec":0},"frame_id":""},"order_id":"o","object_type":"t","count":1,"source":"bin"'
"$ece" topic pub ece/task/order "$order}" --strict --timeout 0 2> "$tmp/strict2.err"
grep -q "destination: missing" "$tmp/strict2.err" || fail "--strict error: $(cat "$tmp/strict2.err")"
"$ece" topic pub ece/task/order "$order,\"destination\":\"tote\"}" --strict --timeout 0 2> "$tmp/strict2.err" \
  || fail "--strict refused a complete TaskOrder: $(cat "$tmp/strict2.err")"
"$ece" call ece/grasp/request '{"request":{}}' --strict --timeout 1 2> "$tmp/strict3.err"
rc=$?; [ $rc = 1 ] && grep -q "header: missing" "$tmp/strict3.err" || fail "call --strict: exit $rc: $(cat "$tmp/strict3.err")"

# Bad JSON (with its position), a missing file, a wrong field type: exit 1, reason named.
"$ece" topic pub ece/task/order '{"count": 4,}' --timeout 0 2> "$tmp/json.err"
rc=$?; [ $rc = 1 ] && grep -q "line 1, column 13" "$tmp/json.err" || fail "bad JSON: exit $rc: $(cat "$tmp/json.err")"
"$ece" topic pub ece/task/order --file "$tmp/no-such.json" --timeout 0 2> "$tmp/file.err"
rc=$?; [ $rc = 1 ] && grep -q "no-such.json" "$tmp/file.err" || fail "missing file: exit $rc: $(cat "$tmp/file.err")"
echo '{"count": "four"}' | "$ece" topic pub ece/task/order - --timeout 0 2> "$tmp/type.err"
rc=$?; [ $rc = 1 ] && grep -q "count: expected an integer, got string" "$tmp/type.err" || fail "wrong type: exit $rc: $(cat "$tmp/type.err")"

# Bad flags: exit 2 with the flag named, before any DDS traffic.
expect_usage() {  # DESCRIPTION NEEDLE ARGS...
  local what=$1 needle=$2; shift 2
  "$@" > /dev/null 2> "$tmp/usage.err"; local rc=$?
  [ $rc = 2 ] || fail "$what: exit $rc, expected 2: $(cat "$tmp/usage.err")"
  grep -q -- "$needle" "$tmp/usage.err" || fail "$what: message does not name $needle: $(cat "$tmp/usage.err")"
}
expect_usage "--rate 0" "--rate" "$ece" topic pub ece/heartbeat '{}' --rate 0
expect_usage "--rate nan" "--rate" "$ece" topic pub ece/heartbeat '{}' --rate nan
expect_usage "--rate inf" "--rate" "$ece" topic pub ece/heartbeat '{}' --rate inf
expect_usage "--count 0" "--count" "$ece" topic pub ece/heartbeat '{}' --count 0
expect_usage "--timeout -1" "--timeout" "$ece" call ece/plan/request '{}' --timeout -1
expect_usage "--duration 0" "--duration" "$ece" topic hz ece/heartbeat --duration 0
expect_usage "--domain 999" "--domain" "$ece" topic list --domain 999
expect_usage "JSON and --file" "exactly one" "$ece" topic pub ece/heartbeat '{}' --file "$tmp/cloud.json"
expect_usage "no value" "exactly one" "$ece" call ece/plan/request
expect_usage "ece_demo --timeout" "--timeout" "$demo" --timeout -5

# --domain on every tool, documented in the help.
"$ece" --help | grep -q -- "--domain" || fail "ece --help does not list --domain"
"$demo" --help > "$tmp/demo.help" || fail "ece_demo --help exit $?"
grep -q -- "--domain" "$tmp/demo.help" && grep -q "ECE_DOMAIN_ID" "$tmp/demo.help" || fail "ece_demo --help: $(cat "$tmp/demo.help")"
echo "ece tool input: 10 MB clouds from --file and stdin, zero defaults, --strict, bad input and flags: ok"
