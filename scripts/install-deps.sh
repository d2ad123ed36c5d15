#!/usr/bin/env bash
# Installs kintraj's Debian 12 build dependencies, only those that are missing.
set -euo pipefail
pkgs=(cmake g++ make libeigen3-dev libopencv-dev libopencv-contrib-dev catch2 libbenchmark-dev libopenni2-dev)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "installing: ${missing[*]}"
  SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO=sudo
  $SUDO apt-get update -q
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
fi
