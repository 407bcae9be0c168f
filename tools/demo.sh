#!/usr/bin/env bash
# `make demo`: the hybrid navigation of thesis Ch. 7 in simulation (tools/experiment/README.md,
# scenario hybrid_demo): the world params/worlds/hybrid_loop.yaml, robot_io over UDP to the
# simulated ExaBot inside the simulator component, the mission, cmd_mux, path_follower and
# landmark_mapper/landmark_navigator, in lock-step simulated time. A scripted operator teaches
# 22 m from the middle of a gravel path into a plaza (one path edge: the path follower drives and
# its odometric length is kept; two landmark edges: STAR/BRIEF landmarks, distances from /odom);
# the mission replays the map started 0.3 m to the right, then goes to the named place plaza_se.
# Prints the errors and writes the trajectories (CSV), the result (JSON), the plot (SVG: the
# route, the primitive that drove each stretch, the errors) and the run report (one
# self-contained HTML page: trajectories, error along the route, confidence over time, the
# frames of the worst moments, every parameter; tools/report) to $build/demo, and prints the
# report's path.
# Usage: tools/demo.sh [BUILD_DIR]
set -euo pipefail
build="${1:-build}"
cd "$(dirname "$0")/.."
tool="$build/bin/exabot_experiment"
if [ ! -x "$tool" ]; then
  echo "demo: $tool not found (build first: make build)" >&2
  exit 1
fi
out="$build/demo"
mkdir -p "$out"
export ROS_DOMAIN_ID="${ROS_DOMAIN_ID:-42}"
echo "demo: teaching a hybrid route, replaying it and going to a named place (20-40 s)..." >&2
# The components' logs go to $out/demo.log; its end is shown when the run fails.
if ! "$tool" --scenario hybrid_demo --json "$out/result.json" --out "$out" --report "$out/report" > /dev/null \
     2> "$out/demo.log"; then
  tail -20 "$out/demo.log" >&2
  echo "demo: failed (log: $out/demo.log)" >&2
  exit 1
fi
python3 - "$out/result.json" <<'PY' 2>/dev/null || cat "$out/result.json"
import json, sys
r = json.load(open(sys.argv[1]))
e = r["odometry_errors"]
m = r["hybrid_map"]
print(f"route {r['route_length_m']:.1f} m in hybrid_loop.yaml, odometry errors: right wheel x{e['right_wheel_scale']}, "
      f"track x{e['track_width_scale']}, slip {e['slip_stddev_per_pid_period']}")
print(f"teach: {m['path_edges']} path edge ({m['path_length_m']:.2f} m by odometry), {m['segments']} landmark edges "
      f"({m['landmarks']} landmarks), {m['nodes']} places, map {m['map_bytes'] / 1e6:.2f} MB")
print(f"replay from 0.3 m right: {r['replay_end_state']}, end error {r['replay_end_error_m']:.3f} m")
print(f"go to {r['goal']}: {'arrived' if r['goal_arrived'] else 'not arrived'}, error {r['goal_end_error_m']:.3f} m")
print(f"wall time {r['wall_s']:.1f} s")
PY
echo "demo: result $out/result.json, plot $out/plot.svg (trajectories: $out/*_true.csv, *_odom.csv, *_mission.csv; log: $out/demo.log)"
echo "demo: report $(cd "$out/report" && pwd)/report.html (open it in a browser)"
