#!/usr/bin/env bash
# `ece picture`: bad flags (2), a missing output folder (1), nothing on the bus (3, naming
# what did not come), and a picture from a cloud, a graph and a grasp plan published by the
# other vendor's `ece topic pub` (0, the path on stdout, a PNG of the cloud's size; a failed
# plan before the successful one is skipped).
# Usage: ece_picture_test.sh ECE ECE_OTHER_VENDOR DOMAIN
set -u
ece=$1; ece2=$2; domain=$3
tmp=$(mktemp -d); pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done; wait 2>/dev/null; rm -rf "$tmp"; }
trap cleanup EXIT
fail() { echo "FAIL: $*"; exit 1; }
d=(--domain "$domain")

# Bad flags: 2.
"$ece" picture "${d[@]}" 2> "$tmp/e"; rc=$?
[ $rc = 2 ] || fail "missing --out: exit $rc"
"$ece" picture --out "$tmp/p.jpg" "${d[@]}" 2> "$tmp/e"; rc=$?
[ $rc = 2 ] || fail "--out p.jpg: exit $rc"
"$ece" picture --out "$tmp/p.png" --camera 1 2 3 "${d[@]}" 2> "$tmp/e"; rc=$?
[ $rc = 2 ] || fail "--camera with 3 numbers: exit $rc"
"$ece" picture --out "$tmp/p.png" --camera 0 0 1 0 0 1 "${d[@]}" 2> "$tmp/e"; rc=$?
[ $rc = 2 ] || fail "--camera eye == target: exit $rc"
grep -q "the eye is the target" "$tmp/e" || fail "eye == target message: $(cat "$tmp/e")"
"$ece" picture --out "$tmp/p.png" --timeout -1 "${d[@]}" 2> "$tmp/e"; rc=$?
[ $rc = 2 ] || fail "--timeout -1: exit $rc"

# No folder for the file: 1, before waiting.
"$ece" picture --out "$tmp/nowhere/p.png" "${d[@]}" 2> "$tmp/e"; rc=$?
[ $rc = 1 ] || fail "missing folder: exit $rc"
grep -q "folder '$tmp/nowhere' does not exist" "$tmp/e" || fail "missing folder message: $(cat "$tmp/e")"

# Nothing on the bus: 3, naming the three topics.
"$ece" picture --out "$tmp/p.png" --timeout 1 "${d[@]}" > "$tmp/o" 2> "$tmp/e"; rc=$?
[ $rc = 3 ] || fail "nothing published: exit $rc: $(cat "$tmp/e")"
grep -q "no successful grasp plan on ece/grasp/reply, no point cloud on ece/points, no ECE graph on ece/ece_graph within 1 s" \
  "$tmp/e" || fail "timeout message: $(cat "$tmp/e")"
[ -e "$tmp/p.png" ] && fail "wrote a picture without input"

# A 40 x 30 organized cloud of the floor 1 m below a camera looking straight down
# (fx = fy = 40 px), a graph with that floor as its surface, a failed and a successful plan.
python3 - "$tmp" <<'PY'
import json, struct, sys
w, h, f = 40, 30, 40.0
data = b"".join(struct.pack("<4f", (u - 19.5) / f, (v - 14.5) / f, 1.0, 0.0) for v in range(h) for u in range(w))
cloud = {"header": {"frame_id": "camera_depth_optical_frame"}, "height": h, "width": w,
         "fields": [{"name": c, "offset": 4 * k, "datatype": 7, "count": 1} for k, c in enumerate("xyz")],
         "point_step": 16, "row_step": 16 * w, "data": list(data), "is_dense": True}
ident = {"position": {"x": 0, "y": 0, "z": 0}, "orientation": {"w": 1, "x": 0, "y": 0, "z": 0}}
box = {"pose": {"position": {"x": 0, "y": 0, "z": 0.05}, "orientation": {"w": 1, "x": 0, "y": 0, "z": 0}},
       "half_extents": {"x": 1, "y": 1, "z": 0.05}}
graph = {"header": {"frame_id": "world"},
         "nodes": [{"id": "surface", "kind": "EC_SURFACE", "frame": ident, "hand_region": box,
                    "orientations_deg": [0, 90], "extent": 2.0}]}
pose = {"rows": 4, "cols": 4, "data": [1, 0, 0, 0.1, 0, 1, 0, 0.0, 0, 0, 1, 0.3, 0, 0, 0, 1]}
down = {"rows": 4, "cols": 4, "data": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, -0.25, 0, 0, 0, 1]}
def controller(name, role, goal, relative):
    return {"name": name, "type": "InterpolatedHTransformController", "goal": goal, "goal_is_relative": relative,
            "attributes": [{"name": "role", "value": role}, {"name": "reference_frame", "value": "world"}]}
plan = {"success": True,
        "strategy": {"steps": [{"action": "STEP_MOVE_HAND", "from_node": "", "to_node": "surface"},
                               {"action": "STEP_GRASP_OBJECT", "from_node": "surface", "to_node": "surface"}],
                     "probability": 0.8},
        "automaton": {"name": "t", "initial_mode": "approach",
                      "modes": [{"name": "approach", "controllers": [controller("go", "cartesian_move", pose, False)]},
                                {"name": "descend", "controllers": [controller("down", "guarded_move", down, True)]}],
                      "switches": [{"name": "there", "source": "approach", "target": "descend",
                                    "conditions": [{"sensor_type": "ClockSensor", "criterion": "JUMP_THRESH_UPPER_BOUND",
                                                    "goal": {"rows": 1, "cols": 1, "data": [1]}}]}]}}
for name, value in (("cloud", cloud), ("graph", graph), ("plan", plan),
                    ("failed", {"success": False, "error": "no strategy reaches min_probability"})):
    json.dump(value, open(f"{sys.argv[1]}/{name}.json", "w"))
PY
[ $? = 0 ] || fail "writing the JSON inputs"

"$ece" picture --out "$tmp/p.png" --camera 0 0 1 0 0 0 --caption "cli test" --timeout 30 "${d[@]}" \
  > "$tmp/o" 2> "$tmp/e" & pic=$!; pids+=($pic)
sleep 1.5
"$ece2" topic pub ece/ece_graph --file "$tmp/graph.json" --timeout 10 "${d[@]}" 2> "$tmp/pub.e" || fail "pub graph: $(cat "$tmp/pub.e")"
"$ece2" topic pub ece/points --file "$tmp/cloud.json" --count 3 --rate 5 --timeout 10 "${d[@]}" 2> "$tmp/pub.e" ||
  fail "pub cloud: $(cat "$tmp/pub.e")"
"$ece2" topic pub ece/grasp/reply --file "$tmp/failed.json" --timeout 10 "${d[@]}" 2> "$tmp/pub.e" ||
  fail "pub failed plan: $(cat "$tmp/pub.e")"
sleep 0.5
[ -e "$tmp/p.png" ] && fail "a picture after a failed plan"
# The plan is repeated until the picture is taken: ece/grasp/reply is volatile, and picture's
# reader may match this new writer only after a single sample (ece_cli_test.sh).
"$ece2" topic pub ece/grasp/reply --file "$tmp/plan.json" --count 150 --rate 5 --timeout 10 "${d[@]}" \
  2> "$tmp/pub.e" & plan_pub=$!; pids+=($plan_pub)
wait $pic; rc=$?
kill $plan_pub 2>/dev/null
[ $rc = 0 ] || fail "picture: exit $rc: $(cat "$tmp/e")"
[ "$(cat "$tmp/o")" = "$tmp/p.png" ] || fail "printed '$(cat "$tmp/o")'"
python3 - "$tmp/p.png" <<'PY' || fail "not a 40 x 30 PNG"
import struct, sys
b = open(sys.argv[1], "rb").read(24)
assert b[:8] == b"\x89PNG\r\n\x1a\n" and b[12:16] == b"IHDR", b
assert struct.unpack(">II", b[16:24]) == (40, 30), struct.unpack(">II", b[16:24])
PY
echo "ece picture: flags, missing folder, nothing published, picture from a plan across vendors: ok"
