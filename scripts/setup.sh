#!/usr/bin/env bash
# Installs every system dependency of pickplace with apt-get. Idempotent and quiet; run as root
# on Debian 12 (or with sudo available). Skips apt entirely when everything is there already.
set -euo pipefail

packages=(
  build-essential g++ cmake ninja-build pkg-config git clang-format
  clang-14 libclang-rt-14-dev
  libeigen3-dev libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libfmt-dev libspdlog-dev
  libexpected-dev libgtest-dev libgmock-dev libbenchmark-dev liborocos-kdl-dev
  libcpp-httplib-dev libfcl-dev libompl-dev liburdfdom-dev libassimp-dev
  gnuplot-nox chromium stress-ng
)
# Node.js and npm for the studio's web bundle and browser tests; a machine that already has
# them (from another source) keeps its own.
command -v node >/dev/null 2>&1 || packages+=(nodejs)
command -v npm >/dev/null 2>&1 || packages+=(npm)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]} == 0)); then
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
