#!/usr/bin/env bash
# Installs kintraj's Debian 12 build dependencies, only those that are missing.
#   scripts/install-deps.sh               what the library, tests, examples and benchmarks need
#   scripts/install-deps.sh --reliability also clang and its compiler-rt (libFuzzer), for
#                                         scripts/ci-reliability.sh (GCC's ASan/UBSan/TSan
#                                         runtimes come with g++)
#   scripts/install-deps.sh --slurm       also Slurm and munge (slurm-wlm, munge), so that
#                                         ctest's scale.slurm_localhost starts a one-node
#                                         cluster and runs scripts/slurm/ for real (skipped
#                                         without them); installing enables their services
set -euo pipefail
pkgs=(cmake g++ make libeigen3-dev libopencv-dev libopencv-contrib-dev catch2 libbenchmark-dev libopenni2-dev libcli11-dev
      pybind11-dev python3-pybind11 python3-dev python3-numpy python3-pytest python3-distributed python3-sklearn parallel)
for a in "$@"; do
  case "$a" in
    --reliability) pkgs+=(clang libclang-rt-14-dev) ;;
    --slurm) pkgs+=(slurm-wlm munge) ;;
    *) echo "install-deps.sh: unknown argument '$a'" >&2; exit 2 ;;
  esac
done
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
