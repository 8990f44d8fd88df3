#!/usr/bin/env bash
# The main job: bin-picking orders on the simulated cell (thesis Sec. 6.2.3, Table 6.3).
# Sets everything up (deploy/setup.sh), starts every process on this host — simulator (a
# stand-in for the robot, its sensors and the bin), perception, grasp planner, motion planner, contingency
# executor, task manager — and for each object type runs one order "pick N from the bin into
# the tote", a fresh simulated bin of 15 of that type per order. Prints the grasp attempts R
# beside the thesis' and stops every process it started.
#
#   deploy/demo.sh [--build-dir DIR] [--seed N] [--mixed-vendors] [--json] [--objects a,b]
#                  [--count N] [--order-timeout S]
#
# --mixed-vendors: perception and grasp planner on Cyclone DDS, the rest on Fast DDS (default:
# all Fast DDS). --json: one line per order on stdout, progress on stderr. Logs, the status
# of each order and its picture (order_<object>.png, `ece picture`) go to <build>/demo/, and
# the logger's recording of every topic to <build>/demo/demo_<UTC>.mcap.
# Exit 0 when every order completed, 1 otherwise.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${ECE_BUILD_DIR:-$here/build}
seed=1
mixed=0
json=0
objects=tennis_ball_60g,tennis_ball_180g,cylinder,lime_net_bag,apple
count=4
order_timeout=900
usage() { sed -n '9,16p' "$0" | sed 's/^# \{0,1\}//'; }
while [ $# -gt 0 ]; do
  case "$1" in
    --build-dir) build=$(cd "$2" && pwd); shift 2 ;;
    --seed) seed=$2; shift 2 ;;
    --mixed-vendors) mixed=1; shift ;;
    --json) json=1; shift ;;
    --objects) objects=$2; shift 2 ;;
    --count) count=$2; shift 2 ;;
    --order-timeout) order_timeout=$2; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) echo "demo: unknown argument '$1'" >&2; usage >&2; exit 2 ;;
  esac
done
case "$seed$count" in *[!0-9]*) echo "demo: --seed and --count take whole numbers" >&2; exit 2 ;; esac

ECE_BUILD_DIR=$build "$here/deploy/setup.sh" >&2
export ECE_DOMAIN_ID=${ECE_DOMAIN_ID:-42}
bin=$build/bin
out=$build/demo
mkdir -p "$out"
say() { echo "demo: $*" >&2; }

pv=fastdds
[ "$mixed" = 1 ] && pv=cyclonedds
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
}
trap cleanup EXIT
start() {  # start NAME BINARY ARGS...: one process, its log in $out/NAME.log
  local name=$1; shift
  "$@" > "$out/$name.log" 2>&1 &
  pids+=($!)
  last_pid=$!
}

# The thesis' R for N = 4 (Table 6.3).
thesis_r() {
  case "$1" in
    tennis_ball_60g) echo 4.3 ;; tennis_ball_180g) echo 5 ;; cylinder) echo 9 ;;
    lime_net_bag) echo 5.6 ;; apple) echo 7.6 ;; *) echo - ;;
  esac
}

# The logger first, so that it records every topic from the start: <out>/demo_<UTC>.mcap.
start logger "$bin/ece_logger_fastdds" --set "output_dir=$out" --set prefix=demo
logger_pid=$last_pid
start grasp_planner "$bin/ece_grasp_planner_$pv" --config "$here/deploy/cell/grasp_planner.yaml"
start motion_planner "$bin/ece_motion_planner_fastdds"
start contingency_executor "$bin/ece_contingency_executor_fastdds"
start task_manager "$bin/ece_task_manager_fastdds" --config "$here/deploy/cell/task_manager.yaml"
say "logger, grasp_planner ($pv), motion_planner, contingency_executor and task_manager (fastdds) on domain $ECE_DOMAIN_ID; logs in $out/"

rows=()
failed=0
IFS=, read -r -a types <<< "$objects"
for obj in "${types[@]}"; do
  # A fresh bin per order: 15 objects of the type by the low (+y) wall; the seed sets the
  # piles and the world's draws (motion and sensor noise, what each grasp holds).
  start "simulator_$obj" "$bin/ece_simulator_fastdds" --set "scene.seed=$seed" --set "noise.seed=$seed" \
    --set "scene.piles=[{type: $obj, count: 15, at: wall, side: +y}]"
  sim_pid=$last_pid
  # One type of good per bin, known before grasping (Sec. 6.2.3): perception counts piles in it.
  start "perception_$obj" "$bin/ece_perception_$pv" --config "$here/deploy/cell/perception.yaml" \
    --set "objects.object_type=$obj"
  perception_pid=$last_pid
  # The task manager still holds the last bin's graph: wait for the second graph of this one,
  # so that it has seen the first, and for this type in it (else the order is refused as
  # "more than the bin holds").
  if ! "$bin/ece" topic echo ece/ece_graph --count 2 --timeout 60 2> /dev/null | tail -n 1 |
    grep -q "\"object_type\":\"$obj\""; then
    say "$obj: perception published no ECE graph with $obj within 60 s (see $out/perception_$obj.log)"
    rows+=("$obj|$count|0|0|-|0")
    failed=1
    kill "$sim_pid" "$perception_pid" 2>/dev/null || true
    continue
  fi
  say "order: pick $count $obj (seed $seed)"
  # The order's picture: its first successful grasp plan drawn on the camera image.
  "$bin/ece" picture --out "$out/order_$obj.png" --caption "$obj" --timeout "$order_timeout" \
    > /dev/null 2> "$out/picture_$obj.log" &
  picture_pid=$!
  pids+=($picture_pid)
  t0=$(date +%s.%N)
  last=""
  if order_id=$("$bin/ece" order pick --object "$obj" --count "$count" 2> "$out/order_$obj.err"); then
    while IFS= read -r line; do
      [ "$line" != "$last" ] && echo "demo:   $line" >&2
      last=$line
      echo "$line" >> "$out/order_$obj.txt"
    done < <("$bin/ece" status --order-id "$order_id" --timeout "$order_timeout" 2>&1 || true)
  else  # refused (or no task manager): the reason is the tool's last line
    last=$(tail -n 1 "$out/order_$obj.err")
    echo "demo:   $last" >&2
  fi
  t1=$(date +%s.%N)
  kill "$picture_pid" 2>/dev/null || true  # still waiting when no plan succeeded
  wait "$picture_pid" 2>/dev/null || true
  if [ -s "$out/order_$obj.png" ]; then say "$obj: picture $out/order_$obj.png"; fi
  seconds=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.1f", b - a }')
  picked=$(sed -n 's/.* picked \([0-9]*\)\/[0-9]* .*/\1/p' <<< "$last")
  attempts=$(sed -n 's/.* attempts \([0-9]*\).*/\1/p' <<< "$last")
  picked=${picked:-0}
  attempts=${attempts:-0}
  case "$last" in *TASK_DONE*) ;; *) failed=1 ;; esac
  rows+=("$obj|$count|$picked|$attempts|$(thesis_r "$obj")|$seconds")
  if [ "$json" = 1 ]; then
    awk -v o="$obj" -v n="$count" -v p="$picked" -v r="$attempts" -v s="$seconds" \
      'BEGIN { printf "{\"object\":\"%s\",\"ordered\":%d,\"picked\":%d,\"attempts\":%d,\"R_over_N\":%.3f,\"seconds\":%s}\n", o, n, p, r, r / n, s }'
  fi
  kill "$sim_pid" "$perception_pid" 2>/dev/null || true
  wait "$sim_pid" "$perception_pid" 2>/dev/null || true
done

# SIGTERM: the logger closes its file (summary written).
kill "$logger_pid" 2>/dev/null || true
wait "$logger_pid" 2>/dev/null || true
mcap=$(sed -n 's/.*writing \(.*\.mcap\).*/\1/p' "$out/logger.log" | tail -n 1)
if [ -n "$mcap" ] && [ -s "$mcap" ]; then
  say "recorded $("$bin/ece-log" info "$mcap" | sed -n 's/^messages: *//p') messages in $mcap"
  say "  (ece-log info/cat/export on it, or open it in Foxglove: File > Open local file)"
else
  say "the logger wrote no file (see $out/logger.log)"
fi

{
  printf '\n%-18s %7s %6s %9s %7s %12s %8s\n' object ordered picked "attempts" R/N "thesis R/N" seconds
  for r in "${rows[@]}"; do
    IFS='|' read -r o n p a t s <<< "$r"
    rn=$(awk -v a="$a" -v n="$n" 'BEGIN { printf "%.2f", a / n }')
    tn=$( [ "$t" = - ] && echo - || echo "$t/4")  # the thesis ordered N = 4
    printf '%-18s %7s %6s %9s %7s %12s %8s\n' "$o" "$n" "$p" "$a" "$rn" "$tn" "$s"
  done
  echo "R = grasp attempts for the order (Table 6.3: the mean of four orders of N = 4 each, real robot)."
} >&2
exit "$failed"
