#!/usr/bin/env bash
# Installs the Debian 12 packages Canopy builds and tests with (as root), or prints the exact
# apt-get line and stops when not root. Every package is Debian's own; nothing is vendored.
set -euo pipefail
packages=(cmake g++ make pkg-config libvulkan-dev mesa-vulkan-drivers vulkan-validationlayers
          glslang-tools glslang-dev spirv-tools libglm-dev libtinygltf-dev nlohmann-json3-dev libstb-dev
          libglfw3-dev libimgui-dev libgtest-dev xvfb xauth clang libclang-rt-14-dev
          python3-matplotlib)  # python3-matplotlib: tools/bench_plots.py
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
if [ "$(id -u)" -ne 0 ]; then
  echo "canopy needs these Debian packages; run as root:" >&2
  echo "  apt-get update && apt-get install -y ${missing[*]}" >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
