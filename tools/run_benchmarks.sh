#!/usr/bin/env bash
# Runs every benchmark of the project one after the other (never two at once: they measure
# time) and leaves their JSON in OUT (default build/bench/). Benchmarks print numbers; none of
# them is a test. Usage: tools/run_benchmarks.sh [BUILD_DIR] [OUT]
set -uo pipefail
build="${1:-build}"
out="${2:-$build/bench}"
mkdir -p "$out"
export ROS_DOMAIN_ID="${ROS_DOMAIN_ID:-57}"
status=0
# bench NAME OUTPUT_FLAG ARGS...: runs build/bin/NAME ARGS... OUTPUT_FLAG (its JSON into $out).
bench() {
  local name="$1" output_flag="$2"; shift 2
  local bin="$build/bin/$name"
  if [ ! -x "$bin" ]; then
    echo "skip $name (not built)" >&2
    return
  fi
  echo "== $name $*" >&2
  if [ "$output_flag" = "--json" ]; then
    "$bin" "$@" --json "$out/$name.json" || { echo "FAILED: $name" >&2; status=1; }
  else
    "$bin" "$@" --benchmark_out="$out/$name.json" --benchmark_out_format=json || { echo "FAILED: $name" >&2; status=1; }
  fi
}
run() { local name="$1"; shift; bench "$name" --json "$@"; }          # our tools: --json FILE
gbench() { local name="$1"; shift; bench "$name" --benchmark_out "$@"; }  # Google Benchmark programs
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)" >&2
run exabot_bench_path
run exabot_bench_features
run exabot_bench_replay
run exabot_bench_sim_render
run exabot_bench_transport
run exabot_bench_bag
run exabot_bench_bridge
# The debug images with and without a subscriber (issue 14: free while nobody subscribes).
gbench exabot_bench_path_follower_debug_image
gbench exabot_bench_landmark_navigator_debug_image
# exabot_bench_graph (tools/bench_graph/README.md): camera frame stamp -> the UDP datagram robot_io
# sends for it, the whole graph in one process, 300 frames at 30 Hz, robot_io ticking at 100 Hz.
# Shared 2-core VM, load 1.7-2.9, 18 Dec 2026: path_follower p50 9.7-10.4 / p99 14.8-18.3 ms (goal
# p99 < 33.3 ms: met); landmark_navigator p50 27.7-30.4 / p99 46-54 ms, 1 frame in 3 processed (not
# met: each frame waits for the next 10 Hz /odom); with odom_wait_ms=0 p50 12.6 / p99 24.5 ms.
bench_graph() {
  local tag="$1"; shift
  local bin="$build/bin/exabot_bench_graph"
  if [ ! -x "$bin" ]; then
    echo "skip exabot_bench_graph $tag (not built)" >&2
    return
  fi
  echo "== exabot_bench_graph $*" >&2
  if ! "$bin" "$@" --json "$out/exabot_bench_graph_$tag.json"; then
    echo "FAILED: exabot_bench_graph $tag" >&2
    status=1
  fi
}
bench_graph path_follower --primitive path_follower
bench_graph landmark_navigator --primitive landmark_navigator
bench_graph landmark_navigator_no_odom_wait --primitive landmark_navigator --set landmark_navigator.odom_wait_ms=0
echo "results in $out" >&2
exit $status
