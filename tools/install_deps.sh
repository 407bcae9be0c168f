#!/usr/bin/env bash
# Installs every Debian 12 package the build, tests, tools and benchmarks need.
# Idempotent and non-interactive: installs only what is missing, and runs
# `apt-get update` only when something is missing.
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  fastddsgen libfastrtps-dev libfastcdr-dev fastdds-tools
  libopencv-dev libopencv-contrib-dev
  libeigen3-dev libyaml-cpp-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  cyclonedds-dev cyclonedds-tools
  liblz4-dev libzstd-dev
  libcli11-dev nlohmann-json3-dev
  libwebsocketpp-dev libasio-dev
  chromium
  clang libclang-rt-14-dev
  iproute2
)
# Node.js is only needed by the MCAP reader, Foxglove bridge and page tests; install it from Debian when absent.
if ! command -v node >/dev/null 2>&1; then packages+=(nodejs); fi
if ! command -v npm >/dev/null 2>&1; then packages+=(npm); fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#packages[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "install_deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
if ! $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}" >/dev/null 2>&1; then
  $SUDO apt-get update -q
  $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
fi
