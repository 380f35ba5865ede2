#!/usr/bin/env bash
# The wide BVH (issue 19, point 3) in one device call, old against new: the stack traversal over
# the SAH tree (stack-sah), the wide traversal (the 8-wide BVH collapsed on the GPU from the SAH
# tree, wide-sah) of this bundle and, with OLD, of an older bundle (old-wide-sah), and the driver's
# ray tracing; eye and incoherent rays (M rays/s, closest hit), 1920x1080, on StanfordBunny,
# 2CylinderEngine, TransmissionTest, MetalRoughSpheresNoTextures (from ${SCENES:-$G/shared/scenes})
# and a static soup of 10^6 triangles; with each wide record the tree's child fill (children per
# node) and depth. FULL=1 adds what the first version of this script measured: the LBVH beside the
# SAH tree, whole frames at depth 4 (GPU ms), the build alone (bench --build-only: the LBVH, the
# LBVH + its collapse, the collapse of the SAH tree) and skinned:1000000 (rebuilt every frame).
# Writes $OUT/wide.jsonl (one bench record per line, with "tag") and prints the tables.
# Inputs: G (the bundle dir holding canopy and shaders; default ./.gpu), OLD (an older bundle, or
# unset), SCENES (the corpus dir), OUT (default /tmp/canopy-bench), QUICK=1 a dry-run size
# (lavapipe, 64x48, 2 frames, soup of 20000, no driver).
# Usage on the device: G=new OLD=old bash tools/gpu_bench_wide.sh   (after the loader lines of the GPU README);
# a dry run: G=build OLD=build QUICK=1 SCENES=../shared/scenes bash tools/gpu_bench_wide.sh
set -uo pipefail
G=${G:-$PWD/.gpu}
OLD=${OLD:-}
OUT=${OUT:-/tmp/canopy-bench}
if [ "${QUICK:-0}" = 1 ]; then
  DEVICE=${DEVICE:-lavapipe} WIDTH=${WIDTH:-64} HEIGHT=${HEIGHT:-48} FRAMES=${FRAMES:-2} SOUP=${SOUP:-20000} SKINNED=${SKINNED:-20000}
fi
DEVICE=${DEVICE:-gpu}
mkdir -p "$OUT/tmp"
jsonl=$OUT/wide.jsonl
: > "$jsonl"
failures=0
start=$(date +%s)
run() { # bundle dir, tag prefix (the record's traversal-bvh follows), scene, extra args; one process, --sweep inside
  timeout ${RUN_TIMEOUT:-240} "$1/canopy" bench "$3" --device $DEVICE --width ${WIDTH:-1920} --height ${HEIGHT:-1080} \
      --frames ${FRAMES:-10} --warmup 3 --error off --json "$OUT/tmp/r.json" "${@:4}" > "$OUT/tmp/log" 2>&1 \
    && python3 -c "import json; [print(json.dumps({**r, 'tag': '$2' + r['config']['traversal'] + ('' if r['config']['traversal'] == 'driver' else '-' + r['config']['bvh'])})) for r in json.load(open('$OUT/tmp/r.json'))]" >> "$jsonl" \
    || { echo "failed: $1 $2 $3 ${*:4} :: $(tail -1 "$OUT/tmp/log")" >&2; failures=$((failures + 1)); }
}
scenes=()
for n in StanfordBunny 2CylinderEngine TransmissionTest MetalRoughSpheresNoTextures; do
  for f in "${SCENES:-$G/shared/scenes}"/$n/$n.gl*; do [ -f "$f" ] && scenes+=("$f"); done
done
scenes+=(soup:${SOUP:-1000000})
bvhs=sah
rays="eye incoherent"
[ "${FULL:-0}" = 1 ] && bvhs=sah,lbvh && rays="eye incoherent frame"
for s in "${scenes[@]}"; do
  for r in $rays; do
    run "$G" "" "$s" --rays $r --depth 4 --sweep traversal=stack,wide --sweep bvh=$bvhs
    [ -n "$OLD" ] && run "$OLD" old- "$s" --rays $r --depth 4 --traversal wide --sweep bvh=$bvhs
    [ "$DEVICE" = gpu ] && run "$G" "" "$s" --rays $r --depth 4 --traversal driver
  done
  if [ "${FULL:-0}" = 1 ]; then
    # The build alone: the LBVH (stack), then with the wide traversal the collapse of the LBVH (a
    # static scene builds its LBVH once, in the warm-up: the timed builds are the collapse alone),
    # and the collapse of the SAH tree (built once on the CPU, before the timed builds).
    run "$G" build- "$s" --build-only --bvh lbvh --sweep traversal=stack,wide
    run "$G" build- "$s" --build-only --traversal wide --bvh sah
    [ -n "$OLD" ] && run "$OLD" old-build- "$s" --build-only --traversal wide --sweep bvh=sah,lbvh
  fi
done
if [ "${FULL:-0}" = 1 ]; then
  # An animated scene: the LBVH rebuilt (and collapsed) every frame, alone and with the frame's trace.
  sk=skinned:${SKINNED:-1000000}
  run "$G" build- $sk --build-only --bvh lbvh --sweep traversal=stack,wide
  run "$G" "" $sk --rays frame --depth 4 --bvh lbvh --sweep traversal=stack,wide
  [ -n "$OLD" ] && run "$OLD" old- $sk --rays frame --depth 4 --bvh lbvh --traversal wide
  [ "$DEVICE" = gpu ] && run "$G" "" $sk --rays frame --depth 4 --traversal driver --driver-build fast-build
fi
python3 - "$jsonl" <<'PY'
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
def scene_name(r):
    sc = r.get("scene")
    name = (sc.get("path") or sc.get("name") or "?") if isinstance(sc, dict) else str(sc)
    return name.split("/")[-1]
def wide(r): return (r.get("bvh") or {}).get("wide") or {}
def collapse_ms(r):
    return next((p["ms"] for p in r.get("frame", {}).get("passes", []) if p.get("name") == "wide_collapse"), None)
# Every record.
print("%-30s %-11s %-19s %10s %10s %12s %9s %9s %6s" % ("scene", "rays", "tag", "Mrays/s", "gpu ms", "collapse ms", "wide nodes", "children", "depth"))
for r in rows:
    f = r.get("frame", {}); ray = r.get("rays") or {}; w = wide(r); c = collapse_ms(r)
    print("%-30s %-11s %-19s %10.1f %10.3f %12s %9s %9s %6s" % (scene_name(r)[-30:], "build" if "build" in r["tag"] else r["config"].get("rays"),
          r["tag"], ray.get("mrays_per_s") or 0.0, f.get("gpu_ms") or 0.0, "%.3f" % c if c is not None else "-",
          w.get("nodes", "-"), "%.2f" % w["children_per_node"] if "children_per_node" in w else "-", w.get("depth", "-")))
# Old against new, one row per scene and ray set: M rays/s (frames: GPU ms), the ratios (above 1:
# wide-sah faster) and the wide trees' fill.
cells = {}
for r in rows:
    if "build" in r["tag"]: continue
    cells.setdefault((scene_name(r), r["config"].get("rays")), {})[r["tag"]] = r
print()
print("| scene | rays | stack-sah | old-wide-sah | wide-sah | driver | wide-sah / old | wide-sah / stack-sah | wide-sah / driver | children per node old -> new | depth old -> new |")
print("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
for (name, rays), t in cells.items():
    frame = rays == "frame"
    def v(tag):
        r = t.get(tag)
        if r is None: return None
        return (r.get("frame") or {}).get("gpu_ms") if frame else (r.get("rays") or {}).get("mrays_per_s")
    def fmt(x): return "-" if x is None else ("%.3f" % x if frame or x < 10 else "%.0f" % x)
    def ratio(a, b):
        if a is None or b is None or not a or not b: return "-"
        return "%.2fx" % ((b / a) if frame else (a / b))  # > 1: wide faster
    def fill(tag):
        w = wide(t[tag]) if tag in t else {}
        return ("%.2f" % w["children_per_node"], str(w.get("depth", "-"))) if "children_per_node" in w else ("-", "-")
    (fo, do), (fn, dn) = fill("old-wide-sah"), fill("wide-sah")
    print("| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s -> %s | %s -> %s |" % (name, rays + (" ms" if frame else ""), fmt(v("stack-sah")),
          fmt(v("old-wide-sah")), fmt(v("wide-sah")), fmt(v("driver")), ratio(v("wide-sah"), v("old-wide-sah")), ratio(v("wide-sah"), v("stack-sah")),
          ratio(v("wide-sah"), v("driver")), fo, fn, do, dn))
PY
rm -rf "$OUT/tmp"
echo "records: $(wc -l < "$jsonl") in $jsonl; failed runs: $failures; $(( $(date +%s) - start )) s"
[ "$failures" -eq 0 ]
