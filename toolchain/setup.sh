#!/usr/bin/env bash
# Idempotent setup of everything hqpctl needs on Debian 12, from Debian's own packages.
# Safe to run again: apt-get skips what is already installed. Uses sudo when not root.
set -euo pipefail

PACKAGES=(
  # host build
  g++ cmake ninja-build make pkg-config
  libeigen3-dev libcpputest-dev nlohmann-json3-dev
  # cross build and emulated target
  gcc-arm-none-eabi binutils-arm-none-eabi libnewlib-arm-none-eabi
  libstdc++-arm-none-eabi-newlib qemu-system-arm
  # physics plant and model generator (host only)
  libmujoco-dev
  # fuzz targets (tests/fuzz, preset fuzz): clang with libFuzzer and the sanitizer runtimes
  clang libclang-rt-14-dev
  # static checks in CI (toolchain/format.sh, toolchain/tidy.sh)
  clang-format clang-tidy
  # a real vcan0 without a CAN-enabled host kernel (User-Mode Linux), and CAN peers
  user-mode-linux kmod iproute2 can-utils
  # plots of the simulation logs
  gnuplot-nox
  # headless rendered frames of the simulation (EGL surfaceless + Mesa software GL; optional)
  libegl-dev libopengl-dev libegl-mesa0 libgl1-mesa-dri
  # PNG compression of the rendered frames (and the render test's decoder)
  zlib1g-dev
)

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ "${#missing[@]}" -eq 0 ]; then
  echo "setup: all ${#PACKAGES[@]} packages present"
  exit 0
fi

echo "setup: installing ${missing[*]}"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${missing[@]}"
echo "setup: done"
