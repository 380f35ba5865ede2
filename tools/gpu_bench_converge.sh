#!/usr/bin/env bash
# The converged reference of the speed-against-error report (issue 18, point 9) in one device call:
# for each Pareto scene of tools/gpu_bench_report.sh, the reference's ladder (tools/canopy/
# bench_error.h: 1, 2, 4, ... samples at --depth 8 and the smallest --min-weight, until a doubling
# changes FLIP by under 0.001, at most MAX_SPP samples, default 65536) and the FLIP change of every doubling, with
# the sampled lights' Owen-scrambled Sobol numbers and the Sobol sub-pixel offsets
# (docs/shading.md). 640x360: up to 4096 depth-8 samples and 12 FLIPs on the host per scene, which
# at 1080p would take the five scenes past two minutes; one bench run per scene at the defaults.
# Inputs: G (the bundle: canopy, shaders, assets), SCENES (the corpus, default $G/shared/scenes),
# OUT (where converge.jsonl and converge.md go), QUICK=1 (a dry run: 32x32, bound 0.05).
# Usage on the device: bash tools/gpu_bench_converge.sh   (after the loader lines of the GPU README);
# a dry run on lavapipe: DEVICE=lavapipe QUICK=1 G=build SCENES=../shared/scenes bash tools/gpu_bench_converge.sh
# (with G=build the assets come from the source tree).
set -uo pipefail
G=${G:-$PWD/.gpu}
SCENES=${SCENES:-$G/shared/scenes}
OUT=${OUT:-/tmp/canopy-bench}
DEVICE=${DEVICE:-gpu}
WIDTH=${WIDTH:-640} HEIGHT=${HEIGHT:-360} BOUND=${BOUND:-0.001} MAX_SPP=${MAX_SPP:-65536}
if [ "${QUICK:-0}" = 1 ]; then WIDTH=32 HEIGHT=32 BOUND=0.05; fi
ASSETS=$G/assets
[ -d "$ASSETS" ] || ASSETS=assets
mkdir -p "$OUT/tmp"
jsonl=$OUT/converge.jsonl
: > "$jsonl"
failures=0
for s in "$ASSETS/cornell_box_glass.gltf" "$ASSETS/glass_prism.gltf" "$SCENES/TransmissionTest/TransmissionTest.glb" \
         "$SCENES/TransmissionRoughnessTest/TransmissionRoughnessTest.glb" \
         "$SCENES/MetalRoughSpheresNoTextures/MetalRoughSpheresNoTextures.glb"; do
  [ -f "$s" ] || { echo "skipped (not here): $s" >&2; continue; }
  t0=$SECONDS
  if timeout ${RUN_TIMEOUT:-100} "$G/canopy" bench "$s" --device "$DEVICE" --width "$WIDTH" --height "$HEIGHT" --frames 1 \
       --warmup 0 --reference-flip "$BOUND" --reference-max-spp "$MAX_SPP" --json "$OUT/tmp/r.json" > "$OUT/tmp/log" 2>&1; then
    python3 -c "import json, sys; [print(json.dumps({**r, 'wall_s': int(sys.argv[2])})) for r in json.load(open(sys.argv[1]))]" \
      "$OUT/tmp/r.json" $((SECONDS - t0)) >> "$jsonl"
  else
    echo "failed: $s :: $(tail -1 "$OUT/tmp/log")" >&2
    failures=$((failures + 1))
  fi
done
python3 - "$jsonl" "$BOUND" > "$OUT/converge.md" <<'EOF'
import json, os, sys
bound = float(sys.argv[2])
rows = [json.loads(l) for l in open(sys.argv[1])]
device = rows[0]["device"]["name"] if rows else "?"
print(f"Converged references on {device}, {rows[0]['config']['width']}x{rows[0]['config']['height']}, bound {bound}" if rows else "no records")
print()
print("| scene | reference spp | last doubling's FLIP change | converged | FLIP change per doubling (2, 4, 8, ...) | defaults' FLIP | s |")
print("|---|---|---|---|---|---|---|")
for r in rows:
    ref = r["error"]["reference"]
    ladder = ref.get("ladder") or []
    change = ref["converged_flip"]
    print(f"| {os.path.basename(r['scene']['path'])} | {ref['spp']} | {change:.4f} | {'yes' if change < bound else 'no'} | "
          f"{' '.join(f'{x:.4f}' for x in ladder)} | {r['error']['flip']:.4f} | {r['wall_s']} |")
EOF
cat "$OUT/converge.md"
rm -rf "$OUT/tmp"
[ "$failures" = 0 ]
