#!/usr/bin/env bash
# The radix sort (issue 19, point 4) in one device call: the sort's GPU ms inside the LBVH build
# (`canopy bench soup:N --build-only`, its passes named sort.*: sort.histogram + sort.scatter, or
# sort.local) for 1M, 4M and 16M keys with 30-bit codes (uint32 keys) and 63-bit codes (uint64
# keys), for every variant of the sort (VARIANTS below: environment knobs read by
# engine/passes/radix_sort.cpp), and first CUB's radix sort through CuPy
# (tools/cub_sort_anchor.py: argsort of uint32 30-bit and uint64 63-bit keys, the same counts) in
# the same call where CuPy is there. Each soup is generated once per variant: one process sorts
# both key widths (--sweep morton-bits=30,63). Prints Markdown tables at the end: the whole sort
# per variant and count against CUB, then each run's passes.
# Inputs: G = the bundle dir holding canopy and shaders/ (default $PWD/.gpu); OUT = where the
# JSONL and the tables go (default /tmp/canopy-bench-sort); QUICK=1 a dry-run size (small soups,
# few frames); DEVICE = --device (gpu; lavapipe for a dry run); LABEL = the table's name for the
# bundle (default: G's folder name); CUB=0 skips CuPy; VARIANTS = "tag:KNOB=V,KNOB=V tag2:..." to
# replace the list (tag "default:" runs with no knob).
# To compare two bundles in one call: G=old OUT=o VARIANTS=default: bash tools/gpu_bench_sort.sh; G=new OUT=n CUB=0 ...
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
if [ "${QUICK:-0}" = 1 ]; then sizes="20000 65536"; frames=2; warmup=1; budget=${BUDGET_S:-600}
else sizes="1048576 4194304 16777216"; frames=10; warmup=3; budget=${BUDGET_S:-140}; fi
# The variants (docs/benchmarks.md, "The radix sort"): RANK = the ranking (ballot: read, subgroup
# barrier, write; atomic: the peer leader's shared atomic add and a shuffle), WORDS = keys in
# 32-bit registers (1), POLL = the look-back's polls (atomic: atomicOr; load: relaxed loads),
# DIGIT_BITS = bits per pass (10: 3 passes for 30-bit codes, 7 for 63-bit), ITEMS = keys per
# invocation (the default 12). The likeliest winners first: the runs go count by count, and past
# BUDGET_S seconds (default 140; QUICK 600) the rest are skipped and counted as failures.
AW=CANOPY_SORT_RANK=atomic,CANOPY_SORT_WORDS=1
VARIANTS=${VARIANTS:-"default: atomic-words:$AW atomic-words-16:$AW,CANOPY_SORT_ITEMS=16 \
atomic-words-poll:$AW,CANOPY_SORT_POLL=load atomic-words-16-poll:$AW,CANOPY_SORT_ITEMS=16,CANOPY_SORT_POLL=load \
atomic-words-20:$AW,CANOPY_SORT_ITEMS=20 atomic-words-digits10:$AW,CANOPY_SORT_DIGIT_BITS=10 \
atomic-words-digits10-16:$AW,CANOPY_SORT_DIGIT_BITS=10,CANOPY_SORT_ITEMS=16 \
atomic:CANOPY_SORT_RANK=atomic words:CANOPY_SORT_WORDS=1 poll:CANOPY_SORT_POLL=load digits10:CANOPY_SORT_DIGIT_BITS=10"}
run() { # tag, "KNOB=V,KNOB=V", scene
  local knobs=()
  [ -n "$2" ] && IFS=, read -ra knobs <<< "$2"
  env "${knobs[@]}" timeout ${RUN_TIMEOUT:-60} "$G/canopy" bench "$3" --device ${DEVICE:-gpu} --build-only \
      --frames $frames --warmup $warmup --sweep morton-bits=30,63 --json "$OUT/tmp/r.json" > "$OUT/tmp/log" 2>&1 \
    && python3 -c "import json; [print(json.dumps({**r, 'tag': '$1', 'knobs': '$2', 'label': '$LABEL'})) for r in json.load(open('$OUT/tmp/r.json'))]" >> "$jsonl" \
    || { echo "failed: $1 ($2) $3 :: $(tail -1 "$OUT/tmp/log")" >&2; failures=$((failures + 1)); }
}
# CUB first: it is the comparison, and it must not be lost to the call's time limit.
if [ "${CUB:-1}" = 1 ] && python3 -c "import cupy" 2>/dev/null; then
  python3 "$here/cub_sort_anchor.py" > "$OUT/cub.json" || { echo "CuPy run failed" >&2; rm -f "$OUT/cub.json"; }
else
  rm -f "$OUT/cub.json"; echo "no CuPy (or CUB=0): no CUB column" >&2
fi
start=$SECONDS
for n in $sizes; do
  for v in $VARIANTS; do
    if [ $((SECONDS - start)) -ge $budget ]; then
      echo "skipped: ${v%%:*} soup:$n (past BUDGET_S=$budget s)" >&2; failures=$((failures + 1)); continue
    fi
    run "${v%%:*}" "${v#*:}" "soup:$n"
  done
  echo "soup:$n: done at $((SECONDS - start)) s" >&2
done
python3 - "$jsonl" "$OUT/cub.json" <<'PY' | tee "$OUT/sort.md"
import json, os, sys
rows = [json.loads(l) for l in open(sys.argv[1]) if l.strip()]
cub = json.load(open(sys.argv[2])) if os.path.exists(sys.argv[2]) else None
theirs = {(s["count"], s["key_bits"]): s["argsort_ms"] for s in cub["sorts"]} if cub else {}
def ms(r, prefix):
    return sum(p["ms"] for p in r["frame"]["passes"] if p["name"].startswith(prefix))
def dispatches(r, prefix="sort"):
    return sum(p.get("dispatches", 1) for p in r["frame"]["passes"] if p["name"].startswith(prefix))
def key(r):
    return (r["scene"]["triangles"], r["config"]["morton_bits"])
label = rows[0]["label"] if rows else "?"
device = rows[0].get("device", {}).get("name", "?") if rows and isinstance(rows[0].get("device"), dict) else (rows[0].get("device", "?") if rows else "?")
print("Sort of (key, index) pairs inside the LBVH build (ms, median of the timed builds), bundle `%s`, device %s%s." % (
      label, device, "; CUB: CuPy argsort on %s, same call" % cub["device"] if cub else "; no CUB (CuPy missing or CUB=0)"))
print()
cols = sorted({key(r) for r in rows}, key=lambda k: (k[1], k[0]))
tags = list(dict.fromkeys(r["tag"] for r in rows))
by = {(r["tag"], key(r)): r for r in rows}
def size(n):
    return "%dM" % (n >> 20) if n >= 1 << 20 and n % (1 << 20) == 0 else str(n)
best = {c: min((ms(by[(t, c)], "sort") for t in tags if (t, c) in by), default=None) for c in cols}
print("| variant | knobs | " + " | ".join("%s %d-bit" % (size(n), b) for n, b in cols) + " | worst / CUB |")
print("|---|---|" + "---:|" * len(cols) + "---:|")
for t in tags:
    cells, worst = [], None
    for c in cols:
        r = by.get((t, c))
        if not r:
            cells.append("-"); continue
        total = ms(r, "sort"); theirs_ms = theirs.get(c)
        text = "%.3f" % total
        if theirs_ms:
            text += " (%.2fx)" % (total / theirs_ms)
            worst = max(worst or 0, total / theirs_ms)
        cells.append("**%s**" % text if total == best[c] else text)
    knobs = next((r["knobs"] for r in rows if r["tag"] == t), "")
    print("| %s | %s | %s | %s |" % (t, knobs or "-", " | ".join(cells), "%.2fx" % worst if worst else "-"))
if cub:
    print("| CUB | CuPy argsort | " + " | ".join("%.3f" % theirs[c] if c in theirs else "-" for c in cols) + " | 1.00x |")
print()
print("Each run's passes (ms; dispatches = histogram + scatter passes, or one local sort):")
print()
print("| variant | keys | key bits | sort ms | histogram ms | scatter ms | local ms | dispatches | CUB ms | ratio |")
print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
for r in rows:
    n, bits = key(r)
    total = ms(r, "sort"); c = theirs.get((n, bits))
    print("| %s | %d | %d | **%.3f** | %.3f | %.3f | %.3f | %d | %s | %s |" % (
        r["tag"], n, bits, total, ms(r, "sort.histogram"), ms(r, "sort.scatter"), ms(r, "sort.local"),
        dispatches(r), "%.3f" % c if c else "-", "%.2fx" % (total / c) if c and total else "-"))
PY
rm -rf "$OUT/tmp"
echo "records: $(wc -l < "$jsonl") in $jsonl, tables in $OUT/sort.md; failed runs: $failures"
[ "$failures" -eq 0 ]
