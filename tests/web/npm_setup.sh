#!/bin/sh
# ctest fixture `web_node`: installs the Node.js packages of the browser and Foxglove tests into
# the build tree once (the Foxglove reference client and its CDR codec, and `ws` for the
# DevTools-protocol driver cdp.mjs).
# usage: npm_setup.sh PREFIX
prefix="$1"
if ! command -v npm >/dev/null 2>&1 || ! command -v node >/dev/null 2>&1; then
  echo "npm_setup: npm/node not found (tools/install_deps.sh installs them)" >&2
  exit 1
fi
want="@foxglove/ws-protocol ws @foxglove/rosmsg2-serialization @foxglove/rosmsg"
missing=0
for p in $want; do [ -d "$prefix/node_modules/$p" ] || missing=1; done
if [ "$missing" = 0 ]; then
  echo "npm_setup: packages already installed in $prefix"
  exit 0
fi
mkdir -p "$prefix"
exec npm install --prefix "$prefix" --no-audit --no-fund --loglevel=error \
  @foxglove/ws-protocol@0.8 ws@8 @foxglove/rosmsg2-serialization@3 @foxglove/rosmsg@5
