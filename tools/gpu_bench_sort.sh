#!/usr/bin/env bash
# The radix sort (issue 19, point 4) in one device call: the sort's GPU ms inside the LBVH build
# (`canopy bench soup:N --build-only`, its passes named sort.*: sort.histogram + sort.scatter, or
# sort.local; an older bundle's sort.histogram + sort.scan + sort.scatter) for 1M, 2M, 4M, 8M and
# 16M keys with 30-bit codes (uint32 keys) and 63-bit codes (uint64 keys), per pass; then a sweep
# of the keys per invocation (CANOPY_SORT_ITEMS) at 4M and 16M; and CUB's radix sort through CuPy
# (tools/cub_sort_anchor.py: argsort of uint32 30-bit and uint64 63-bit keys, the same counts) in
# the same call where CuPy is there. Prints a Markdown table at the end.
# Inputs: G = the bundle dir holding canopy and shaders/ (default $PWD/.gpu); OUT = where the
# JSONL and the table go (default /tmp/canopy-bench-sort); QUICK=1 a dry-run size (two small
# soups); DEVICE = --device (gpu; lavapipe for a dry run); LABEL = the table's name for the bundle
# (default: G's folder name); CUB=0 skips CuPy.
# To compare two bundles in one call: G=old OUT=o bash tools/gpu_bench_sort.sh; G=new OUT=n CUB=0 ...
# Dry run here: QUICK=1 DEVICE=lavapipe G=build bash tools/gpu_bench_sort.sh
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
G=${G:-$PWD/.gpu}
OUT=${OUT:-/tmp/canopy-bench-sort}
LABEL=${LABEL:-$(basename "$G")}
mkdir -p "$OUT/tmp"
jsonl=$OUT/sort.jsonl
: > "$jsonl"
failures=0
if [ "${QUICK:-0}" = 1 ]; then sizes="65536 262144"; sweep_sizes="262144"; items="8 16"; frames=3; warmup=1
else sizes="1048576 2097152 4194304 8388608 16777216"; sweep_sizes="4194304 16777216"; items="4 8 12 16"; frames=20; warmup=5; fi
run() { # tag, scene, extra args
  timeout ${RUN_TIMEOUT:-120} "$G/canopy" bench "$2" --device ${DEVICE:-gpu} --build-only --frames $frames --warmup $warmup \
      --json "$OUT/tmp/r.json" "${@:3}" > "$OUT/tmp/log" 2>&1 \
    && python3 -c "import json; [print(json.dumps({**r, 'tag': '$1', 'label': '$LABEL'})) for r in json.load(open('$OUT/tmp/r.json'))]" >> "$jsonl" \
    || { echo "failed: $1 $2 ${*:3} :: $(tail -1 "$OUT/tmp/log")" >&2; failures=$((failures + 1)); }
}
# CUB first: it is the comparison, and it must not be lost to the call's time limit.
if [ "${CUB:-1}" = 1 ] && python3 -c "import cupy" 2>/dev/null; then
  python3 "$here/cub_sort_anchor.py" > "$OUT/cub.json" || { echo "CuPy run failed" >&2; rm -f "$OUT/cub.json"; }
else
  rm -f "$OUT/cub.json"; echo "no CuPy (or CUB=0): no CUB column" >&2
fi
for bits in 30 63; do
  for n in $sizes; do run default "soup:$n" --morton-bits $bits; done
done
for k in $items; do
  for n in $sweep_sizes; do CANOPY_SORT_ITEMS=$k run "items$k" "soup:$n" --morton-bits 30; done
done
python3 - "$jsonl" "$OUT/cub.json" <<'PY' | tee "$OUT/sort.md"
import json, os, sys
rows = [json.loads(l) for l in open(sys.argv[1]) if l.strip()]
cub = json.load(open(sys.argv[2])) if os.path.exists(sys.argv[2]) else None
theirs = {(s["count"], s["key_bits"]): s["argsort_ms"] for s in cub["sorts"]} if cub else {}
def ms(r, prefix):
    return sum(p["ms"] for p in r["frame"]["passes"] if p["name"].startswith(prefix))
def dispatches(r):
    return sum(p.get("dispatches", 1) for p in r["frame"]["passes"] if p["name"].startswith("sort"))
label = rows[0]["label"] if rows else "?"
device = rows[0].get("device", {}).get("name", "?") if rows and isinstance(rows[0].get("device"), dict) else (rows[0].get("device", "?") if rows else "?")
print("Sort of (key, index) pairs inside the LBVH build, bundle `%s`, device %s%s." % (label, device,
      "; CUB: CuPy argsort on %s, same call" % cub["device"] if cub else "; no CUB (CuPy missing or CUB=0)"))
print()
print("| keys | key bits | items | sort ms | histogram ms | scan ms | scatter ms | local ms | dispatches | CUB ms | ratio |")
print("|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|")
for r in rows:
    n = r["scene"]["triangles"]; bits = r["config"]["morton_bits"]
    total = ms(r, "sort"); c = theirs.get((n, bits))
    print("| %d | %d | %s | **%.3f** | %.3f | %.3f | %.3f | %.3f | %d | %s | %s |" % (
        n, bits, r["tag"], total, ms(r, "sort.histogram"), ms(r, "sort.scan"), ms(r, "sort.scatter"), ms(r, "sort.local"),
        dispatches(r), "%.3f" % c if c else "-", "%.2fx" % (total / c) if c and total else "-"))
PY
rm -rf "$OUT/tmp"
echo "records: $(wc -l < "$jsonl") in $jsonl, table in $OUT/sort.md; failed runs: $failures"
[ "$failures" -eq 0 ]
