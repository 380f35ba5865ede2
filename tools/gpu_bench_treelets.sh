#!/usr/bin/env bash
# Treelets beyond the L2 (issue 19, point 5) in one device call: scenes whose tree and triangles
# are many times the GPU's 50 MB L2 (soup:4000000, soup:16000000, city:4000000 and, while the
# time allows, city:16000000), with eye, incoherent and diffuse (secondary: one bounce from each
# eye hit) rays, closest hit, 1920x1080 rays per set (the 16M regimes while the call's time allows); the stack traversal over the LBVH
# against the treelet traversal (the report's rounds) with the knobs of its future work off and
# on: by default --treelet-leaf-shuffle (the leaf pool; persistent workgroups and fused queue
# building were measured before, docs/benchmarks.md). M rays/s by the GPU's timestamps; a
# Markdown table with a verdict per regime (the best treelet variant against the best other
# traversal) and each knob's ratio on / off. Writes $OUT/treelets.jsonl (one bench record per
# line) and $OUT/treelets.md.
#
# Inputs: G (the bundle dir holding canopy and shaders; default $PWD/.gpu), OUT (default
# /tmp/canopy-bench), QUICK=1 (a dry run: small scenes, 64x48 rays, lavapipe), SAH=1 (also the
# stack traversal over the CPU-built SAH tree at 4M: its build costs ~3 s per 1M triangles of
# host time on the development machine, once per process, so it is off by default), BUDGET (the
# seconds the call may take: a 16M regime runs only where its predicted time, the slower 4M
# regime's times 4, ends before it; default 110; QUICK=1 runs every regime), TRAVERSALS (default
# stack,treelet; stack,wide,treelet adds the wide traversal), KNOBS (the treelet knobs swept off
# and on, default treelet-leaf-shuffle; "treelet-persistent treelet-fused-queues
# treelet-leaf-shuffle" sweeps all three, every combination: eight treelet runs per ray set, and
# the other traversals run as often, so the 4M regimes alone take ~4x as long), EXTRA (more
# canopy bench arguments for every run, e.g. "--treelet-fused-queues on").
# Usage on the device: bash tools/gpu_bench_treelets.sh   (after the loader lines of the GPU README);
# on lavapipe: QUICK=1 bash tools/gpu_bench_treelets.sh
set -uo pipefail
G=${G:-$PWD/.gpu}
OUT=${OUT:-/tmp/canopy-bench}
mkdir -p "$OUT/tmp"
jsonl=$OUT/treelets.jsonl
: > "$jsonl"
failures=0
if [ "${QUICK:-0}" = 1 ]; then
  DEVICE=${DEVICE:-lavapipe}; WIDTH=${WIDTH:-64}; HEIGHT=${HEIGHT:-48}; FRAMES=${FRAMES:-1}; WARMUP=${WARMUP:-0}
  SMALL=${SMALL:-20000}; LARGE=${LARGE:-60000}; BUDGET=${BUDGET:-100000}
else
  DEVICE=${DEVICE:-gpu}; WIDTH=${WIDTH:-1920}; HEIGHT=${HEIGHT:-1080}; FRAMES=${FRAMES:-5}; WARMUP=${WARMUP:-2}
  SMALL=${SMALL:-4000000}; LARGE=${LARGE:-16000000}
fi
run() { # scene, rays, extra args; one process, the sweeps inside (the scene made and its tree built once)
  timeout ${RUN_TIMEOUT:-200} "$G/canopy" bench "$1" --device $DEVICE --width $WIDTH --height $HEIGHT \
      --frames $FRAMES --warmup $WARMUP --error off --rays "$2" --json "$OUT/tmp/r.json" "${@:3}" > "$OUT/tmp/log" 2>&1 \
    && python3 -c "import json; [print(json.dumps(r)) for r in json.load(open('$OUT/tmp/r.json'))]" >> "$jsonl" \
    || { echo "failed: $1 $2 ${*:3} :: $(tail -1 "$OUT/tmp/log")" >&2; failures=$((failures + 1)); }
}
TRAVERSALS=${TRAVERSALS:-stack,treelet}
KNOBS=${KNOBS:-treelet-leaf-shuffle}
sweeps=()
for k in $KNOBS; do sweeps+=(--sweep "$k=off,on"); done
regime() { # scene: every ray set; the traversals, treelet with each knob (the traversal varies slowest,
           # so the treelets are cut once; the other traversals' runs of the knob sweep are the same run, kept once)
  for rays in eye incoherent diffuse; do
    run "$1" $rays --bvh lbvh --sweep traversal=$TRAVERSALS "${sweeps[@]}" ${EXTRA:-}
    [ "${SAH:-0}" = 1 ] && [ "$1" = "soup:$SMALL" -o "$1" = "city:$SMALL" ] && run "$1" $rays --bvh sah --traversal stack
  done
  echo "$1: done at ${SECONDS}s" >&2
}
# The 4M regimes always; a 16M regime only where the call's time allows it: predicted as the
# slower 4M regime's time scaled by the triangle ratio, it must end before BUDGET seconds.
start=$SECONDS; regime soup:$SMALL; d1=$((SECONDS - start))
start=$SECONDS; regime city:$SMALL; d2=$((SECONDS - start))
per=$(( (d1 > d2 ? d1 : d2) * LARGE / SMALL ))
for s in soup:$LARGE city:$LARGE; do
  if [ $((SECONDS + per)) -lt "${BUDGET:-110}" ]; then regime $s
  else echo "$s skipped: ${SECONDS}s spent, ~${per}s more predicted (BUDGET ${BUDGET:-110})" >&2; fi
done
python3 - "$jsonl" > "$OUT/treelets.md" <<'PY'
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
if not rows:
    sys.exit("no records")
knobs = [("treelet_persistent", "persistent"), ("treelet_fused_queues", "fused"), ("treelet_leaf_shuffle", "shuffle")]
def variant(r):
    c = r["config"]
    if c["traversal"] != "treelet":
        return None if any(c.get(k) for k, _ in knobs) else c["traversal"] + "-" + c["bvh"]
    return "treelet" + "".join("+" + short for k, short in knobs if c.get(k))
cols = ["stack-lbvh", "stack-sah", "wide-lbvh"]
for mask in range(8):
    cols.append("treelet" + "".join("+" + knobs[i][1] for i in range(3) if mask >> i & 1))
regimes, order = {}, []
for r in rows:
    v = variant(r)
    if v is None:
        continue
    sc = r["scene"]
    key = (sc.get("path", "?").split("/")[-1], sc.get("triangles", 0), r["config"]["rays"])
    if key not in regimes:
        regimes[key] = {"bvh": r.get("bvh") or {}}
        order.append(key)
    regimes[key][v] = (r.get("rays") or {}).get("mrays_per_s") or 0.0
    if v.startswith("treelet"):
        regimes[key].setdefault("rounds", {})[v] = (r.get("traversal") or {}).get("queue_rounds")
dev = rows[0].get("device") or {}
print("Device: %s (%s), %sx%s rays per set, median of %s frames after %s warm-up; M rays/s (GPU timestamps)." % (
    dev.get("name", "?"), dev.get("driver", "?"), rows[0]["config"]["width"], rows[0]["config"]["height"],
    rows[0]["config"]["frames"], rows[0]["config"]["warmup"]))
print()
present = [c for c in cols if any(c in regimes[k] for k in order)]
# Each knob's effect: the geometric mean over the other knobs' settings of (knob on / knob off).
swept = [short for k, short in knobs if any(("+" + short) in c for c in present)]
def effect(g, short):
    import math
    logs = [math.log(g[c] / g[c.replace("+" + short, "")]) for c in present
            if ("+" + short) in c and c in g and g.get(c.replace("+" + short, ""), 0) > 0 and g[c] > 0]
    return "%.2f" % math.exp(sum(logs) / len(logs)) if logs else "-"
print("| scene | triangles | tree + triangles MB | rays | " + " | ".join(present) + "".join(" | %s on / off" % s for s in swept) +
      " | best treelet / best other | verdict |")
print("|---|---:|---:|---|" + "---:|" * (len(present) + len(swept)) + "---:|---|")
for k in order:
    g = regimes[k]
    b = g["bvh"]
    mb = (b.get("nodes", 0) * 64 + b.get("leaves", 0) * 8 + k[1] * (48 + 4)) / 1e6
    others = {c: g[c] for c in present if c in g and not c.startswith("treelet")}
    treelets = {c: g[c] for c in present if c in g and c.startswith("treelet")}
    cells = ["%.0f" % g[c] if c in g and g[c] >= 10 else ("%.2f" % g[c] if c in g else "-") for c in present]
    if others and treelets:
        bo, bt = max(others, key=others.get), max(treelets, key=treelets.get)
        ratio = treelets[bt] / others[bo] if others[bo] > 0 else 0.0
        verdict = ("**%s wins** (%.2fx %s)" % (bt, ratio, bo)) if ratio > 1.0 else ("%s wins (best treelet: %s)" % (bo, bt))
        rtext = "%.2f" % ratio
    else:
        rtext, verdict = "-", "-"
    print("| %s | %d | %.0f | %s | %s | %s%s | %s |" % (k[0], k[1], mb, k[2], " | ".join(cells),
          "".join(effect(g, s) + " | " for s in swept), rtext, verdict))
PY
cat "$OUT/treelets.md"
rm -rf "$OUT/tmp"
echo "records: $(wc -l < "$jsonl") in $jsonl; table in $OUT/treelets.md; failed runs: $failures; ${SECONDS}s"
[ "$failures" -eq 0 ]
