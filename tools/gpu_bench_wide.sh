#!/usr/bin/env bash
# The wide BVH (issue 19, point 3) in one device call: the stack traversal (over the SAH tree and
# over the LBVH), the wide traversal (the 8-wide BVH collapsed on the GPU from the SAH tree and from
# the LBVH) and the driver's ray tracing; eye and incoherent rays (M rays/s, closest hit) and whole
# frames at depth 4 (GPU ms), 1920x1080, on StanfordBunny, 2CylinderEngine, TransmissionTest,
# MetalRoughSpheresNoTextures (from ${SCENES:-$G/shared/scenes}) and a static soup of 10^6
# triangles; then the build alone (bench --build-only): the LBVH, the LBVH + its collapse, the
# collapse of the SAH tree, and the same on skinned:1000000 (rebuilt every frame). Writes
# $OUT/wide.jsonl (one bench record per line, with "tag") and prints a table.
# Usage on the device: bash tools/gpu_bench_wide.sh   (after the loader lines of the GPU README);
# a dry run on lavapipe: DEVICE=lavapipe WIDTH=64 HEIGHT=48 SOUP=20000 SKINNED=20000 bash tools/gpu_bench_wide.sh
set -uo pipefail
G=${G:-$PWD/.gpu}
OUT=${OUT:-/tmp/canopy-bench}
mkdir -p "$OUT/tmp"
jsonl=$OUT/wide.jsonl
: > "$jsonl"
failures=0
run() { # tag (a prefix: the record's traversal-bvh follows), scene, extra args; one process, --sweep inside
  timeout ${RUN_TIMEOUT:-240} "$G/canopy" bench "$2" --device ${DEVICE:-gpu} --width ${WIDTH:-1920} --height ${HEIGHT:-1080} \
      --frames ${FRAMES:-10} --warmup 3 --error off --json "$OUT/tmp/r.json" "${@:3}" > "$OUT/tmp/log" 2>&1 \
    && python3 -c "import json; [print(json.dumps({**r, 'tag': '$1' + r['config']['traversal'] + ('' if r['config']['traversal'] == 'driver' else '-' + r['config']['bvh'])})) for r in json.load(open('$OUT/tmp/r.json'))]" >> "$jsonl" \
    || { echo "failed: $1 $2 ${*:3} :: $(tail -1 "$OUT/tmp/log")" >&2; failures=$((failures + 1)); }
}
scenes=()
for n in StanfordBunny 2CylinderEngine TransmissionTest MetalRoughSpheresNoTextures; do
  for f in "${SCENES:-$G/shared/scenes}"/$n/$n.gl*; do [ -f "$f" ] && scenes+=("$f"); done
done
scenes+=(soup:${SOUP:-1000000})
for s in "${scenes[@]}"; do
  for rays in eye incoherent frame; do
    # stack-sah, stack-lbvh, wide-sah, wide-lbvh in one process (the sweep varies the first slowest)
    run "" "$s" --rays $rays --depth 4 --sweep traversal=stack,wide --sweep bvh=sah,lbvh
    [ "${DEVICE:-gpu}" = gpu ] && run "" "$s" --rays $rays --depth 4 --traversal driver
  done
  # The build alone: the LBVH (stack), then with the wide traversal the collapse of the LBVH (a
  # static scene builds its LBVH once, in the warm-up: the timed builds are the collapse alone),
  # and the collapse of the SAH tree (built once on the CPU, before the timed builds).
  run build- "$s" --build-only --bvh lbvh --sweep traversal=stack,wide
  run build- "$s" --build-only --traversal wide --bvh sah
done
# An animated scene: the LBVH rebuilt (and collapsed) every frame, alone and with the frame's trace.
sk=skinned:${SKINNED:-1000000}
run build- $sk --build-only --bvh lbvh --sweep traversal=stack,wide
run "" $sk --rays frame --depth 4 --bvh lbvh --sweep traversal=stack,wide
[ "${DEVICE:-gpu}" = gpu ] && run "" $sk --rays frame --depth 4 --traversal driver --driver-build fast-build
python3 - "$jsonl" <<'PY'
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
print("%-30s %-11s %-15s %10s %10s %12s %9s %9s" % ("scene", "rays", "tag", "Mrays/s", "gpu ms", "collapse ms", "wide nodes", "children"))
for r in rows:
    sc = r.get("scene")
    name = (sc.get("path") or sc.get("name") or "?") if isinstance(sc, dict) else str(sc)
    name = name.split("/")[-1]
    f = r.get("frame", {}); ray = r.get("rays") or {}
    collapse = next((p["ms"] for p in f.get("passes", []) if p.get("name") == "wide_collapse"), None)
    wide = (r.get("bvh") or {}).get("wide") or {}
    print("%-30s %-11s %-15s %10.1f %10.3f %12s %9s %9s" % (name[-30:], "build" if r["tag"].startswith("build") else r["config"].get("rays"),
          r["tag"], ray.get("mrays_per_s") or 0.0, f.get("gpu_ms") or 0.0, "%.3f" % collapse if collapse is not None else "-",
          wide.get("nodes", "-"), "%.2f" % wide["children_per_node"] if "children_per_node" in wide else "-"))
PY
rm -rf "$OUT/tmp"
echo "records: $(wc -l < "$jsonl") in $jsonl; failed runs: $failures"
[ "$failures" -eq 0 ]
