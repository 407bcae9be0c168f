#!/usr/bin/env bash
# `make demo`: the main job on the embedded default. Until the simulated mission lands, this plays
# the season_pair teach images through image_source for a few seconds and prints per-topic rates.
set -euo pipefail
build="${1:-build}"
cd "$(dirname "$0")/.."
data="../shared/data/season_pair/season_00"
if [ ! -d "$data" ]; then
  echo "demo: $data not found (the shared data sets must lie beside the repository)" >&2
  exit 1
fi
export ROS_DOMAIN_ID="${ROS_DOMAIN_ID:-42}"
"$build/bin/exabot_executor" params/image_folder.yaml --set image_source.path="$data" --set image_source.rate_hz=15 &
pid=$!
trap 'kill -INT $pid 2>/dev/null || true; wait $pid 2>/dev/null || true' EXIT
sleep 1
"$build/bin/exabot_topic" list --wait-s 1
"$build/bin/exabot_topic" hz /camera/image_raw --duration-s 4
