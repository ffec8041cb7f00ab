#!/usr/bin/env bash
# Installs every build, test and tool dependency of irvic from Debian 12's archive.
# Idempotent: packages already present are left alone and nothing is downloaded then.
# Run as root (or with sudo available). Usage: deploy/setup.sh [--quiet]
set -euo pipefail

packages=(
  build-essential cmake ninja-build ccache pkg-config git
  libtorch-dev libopenblas0-pthread libblas-dev libgloo-dev
  libzmq3-dev cppzmq-dev
  libprotobuf-dev protobuf-compiler zlib1g-dev
  libeigen3-dev libspdlog-dev libcli11-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev
  python3 python3-matplotlib python3-numpy
  procps psmisc iproute2 iptables
  slurmctld slurmd slurm-client munge
  libcpp-httplib-dev libjs-chart.js prometheus chromium curl liblzma-dev
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} dependencies already installed"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "setup: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
  SUDO="sudo"
fi

echo "setup: installing ${#missing[@]} packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update
$SUDO apt-get install -y --no-install-recommends "${missing[@]}"
echo "setup: done"
