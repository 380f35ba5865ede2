#!/usr/bin/env bash
# What the picture costs (the picture issue's must-show): the 1080p frame scenes of
# docs/benchmarks.md ("The frame scenes at this session's end": the Cornell boxes, the animated
# million-triangle skin and the corpus scenes below), --depth 4, at the defaults (environment
# light, emissive triangles as lights, transmissive shadows, tone mapping) against the same
# scenes with `--environment none --tonemap clamp --spp 1`, alternating scene by scene on one card.
# Each record is tagged "picture": "defaults" or "flat". Writes $OUT/picture.jsonl.
# Usage on the device: G=.gpu-new SCENES=.gpu/shared/scenes bash tools/gpu_bench_picture.sh
# A dry run on lavapipe: DEVICE=lavapipe WIDTH=64 HEIGHT=48 FRAMES=2 bash tools/gpu_bench_picture.sh
set -uo pipefail
G=${G:-$PWD/.gpu}
SCENES=${SCENES:-$G/shared/scenes}
OUT=${OUT:-/tmp/canopy-bench}
mkdir -p "$OUT/tmp"
jsonl=$OUT/picture.jsonl
: > "$jsonl"
run() { # tag, scene, extra args
  timeout 150 "$G/canopy" bench "$2" --device ${DEVICE:-gpu} --width ${WIDTH:-1920} --height ${HEIGHT:-1080} \
      --frames ${FRAMES:-10} --warmup 3 --error off --depth 4 --json "$OUT/tmp/r.json" "${@:3}" > "$OUT/tmp/log" 2>&1 \
    && python3 -c "import json; [print(json.dumps({**r, 'picture': '$1'})) for r in json.load(open('$OUT/tmp/r.json'))]" >> "$jsonl" \
    || echo "failed: $1 $2 ${*:3} :: $(tail -1 "$OUT/tmp/log")" >&2
}
scenes=("$G/assets/cornell_box.gltf" "$G/assets/cornell_box_glass.gltf" skinned:1000000)
for n in TransmissionTest CesiumMan 2CylinderEngine StanfordBunny CornellBox WaterBottle; do
  for f in "$SCENES"/$n/$n.gl*; do [ -f "$f" ] && scenes+=("$f"); done
done
for s in "${scenes[@]}"; do
  run defaults "$s"
  run flat "$s" --environment none --tonemap clamp --spp 1
done
python3 - "$jsonl" <<'PY'
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
by = {}
for r in rows:
    name = r["scene"].get("path", "?").split("/")[-1]
    by.setdefault(name, {})[r["picture"]] = r
print("%-28s %10s %10s %7s %12s %12s" % ("scene", "flat ms", "default ms", "ratio", "flat rays", "default rays"))
for name, v in by.items():
    f, d = v.get("flat"), v.get("defaults")
    if not f or not d: continue
    fm, dm = f["frame"]["gpu_ms"], d["frame"]["gpu_ms"]
    print("%-28s %10.3f %10.3f %7.2f %12d %12d" % (name[-28:], fm, dm, dm / fm, f["rays"]["total"], d["rays"]["total"]))
PY
rm -rf "$OUT/tmp"
