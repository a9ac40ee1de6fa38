#!/usr/bin/env bash
# Installs every Debian 12 package spinflex needs to build, test and post-process.
# Idempotent: packages already present are skipped, so the README commands can call it
# every time. Run as root (or with sudo available).
set -euo pipefail

packages=(
  build-essential cmake pkg-config ninja-build
  libeigen3-dev
  openmpi-bin libopenmpi-dev
  libmetis-dev
  libhdf5-openmpi-dev hdf5-tools
  gmsh
  libgtest-dev googletest
  libyaml-cpp-dev
  libcli11-dev
  python3 python3-h5py python3-numpy python3-matplotlib
)

missing=()
for package in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$package")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -q
"${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
