#!/usr/bin/env bash
# The PLOC and H-PLOC builders (issue 19, point 2) in one device call: per scene (StanfordBunny,
# 2CylinderEngine, TransmissionTest, MetalRoughSpheresNoTextures from ${SCENES:-$G/shared/scenes},
# and a static soup of 10^6 triangles) the GPU build alone (bench --build-only, morton + sort +
# leaves + hierarchy + bounds, or + ploc, or + hploc) of --bvh lbvh, ploc and hploc, and the stack
# traversal's M rays/s on eye and incoherent rays (closest hit, 1920x1080) over the LBVH, the PLOC
# and H-PLOC trees and the CPU's binned SAH tree, with each tree's SAH cost; then skinned:1000000
# (rebuilt every frame): the rebuild alone and the whole frame (rebuild + trace + shade, depth 4)
# with lbvh, ploc and hploc, and the driver's fast-build + trace of the same frames.
# Writes $OUT/ploc.jsonl (one bench record per line, with "tag") and prints a Markdown table.
# Usage on the device: G=<bundle with canopy and shaders> SCENES=<corpus dir> OUT=<dir> bash tools/gpu_bench_ploc.sh
# A dry run on lavapipe (what QUICK=1 sets): DEVICE=lavapipe WIDTH=64 HEIGHT=48 SOUP=20000 SKINNED=20000 FRAMES=2
set -uo pipefail
G=${G:-$PWD/.gpu}
OUT=${OUT:-/tmp/canopy-bench}
if [ "${QUICK:-0}" = 1 ]; then
  DEVICE=${DEVICE:-lavapipe} WIDTH=${WIDTH:-64} HEIGHT=${HEIGHT:-48} SOUP=${SOUP:-20000} SKINNED=${SKINNED:-20000} FRAMES=${FRAMES:-2}
fi
mkdir -p "$OUT/tmp"
jsonl=$OUT/ploc.jsonl
: > "$jsonl"
failures=0
run() { # tag prefix (the record's bvh follows), scene, extra args; one process, --sweep inside
  timeout ${RUN_TIMEOUT:-240} "$G/canopy" bench "$2" --device ${DEVICE:-gpu} --width ${WIDTH:-1920} --height ${HEIGHT:-1080} \
      --frames ${FRAMES:-10} --warmup ${WARMUP:-3} --error off --json "$OUT/tmp/r.json" "${@:3}" > "$OUT/tmp/log" 2>&1 \
    && python3 -c "import json; [print(json.dumps({**r, 'tag': '$1' + ('driver' if r['config']['traversal'] == 'driver' else r['config']['bvh'])})) for r in json.load(open('$OUT/tmp/r.json'))]" >> "$jsonl" \
    || { echo "failed: $1 $2 ${*:3} :: $(tail -1 "$OUT/tmp/log")" >&2; failures=$((failures + 1)); }
}
scenes=()
for n in StanfordBunny 2CylinderEngine TransmissionTest MetalRoughSpheresNoTextures; do
  for f in "${SCENES:-$G/shared/scenes}"/$n/$n.gl*; do [ -f "$f" ] && scenes+=("$f"); done
done
scenes+=(soup:${SOUP:-1000000})
for s in "${scenes[@]}"; do
  run build- "$s" --build-only --traversal stack --sweep bvh=lbvh,ploc,hploc
  for rays in eye incoherent; do
    run $rays- "$s" --rays $rays --traversal stack --sweep bvh=lbvh,ploc,hploc,sah
  done
done
sk=skinned:${SKINNED:-1000000}
run build- $sk --build-only --traversal stack --sweep bvh=lbvh,ploc,hploc
run frame- $sk --rays frame --depth 4 --traversal stack --sweep bvh=lbvh,ploc,hploc
# The driver's fast-build + trace of the same frames (the issue's bar: Canopy at most 0.5x of it).
[ "${DEVICE:-gpu}" = gpu ] && run frame- $sk --rays frame --depth 4 --traversal driver --driver-build fast-build
python3 - "$jsonl" <<'PY'
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
def name(r):
    sc = r.get("scene")
    n = (sc.get("path") or sc.get("name") or "?") if isinstance(sc, dict) else str(sc)
    return n.split("/")[-1]
def passMs(r, p):
    return sum(x["ms"] for x in r["frame"].get("passes", []) if x.get("name") == p)
table, order = {}, []
for r in rows:
    n = name(r)
    if n not in table: table[n] = {}; order.append(n)
    table[n][r["tag"]] = r
dev = rows[0]["device"]["name"] if rows else "?"
def f(x, fmt="%.3f"): return fmt % x if x is not None else "-"
def rate(x): return "-" if x is None else "%.0f" % x if x >= 100 else "%.3g" % x
trees = ("lbvh", "ploc", "hploc")
clusterMs = lambda r, b: passMs(r, b) if b in ("ploc", "hploc") else None
print("\n### PLOC and H-PLOC against the LBVH (%s, stack traversal)\n" % dev)
print("| scene | build ms lbvh / ploc / hploc | of it ploc / hploc ms | eye Mrays/s lbvh / ploc / hploc / sah | incoherent Mrays/s lbvh / ploc / hploc / sah | SAH cost lbvh / ploc / hploc / sah |")
print("|---|---:|---:|---:|---:|---:|")
for n in order:
    t = table[n]
    if "frame-lbvh" in t: continue
    g = lambda k, fn: fn(t[k]) if k in t else None
    build = " / ".join(f(g("build-" + b, lambda r: r["frame"]["gpu_ms"])) for b in trees)
    own = " / ".join(f(g("build-" + b, lambda r: passMs(r, b))) for b in ("ploc", "hploc"))
    mr = lambda rays: " / ".join(rate(g("%s-%s" % (rays, b), lambda r: r["rays"]["mrays_per_s"])) for b in trees + ("sah",))
    sah = " / ".join(f(g("eye-%s" % b, lambda r: r["bvh"]["sah_cost"]), "%.1f") for b in trees + ("sah",))
    print("| %s | %s | %s | %s | %s | %s |" % (n, build, own, mr("eye"), mr("incoherent"), sah))
for n in order:
    t = table[n]
    if "frame-lbvh" not in t: continue
    drv = t.get("frame-driver")
    print("\n| %s (animated) | rebuild ms | of it ploc / hploc ms | frame ms (rebuild + trace + shade, depth 4) | frame / driver's | SAH cost |" % n)
    print("|---|---:|---:|---:|---:|---:|")
    for b in trees + ("driver",):
        br = t.get("build-" + b); fr = t.get("frame-" + b)
        if not br and not fr: continue
        ratio = fr["frame"]["gpu_ms"] / drv["frame"]["gpu_ms"] if fr and drv else None
        print("| %s | %s | %s | %s | %s | %s |" % (b, f(br["frame"]["gpu_ms"] if br else None), f(clusterMs(br, b) if br else None),
              f(fr["frame"]["gpu_ms"] if fr else None), f(ratio, "%.2fx"), f((fr.get("bvh") or {}).get("sah_cost") if fr else None, "%.1f")))
PY
rm -rf "$OUT/tmp"
echo "records: $(wc -l < "$jsonl") in $jsonl; failed runs: $failures"
[ "$failures" -eq 0 ]
