#!/usr/bin/env bash
# The speed-against-error report on lavapipe (tools/bench_report.sh's experiments, small): 128x128,
# 3 timed frames after 1 warm-up (the plots take the fastest, --stat min: this machine is shared),
# on this project's scenes and a few of ../shared/scenes.
# Lavapipe times are CPU times (Mesa llvmpipe): they show relative costs, never GPU speed.
# Usage, from the project root after a build (a few minutes on 2 cores):
#   bash tools/bench_report_lavapipe.sh [OUT_DIR] [BUILD_DIR]    (default build/bench-report-lavapipe, build)
# It then writes docs/data/speed-error-lavapipe.jsonl, docs/plots/*-lavapipe.png and OUT_DIR/tables.md
# (tools/bench_plots.py ... --stat min: the fastest of the timed frames, the steadier figure here).
set -uo pipefail
BUILD=${2:-build}
OUT=${1:-$BUILD/bench-report-lavapipe}
SHARED=${CANOPY_SHARED_DIR:-../shared}/scenes
CANOPY=${CANOPY:-$BUILD/canopy}
DEVICE=lavapipe WIDTH=128 HEIGHT=128 FRAMES=3 WARMUP=1 TIMEOUT=600
SCENES=(assets/cornell_box.gltf assets/cornell_box_glass.gltf assets/glass_prism.gltf assets/glass_slab.gltf
        assets/alpha_mask.gltf assets/lights_three.gltf assets/vertex_colors.gltf
        "$SHARED/Duck/Duck.glb" "$SHARED/StanfordBunny/StanfordBunny.glb" "$SHARED/2CylinderEngine/2CylinderEngine.glb"
        "$SHARED/TransmissionTest/TransmissionTest.glb"
        "$SHARED/MetalRoughSpheresNoTextures/MetalRoughSpheresNoTextures.glb")
PARETO_SCENES=(assets/cornell_box_glass.gltf assets/glass_prism.gltf "$SHARED/TransmissionTest/TransmissionTest.glb"
               "$SHARED/MetalRoughSpheresNoTextures/MetalRoughSpheresNoTextures.glb")
PARETO_DEPTHS=0,1,2,4,8
PARETO_MIN_WEIGHTS=0.1,0.01,0.0001
PARETO_SPPS=1,4
# The references converge to a looser bound here: each sample of a depth-8 frame costs lavapipe
# about 0.5 s of dispatches on 2 cores, so the GPU report's 0.001 would take hours.
REFERENCE_FLIP=0.01
BATCH_SCENES=("$SHARED/StanfordBunny/StanfordBunny.glb")
BATCHES=512,2048,8192,16384
COHERENCE_SCENES=("$SHARED/StanfordBunny/StanfordBunny.glb" "$SHARED/2CylinderEngine/2CylinderEngine.glb")
source "$(dirname "$0")/bench_report.sh"
# The report's lavapipe half in docs/: raw records, plots, and the tables (pasted into docs/benchmarks.md).
cp "$OUT/report.jsonl" docs/data/speed-error-lavapipe.jsonl
/usr/bin/python3 tools/bench_plots.py "$OUT/report.jsonl" --out docs/plots --name lavapipe --stat min \
  --tables "$OUT/tables.md" && echo "tables: $OUT/tables.md" >&2
