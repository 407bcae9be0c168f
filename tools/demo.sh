#!/usr/bin/env bash
# `make demo`: the park world (params/worlds/park.yaml), robot_io over UDP to the simulated
# ExaBot inside the simulator component, a scripted teach of a 13 m route from the path spur into
# the plaza (3 segments, STAR/BRIEF landmarks, distances from /odom) and its replay started 0.3 m
# to the right, in lock-step simulated time. Prints the end errors and writes the trajectories
# (CSV) and the plot to $build/demo/plot.svg. Usage: tools/demo.sh [BUILD_DIR]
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
echo "demo: teaching and replaying a route in the simulated park (10-30 s)..." >&2
"$tool" --scenario park_demo --json "$out/result.json" --out "$out" > /dev/null
python3 - "$out/result.json" <<'PY' 2>/dev/null || cat "$out/result.json"
import json, sys
r = json.load(open(sys.argv[1]))
e = r["odometry_errors"]
print(f"route {r['route_length_m']:.1f} m in the park, odometry errors: right wheel x{e['right_wheel_scale']}, "
      f"track x{e['track_width_scale']}, slip {e['slip_stddev_per_pid_period']}")
t = r["phases"]["teach"]["result"]
print(f"teach: {t['segments']} segments, {t['landmarks']} landmarks, odometer {t['odometer_m']:.2f} m")
print(f"replay from 0.3 m right: end error {r['end_error_m'][0]:.3f} m ({r['end_error_percent']:.2f} % of the route)")
print(f"wall time {r['wall_s']:.1f} s")
PY
echo "demo: trajectories and plot in $out (plot.svg, *_true.csv, *_odom.csv)"
