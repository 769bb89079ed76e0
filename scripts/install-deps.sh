#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Installs polyvol's build and test dependencies from Debian 12 (bookworm) packages.
# Idempotent: packages already present are left alone and apt is not touched at all.
# Uses sudo only when not running as root.
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  doxygen
  libglm-dev libceres-dev libeigen3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  nlohmann-json3-dev libcli11-dev libopenexr-dev libpng-dev
  glslc spirv-tools libvulkan-dev mesa-vulkan-drivers vulkan-validationlayers
  python3-dev python3-numpy python3-pytest python3-matplotlib python3-mpmath pybind11-dev
  clang libclang-rt-14-dev llvm-14 ninja-build
  libtinygltf-dev libstb-dev assimp-testmodels
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "install-deps: installing ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y --no-install-recommends "${missing[@]}"
