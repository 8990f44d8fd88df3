#!/usr/bin/env bash
# Sets everything up (deploy/setup.sh) and runs the embedded demo on this host:
#   perception (Fast DDS build), grasp_planner (Cyclone DDS build) and motion_planner (Fast
#   DDS build) — two vendors on one bus — fed by the simulated depth camera of ece_demo (a
#   stand-in for hardware). The grasp planner checks the chosen strategy's approach and
#   slide with the motion planner.
# The demo's hybrid automaton lands in build/demo/grasp_plan.xml.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${ECE_BUILD_DIR:-$here/build}
"$here/deploy/setup.sh"
export ECE_DOMAIN_ID=${ECE_DOMAIN_ID:-42}
mkdir -p "$build/demo"
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; wait 2>/dev/null || true; }
trap cleanup EXIT
"$build/bin/ece_perception_fastdds" > "$build/demo/perception.log" 2>&1 & pids+=($!)
"$build/bin/ece_grasp_planner_cyclonedds" > "$build/demo/grasp_planner.log" 2>&1 & pids+=($!)
"$build/bin/ece_motion_planner_fastdds" > "$build/demo/motion_planner.log" 2>&1 & pids+=($!)
echo "demo: perception (fastdds, pid ${pids[0]}), grasp_planner (cyclonedds, pid ${pids[1]}) and motion_planner (fastdds, pid ${pids[2]}) on domain $ECE_DOMAIN_ID"
"$build/bin/ece_demo" --out "$build/demo/grasp_plan.xml" "$@"
echo "demo: logs in $build/demo/; try: $build/bin/ece topic echo ece/ece_graph --count 1 --max-array 8"
