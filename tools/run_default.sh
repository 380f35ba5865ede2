#!/usr/bin/env bash
# Builds Canopy and runs its main job on the default scene: the viewer where there is a display,
# else a headless render to cornell_box.png.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install_deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build build -j"$(nproc)" --target canopy
if [ -n "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ] && ./build/canopy view --help >/dev/null 2>&1; then
  # Exit 3: the display does not answer (a stale DISPLAY); anything else is the viewer's own end.
  status=0
  ./build/canopy view assets/cornell_box.gltf || status=$?
  [ "$status" -ne 3 ] && exit "$status"
  echo "no usable display: rendering headless instead" >&2
fi
./build/canopy render assets/cornell_box.gltf -o cornell_box.png --width 512 --height 512
echo "wrote $(pwd)/cornell_box.png"
