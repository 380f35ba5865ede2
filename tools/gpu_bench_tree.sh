#!/usr/bin/env bash
# The stack traversal over the GPU's LBVH against the same over the CPU-built SAH tree (--bvh sah)
# and the driver's ray tracing, in one device call: eye and incoherent rays (M rays/s) and whole
# frames at depth 4 (GPU ms), 1920x1080, on the traversal issue's scenes carried in
# ${SCENES:-$G/shared/scenes}, the glass box and a static soup of 10^6 triangles. Writes $OUT/tree.jsonl.
# Usage on the device: bash tools/gpu_bench_tree.sh   (after the loader lines of the GPU README);
# a dry run on lavapipe: DEVICE=lavapipe WIDTH=64 HEIGHT=48 bash tools/gpu_bench_tree.sh
set -uo pipefail
G=${G:-$PWD/.gpu}
OUT=${OUT:-/tmp/canopy-bench}
mkdir -p "$OUT/tmp"
jsonl=$OUT/tree.jsonl
: > "$jsonl"
run() { # tag, scene, extra args
  timeout 150 "$G/canopy" bench "$2" --device ${DEVICE:-gpu} --width ${WIDTH:-1920} --height ${HEIGHT:-1080} --frames ${FRAMES:-10} \
      --warmup 3 --error off --json "$OUT/tmp/r.json" "${@:3}" > "$OUT/tmp/log" 2>&1 \
    && python3 -c "import json; [print(json.dumps({**r, 'tag': '$1'})) for r in json.load(open('$OUT/tmp/r.json'))]" >> "$jsonl" \
    || echo "failed: $1 $2 ${*:3} :: $(tail -1 "$OUT/tmp/log")" >&2
}
scenes=()
for n in StanfordBunny 2CylinderEngine TransmissionTest MetalRoughSpheresNoTextures; do
  for f in "${SCENES:-$G/shared/scenes}"/$n/$n.gl*; do [ -f "$f" ] && scenes+=("$f"); done
done
scenes+=("$G/assets/cornell_box_glass.gltf" soup:1000000)
for s in "${scenes[@]}"; do
  for rays in eye incoherent frame; do
    run lbvh "$s" --rays $rays --depth 4
    run sah "$s" --rays $rays --depth 4 --bvh sah
    [ "${DEVICE:-gpu}" = gpu ] && run driver "$s" --rays $rays --depth 4 --traversal driver
  done
done
python3 - "$jsonl" <<'PY'
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
print("%-32s %-10s %-7s %10s %10s %9s %8s" % ("scene", "rays", "tree", "Mrays/s", "gpu ms", "sah cost", "cpu ms"))
for r in rows:
    name = r["scene"].get("path", "?").split("/")[-1] if isinstance(r.get("scene"), dict) else "?"
    f = r["frame"]; ray = r.get("rays", {})
    print("%-32s %-10s %-7s %10.1f %10.3f %9s %8.1f" % (name[-32:], r["config"].get("rays"), r["tag"], ray.get("mrays_per_s") or 0.0,
          f.get("gpu_ms") or 0.0, "%.1f" % r["bvh"]["sah_cost"] if r.get("bvh", {}).get("sah_cost") else "-",
          (f.get("sah_cpu_ms") or 0.0) + (f.get("treelets_cpu_ms") or 0.0)))
PY
rm -rf "$OUT/tmp"
