#!/usr/bin/env python3
"""Markdown tables of the LBVH build benchmark from `canopy bench --build-only` records (JSON
lines, e.g. docs/data/lbvh-h100.jsonl), and CUB's sort beside Canopy's when a cub.json from
tools/cub_sort_anchor.py is given.  Usage: tools/lbvh_table.py RECORDS.jsonl [CUB.json]"""
import json
import sys

rows = [json.loads(line) for line in open(sys.argv[1]) if line.strip()]
cub = json.load(open(sys.argv[2])) if len(sys.argv) > 2 else None

def stage(passes, prefix):
    return sum(p["ms"] for p in passes if p["name"].startswith(prefix))

print("| scene | triangles | code bits | morton | sort | leaves | hierarchy | bounds | build ms |")
print("|---|---:|---:|---:|---:|---:|---:|---:|---:|")
for r in rows:
    p = r["frame"]["passes"]
    name = r["scene"]["path"].split("/")[-1]
    print("| %s | %d | %d | %.3f | %.3f | %.3f | %.3f | %.3f | **%.3f** |" % (
        name, r["scene"]["triangles"], r["config"]["morton_bits"], stage(p, "morton"), stage(p, "sort"),
        stage(p, "leaves"), stage(p, "hierarchy"), stage(p, "bounds"), r["frame"]["build_ms"]))

if cub:
    print()
    print("| keys | Canopy sort, 30-bit codes (ms) | CUB argsort uint32 (ms) | ratio | Canopy sort, 63-bit (ms) | CUB argsort uint64 (ms) | ratio |")
    print("|---:|---:|---:|---:|---:|---:|---:|")
    ours = {}
    for r in rows:
        if r["scene"]["path"].startswith("soup:"):
            ours[(r["scene"]["triangles"], r["config"]["morton_bits"])] = stage(r["frame"]["passes"], "sort")
    theirs = {(s["count"], s["key_bits"]): s["argsort_ms"] for s in cub["sorts"]}
    for n in sorted({k[0] for k in ours}):
        cells = []
        for bits in (30, 63):
            a, b = ours.get((n, bits)), theirs.get((n, bits))
            cells += ["%.3f" % a if a else "-", "%.3f" % b if b else "-", "%.2fx" % (a / b) if a and b else "-"]
        print("| %d | %s |" % (n, " | ".join(cells)))
