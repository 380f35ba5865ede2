#!/usr/bin/env bash
# Whole frames before and after a change, in one device call (the GPU-driven frame issue): bundles
# of canopy (../shared/gpu/bundle.sh of each build; VERSIONS="name=folder ...", default
# "base=$BASE new=$NEW") on the same card, 1920x1080, default settings, the frame scenes of
# docs/benchmarks.md plus the glass scenes at depth 4 and an animated million-triangle scene; then,
# with the last version, --frames-in-flight 1, 2 and 3 (a version without the option fails those
# runs alone); the glass box through the treelet traversal and the glass scenes through the
# driver's. Each record is tagged "version". Writes $OUT/frame.jsonl.
# Usage on the device: bash tools/gpu_bench_frame.sh   (after the loader lines of the GPU README);
# a dry run on lavapipe: DEVICE=lavapipe WIDTH=64 HEIGHT=48 bash tools/gpu_bench_frame.sh
set -uo pipefail
BASE=${BASE:-$PWD/.gpu-base}
NEW=${NEW:-$PWD/.gpu}
SCENES=${SCENES:-$NEW/shared/scenes}
OUT=${OUT:-/tmp/canopy-bench}
mkdir -p "$OUT/tmp"
jsonl=$OUT/frame.jsonl
: > "$jsonl"
run() { # version, bundle, scene, extra args
  timeout 150 "$2/canopy" bench "$3" --device ${DEVICE:-gpu} --width ${WIDTH:-1920} --height ${HEIGHT:-1080} --frames ${FRAMES:-10} \
      --warmup 3 --error off --rays frame --json "$OUT/tmp/r.json" "${@:4}" > "$OUT/tmp/log" 2>&1 \
    && python3 -c "import json; [print(json.dumps({**r, 'version': '$1'})) for r in json.load(open('$OUT/tmp/r.json'))]" >> "$jsonl" \
    || echo "failed: $1 $3 ${*:4} :: $(tail -1 "$OUT/tmp/log")" >&2
}
scenes=("$NEW/assets/cornell_box.gltf" "$NEW/assets/cornell_box_glass.gltf" skinned:1000000)
# QUICK=1: the issue's scenes alone (glass, TransmissionTest, CesiumMan, the million-triangle skin).
names="TransmissionTest CesiumMan 2CylinderEngine StanfordBunny"
[ "${QUICK:-0}" = 1 ] && names="TransmissionTest CesiumMan"
for n in $names; do
  for f in "$SCENES"/$n/$n.gl*; do [ -f "$f" ] && scenes+=("$f"); done
done
versions=(${VERSIONS:-base=$BASE new=$NEW})
# Alternate the versions scene by scene, so that a clock change of the card hits them alike.
for s in "${scenes[@]}"; do
  for vb in "${versions[@]}"; do run "${vb%%=*}" "${vb#*=}" "$s" --depth 4; done
done
for vb in "${versions[@]}"; do
  [ "${QUICK:-0}" = 1 ] && break
  run "${vb%%=*}" "${vb#*=}" "$NEW/assets/cornell_box_glass.gltf" --sweep depth=0,8
  run "${vb%%=*}" "${vb#*=}" "$NEW/assets/cornell_box_glass.gltf" --traversal treelet
  # The driver's traversal with transmission (indirect launches of the live slots).
  for s in "$NEW/assets/cornell_box_glass.gltf" "$SCENES"/TransmissionTest/TransmissionTest.gl*; do
    run "${vb%%=*}" "${vb#*=}" "$s" --depth 4 --traversal driver
  done
done
last=${versions[${#versions[@]}-1]}
for s in "$NEW/assets/cornell_box_glass.gltf" skinned:1000000 "$SCENES"/CesiumMan/CesiumMan.gl*; do
  [ "${QUICK:-0}" = 1 ] && break
  run "${last%%=*}-fif" "${last#*=}" "$s" --depth 4 --sweep frames-in-flight=1,2,3
done
python3 - "$jsonl" <<'EOF'
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
print("%-28s %-8s %-5s %-3s %-8s %8s %8s %8s %8s %8s %6s" % ("scene", "trav", "depth", "fif", "ver", "gpu ms", "span ms", "record", "wall ms", "host ms", "iters"))
for r in rows:
    c = r["config"]; f = r["frame"]
    name = r["scene"].get("path", "?").split("/")[-1] if isinstance(r.get("scene"), dict) else "?"
    num = lambda k: f.get(k) if f.get(k) is not None else float("nan")
    print("%-28s %-8s %-5s %-3s %-8s %8.3f %8.3f %8.3f %8.3f %8.3f %6s" % (name[-28:], c.get("traversal"), c.get("depth"),
          c.get("frames_in_flight", "-"), r["version"], num("gpu_ms"), num("gpu_span_ms"), num("record_ms"), num("wall_ms"),
          num("host_ms"), f.get("shade_iterations")))
EOF
rm -rf "$OUT/tmp"
