#!/usr/bin/env bash
# Builds Canopy (warnings are errors) and runs every test under ctest, on lavapipe with the
# Vulkan validation layer on; then the GPU tests again under synchronization validation, and
# the CPU-side tests (import, CPU reference, images, FLIP, malformed files) under ASan and UBSan, and a
# short libFuzzer run on the importer (any crash, sanitizer report or multi-line error fails it).
# Usage: tools/test.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install_deps.sh
# Mesa 25's lavapipe beside the system's (test_driver_gpu checks --traversal driver on it).
bash tools/get_mesa25.sh >/dev/null
build=${1:-build}
jobs=$(nproc)
# ctest runs one test more than the cores: a test's CPU oracle and setup leave lavapipe's threads idle.
test_jobs=$((jobs + 1))
start=$(date +%s)
stage() { echo "== $1 ($(( $(date +%s) - start )) s so far)"; }

# The corpus of real scenes (CANOPY_SCENES, else ../shared/scenes where it exists): the tests that
# need it are skipped without it (failed under CANOPY_REQUIRE_SCENES=1, as .ci/run sets).
corpus=${CANOPY_SCENES:-$(cd .. && pwd)/shared/scenes}

# -g1: line tables for backtraces, a third less compile time than full debug information.
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" \
  -DCANOPY_WERROR=ON >/dev/null
cmake --build "$build" -j"$jobs"

stage "the engine as a package: cmake --install, examples/render_png built on it, its frame = canopy render's"
build_dir=$(cd "$build" && pwd)
cmake --install "$build" --prefix "$build_dir/install" >/dev/null
cmake -S examples/render_png -B "$build/example" -DCMAKE_PREFIX_PATH="$build_dir/install" -DCMAKE_CXX_FLAGS=-Werror >/dev/null
cmake --build "$build/example" -j"$jobs" >/dev/null
CANOPY_SHADER_DIR="$build_dir/install/share/canopy/shaders" "$build/example/render_png" assets/cornell_box.gltf \
  "$build/example/render_png.png" 64 48
"$build/canopy" render assets/cornell_box.gltf -o "$build/example/canopy.png" --width 64 --height 48 >/dev/null
cmp "$build/example/render_png.png" "$build/example/canopy.png"
stage "every test"
ctest --test-dir "$build" --output-on-failure -j"$test_jobs" --timeout 900 | tee "$build/ctest.log"

# Each kind of pass once (the per-scene corpus sweeps add scenes, not passes).
stage "GPU tests again with synchronization validation"
CANOPY_SYNC_VALIDATION=1 ctest --test-dir "$build" --output-on-failure -j"$test_jobs" --timeout 900 -E 'Corpus' \
  -R '^(Frame|StackTraversal|Scenes/StackTraversal|Corpus/StackTraversal|TreeletTraversal|TreeletKnobs|Scenes/TreeletKnobs|ShadingGpu|Scenes/ShadingGpuScenes|Corpus/ShadingGpuScenes|Corpus/AnimateGpu|Fixtures/AnimateGpu|Made/AnimateGpuMade|Zorder|BvhBuildGpu|LbvhGpu|MortonGpu|RadixSort|PrefixScan|GpuBuffer|DriverTraversal|DriverCli|FramesInFlight|WideCollapseGpu|WideFrames|PlocGpu|PlocSession|LightsGpu|MaterialsGpu|OrthographicCamera)\.'

stage "the importer under libFuzzer for 20 s"
bash tools/fuzz_import.sh 20 > "$build/fuzz.log" 2>&1 || { tail -40 "$build/fuzz.log"; exit 1; }
tail -3 "$build/fuzz.log"

# Last, so that ctest's summary closes the output.
stage "CPU-side tests under AddressSanitizer and UndefinedBehaviorSanitizer"
# The CPU tests link the engine's CPU side alone (canopy_cpu): the GPU side is not built here. The
# tests among them that run the canopy binary run the main build's (CANOPY_TEST_EXE), so they are
# left out (-E): the main run has them.
cpu_tests=(test_import test_reference test_image test_flip test_malformed test_tonemap)
# -O0 -g1: the fastest build with line numbers in the reports (-O1 compiles half as fast again).
cmake -S . -B "$build-sanitize" -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O0 -g1" -DCANOPY_SANITIZE=ON -DCANOPY_WERROR=ON \
  -DCANOPY_BUILD_VIEWER=OFF -DCANOPY_TEST_EXE="$build_dir/canopy" >/dev/null
cmake --build "$build-sanitize" -j"$jobs" --target make_cornell_box "${cpu_tests[@]}"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
  ctest --test-dir "$build-sanitize" --output-on-failure -j"$jobs" --timeout 900 \
  -R '^(Import|Lbvh|Morton|Rays|Validate|ImageFiles|ImageMetrics|CornellBoxAsset|Flip)\.' -E 'Cli|CompareJson'

stage "every stage passed"
# Last: how many corpus tests did not run (ctest lists them as skipped, never as passed).
skipped=$(grep -c ' (Skipped)$' "$build/ctest.log" || true)
if [ "$skipped" -gt 0 ]; then
  echo "== corpus: $skipped tests skipped: no corpus scenes in $corpus. Run them with CANOPY_SCENES=DIR bash tools/test.sh (DIR: NAME/NAME.gltf|glb folders, or a glTF-Sample-Assets checkout)"
else
  echo "== corpus: every corpus test ran (scenes: $corpus)"
fi
