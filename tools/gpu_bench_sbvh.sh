#!/usr/bin/env bash
# Spatial splits (SBVH, issue 19) in one device call: per scene (StanfordBunny, 2CylinderEngine,
# TransmissionTest, MetalRoughSpheresNoTextures from ${SCENES:-$G/shared/scenes}) the stack
# traversal's M rays/s on eye and incoherent rays (closest hit, 1920x1080, bench --rays) over the
# CPU's binned SAH tree (--bvh sah) and the SBVH (--bvh sbvh), with each tree's SAH cost and
# references, against the driver's ray tracing (--traversal driver) on the same rays.
# Writes $OUT/sbvh.jsonl (one bench record per line, with "tag") and prints a Markdown table.
# Usage on the device: G=<bundle with canopy and shaders> SCENES=<corpus dir> OUT=<dir> bash tools/gpu_bench_sbvh.sh
# A dry run on lavapipe (what QUICK=1 sets; the driver is left out there): DEVICE=lavapipe WIDTH=64 HEIGHT=48 FRAMES=2 SOUP=20000
# With sbvh_table in the bundle ($G/sbvh_table or $G/tools/sbvh_table) it also prints the CPU builds'
# table (SAH cost, references, build ms; the four scenes, and soup:$SOUP where SOUP is set).
set -uo pipefail
G=${G:-$PWD/.gpu}
OUT=${OUT:-/tmp/canopy-bench}
if [ "${QUICK:-0}" = 1 ]; then
  DEVICE=${DEVICE:-lavapipe} WIDTH=${WIDTH:-64} HEIGHT=${HEIGHT:-48} FRAMES=${FRAMES:-2} WARMUP=${WARMUP:-1} SOUP=${SOUP:-20000}
fi
mkdir -p "$OUT/tmp"
jsonl=$OUT/sbvh.jsonl
: > "$jsonl"
failures=0
run() { # tag prefix (the record's bvh, or driver, follows), scene, extra args; one process, --sweep inside
  timeout ${RUN_TIMEOUT:-240} "$G/canopy" bench "$2" --device ${DEVICE:-gpu} --width ${WIDTH:-1920} --height ${HEIGHT:-1080} \
      --frames ${FRAMES:-10} --warmup ${WARMUP:-3} --error off --json "$OUT/tmp/r.json" "${@:3}" > "$OUT/tmp/log" 2>&1 \
    && python3 -c "import json; [print(json.dumps({**r, 'tag': '$1' + ('driver' if r['config']['traversal'] == 'driver' else r['config']['bvh'])})) for r in json.load(open('$OUT/tmp/r.json'))]" >> "$jsonl" \
    || { echo "failed: $1 $2 ${*:3} :: $(tail -1 "$OUT/tmp/log")" >&2; failures=$((failures + 1)); }
}
scenes=()
for n in StanfordBunny 2CylinderEngine TransmissionTest MetalRoughSpheresNoTextures; do
  for f in "${SCENES:-$G/shared/scenes}"/$n/$n.gl*; do [ -f "$f" ] && scenes+=("$f"); done
done
for s in "${scenes[@]}"; do
  for rays in eye incoherent; do
    run $rays- "$s" --rays $rays --traversal stack --sweep bvh=sah,sbvh
    [ "${DEVICE:-gpu}" = gpu ] && run $rays- "$s" --rays $rays --traversal driver
  done
done
python3 - "$jsonl" <<'PY'
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
def name(r):
    sc = r.get("scene")
    n = (sc.get("path") or sc.get("name") or "?") if isinstance(sc, dict) else str(sc)
    return n.split("/")[-1]
table, order = {}, []
for r in rows:
    n = name(r)
    if n not in table: table[n] = {}; order.append(n)
    table[n][r["tag"]] = r
dev = rows[0]["device"]["name"] if rows else "?"
def f(x, fmt="%.1f"): return fmt % x if x is not None else "-"
def rate(x): return "-" if x is None else "%.0f" % x if x >= 100 else "%.3g" % x
print("\n### The SBVH against the binned SAH tree (%s, stack traversal, %sx%s)\n" % (dev, rows[0]["config"]["width"] if rows else "?", rows[0]["config"]["height"] if rows else "?"))
print("| scene | eye Mrays/s sah / sbvh / driver | sbvh / driver | incoherent Mrays/s sah / sbvh / driver | sbvh / driver | SAH cost sah / sbvh | references sah / sbvh |")
print("|---|---:|---:|---:|---:|---:|---:|")
for n in order:
    t = table[n]
    def m(k):
        r = t.get(k)
        return r["rays"]["mrays_per_s"] if r and r.get("rays") else None
    def ratio(a, b): return "%.2fx" % (a / b) if a and b else "-"
    cols = []
    for rays in ("eye", "incoherent"):
        cols.append(" / ".join(rate(m("%s-%s" % (rays, b))) for b in ("sah", "sbvh", "driver")))
        cols.append(ratio(m(rays + "-sbvh"), m(rays + "-driver")))
    bv = lambda b, key: (t.get("eye-" + b, {}).get("bvh") or {}).get(key)
    sah = "%s / %s" % (f(bv("sah", "sah_cost")), f(bv("sbvh", "sah_cost")))
    refs = "%s / %s" % (f(bv("sah", "references"), "%d"), f(bv("sbvh", "references"), "%d"))
    print("| %s | %s | %s | %s | %s | %s | %s |" % (n, cols[0], cols[1], cols[2], cols[3], sah, refs))
PY
# The CPU build (SAH cost, references and build ms of both trees, and a 10^6-triangle soup's build
# time) where the bundle carries tools/sbvh_table (build/tools/sbvh_table).
for t in "$G/sbvh_table" "$G/tools/sbvh_table"; do
  if [ -x "$t" ]; then
    echo; echo "### CPU builds on this host ($(nproc) cores): binned SAH against SBVH"; echo
    timeout ${RUN_TIMEOUT:-240} "$t" "${scenes[@]}" ${SOUP:+soup:$SOUP} || failures=$((failures + 1))
    break
  fi
done
rm -rf "$OUT/tmp"
echo "records: $(wc -l < "$jsonl") in $jsonl; failed runs: $failures"
[ "$failures" -eq 0 ]
