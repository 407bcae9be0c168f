#!/bin/sh
# ctest fixture: installs the Node.js MCAP/ROS 2 readers into the build tree.
# usage: npm_setup.sh PREFIX
prefix="$1"
if ! command -v npm >/dev/null 2>&1 || ! command -v node >/dev/null 2>&1; then
  echo "npm/node not found: the Node.js reader test will be skipped"
  exit 0
fi
if [ -d "$prefix/node_modules/@foxglove/rosmsg2-serialization" ] && [ -d "$prefix/node_modules/@mcap/nodejs" ]; then
  echo "Node.js readers already installed in $prefix"
  exit 0
fi
mkdir -p "$prefix"
exec npm install --prefix "$prefix" --no-audit --no-fund --loglevel=error \
  @mcap/core@2 @mcap/nodejs@1 @foxglove/rosmsg@5 @foxglove/rosmsg2-serialization@3
