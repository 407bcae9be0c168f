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
run() {
  local name="$1"; shift
  local bin="$build/bin/$name"
  if [ ! -x "$bin" ]; then
    echo "skip $name (not built)" >&2
    return
  fi
  echo "== $name $*" >&2
  if ! "$bin" "$@" --json "$out/$name.json"; then
    echo "FAILED: $name" >&2
    status=1
  fi
}
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)" >&2
run exabot_bench_path
run exabot_bench_features
run exabot_bench_replay
run exabot_bench_sim_render
run exabot_bench_transport
run exabot_bench_bag
echo "results in $out" >&2
exit $status
