#!/usr/bin/env bash
# Builds the libFuzzer target tests/fuzz/fuzz_import.cpp (canopy::loadScene) with
# ASan + UBSan into build-fuzz/ and runs it for SECONDS (default 30).
#   tools/fuzz_import.sh [SECONDS]
# Seeds: tests/data/malformed/* plus a few small scenes from ../shared/scenes (when present).
# Findings land in build-fuzz/findings/ (crash-*, leak-*, timeout-*, oom-*); the log is
# build-fuzz/fuzz.log. Exit status: 0 when the run ended without a finding.
# tools/test.sh (and so CI) runs it for 30 s.
set -euo pipefail
SECONDS_TO_RUN="${1:-30}"
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
OUT="$ROOT/build-fuzz"
CXX="${CXX_FUZZ:-clang++}"
mkdir -p "$OUT/obj" "$OUT/findings"

FLAGS=(-std=c++20 -g -O1 -fno-omit-frame-pointer -fsanitize=fuzzer-no-link,address,undefined
       -fno-sanitize-recover=undefined -I"$ROOT" -I"$ROOT/engine" -isystem /usr/include/stb)
# Only what loadScene needs: the glTF importer and its helpers (materials, textures, attributes).
SOURCES=(engine/scene/gltf_import.cpp engine/scene/gltf_source.cpp engine/scene/gltf_accessors.cpp
         engine/scene/gltf_materials.cpp engine/scene/gltf_attributes.cpp engine/scene/tangents.cpp
         engine/scene/textures.cpp engine/scene/scene_features.cpp engine/scene/gltf_animation.cpp
         engine/scene/animation.cpp engine/scene/gltf_schema.cpp engine/scene/scene_pose.cpp engine/scene/scene_recentre.cpp
         tests/fuzz/fuzz_import.cpp)
OBJS=()
for src in "${SOURCES[@]}"; do
  obj="$OUT/obj/$(basename "${src%.cpp}").o"
  # Recompiled when its source or any header it may include changed (a struct's size must agree).
  if [[ ! -f "$obj" || "$ROOT/$src" -nt "$obj" || -n "$(find "$ROOT/engine" "$ROOT/shaders/shared" -name '*.h' -newer "$obj" -print -quit)" ]]; then
    echo "compile $src"
    "$CXX" "${FLAGS[@]}" -c "$ROOT/$src" -o "$obj"
  fi
  OBJS+=("$obj")
done
echo "link $OUT/fuzz_import"
"$CXX" -fsanitize=fuzzer,address,undefined "${OBJS[@]}" -ltinygltf -o "$OUT/fuzz_import"

# Seed corpus (copied: libFuzzer adds new inputs to the first corpus folder).
SEEDS="$OUT/seeds"
CORPUS="$OUT/corpus"
rm -rf "$SEEDS"
mkdir -p "$SEEDS" "$CORPUS"
for f in "$ROOT"/tests/data/malformed/*.gltf "$ROOT"/tests/data/malformed/*.glb; do
  [[ -f "$f" ]] && cp "$f" "$SEEDS/"
done
SHARED="$ROOT/../shared/scenes"
for scene in Triangle/Triangle.gltf Box/Box.glb BoxInterleaved/BoxInterleaved.glb \
             SimpleSparseAccessor/SimpleSparseAccessor.gltf MeshPrimitiveModes/MeshPrimitiveModes.gltf \
             Cameras/Cameras.gltf AnimatedTriangle/AnimatedTriangle.gltf; do
  [[ -f "$SHARED/$scene" ]] && cp "$SHARED/$scene" "$SEEDS/"
done
echo "seeds: $(ls "$SEEDS" | wc -l) files; running for ${SECONDS_TO_RUN}s"

set +e
ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=1}" \
UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}" \
"$OUT/fuzz_import" "$CORPUS" "$SEEDS" \
  -max_total_time="$SECONDS_TO_RUN" -max_len=65536 -rss_limit_mb=2048 -timeout=10 \
  -print_final_stats=1 -artifact_prefix="$OUT/findings/" 2>&1 | tee "$OUT/fuzz.log"
rc=${PIPESTATUS[0]}
set -e
echo "fuzz_import exit status $rc; findings: $(ls "$OUT/findings" | wc -l) file(s) in $OUT/findings"
exit "$rc"
