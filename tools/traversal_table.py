#!/usr/bin/env python3
"""Markdown tables of the traversal benchmark (tools/gpu_bench_traversal.sh): one row per bench
record of traversal.jsonl: scene, ray set, traversal and its tunables, GPU and wall ms, M rays/s
(by GPU time and by wall time), visits per ray, queue rounds and warp occupancy, and for the
treelet traversal the share of its GPU time spent building queues.
Usage: tools/traversal_table.py traversal.jsonl [--sweeps]"""
import json
import os
import sys


def fmt(x, digits=2):
    if x is None:
        return "-"
    if isinstance(x, float):
        if digits == 0 and abs(x) < 10:
            digits = 2  # lavapipe's rates are below 1 M rays/s
        return f"{x:.{digits}f}"
    return str(x)


def row(r):
    c, f, t, rays = r["config"], r["frame"], r["traversal"], r["rays"]
    scene = os.path.basename(r["scene"]["path"])
    total = rays["total"]
    gpu, wall = f["gpu_ms"], f.get("wall_ms")
    queues = sum(p["ms"] for p in f["passes"] if p["name"].startswith("queues"))
    tunables = "-"
    if c["traversal"] == "treelet":
        tunables = f"depth {c['treelet_depth']}, min {c['treelet_min']}, batch {c['batch'] or 'all'}" + \
                   (", hash" if c["ray_hash"] else "") + ("" if c["zorder"] else ", no z-order") + \
                   (f", queue {r['queue_size']}" if r.get("queue_size") else "") + \
                   (f", tail {r['tail_fraction']}" if r.get("tail_fraction") else "")
    elif not c["zorder"]:
        tunables = "no z-order"
    return [scene, c.get("rays", "frame"), c["traversal"], tunables, fmt(gpu, 3), fmt(wall, 1),
            fmt(total / (gpu * 1e3) if gpu else None, 0), fmt(total / (wall * 1e3) if wall else None, 0),
            fmt(t["nodes_per_ray"], 1), fmt(t["leaves_per_ray"], 2), fmt(t["treelets_per_ray"], 1),
            fmt(t["queue_rounds"]), fmt(t["warp_occupancy"], 2),
            fmt(queues / gpu if c["traversal"] == "treelet" and gpu else None, 2), fmt(r["bvh"]["treelets"])]


def main():
    records = [json.loads(l) for l in open(sys.argv[1]) if l.strip()]
    sweeps = "--sweeps" in sys.argv
    records = [r for r in records if bool(r["config"].get("sweep")) == sweeps]
    head = ["scene", "rays", "traversal", "tunables", "gpu ms", "wall ms", "Mrays/s (gpu)", "Mrays/s (wall)",
            "nodes/ray", "leaves/ray", "treelets/ray", "rounds", "warp occ.", "queues share", "treelets"]
    print("| " + " | ".join(head) + " |")
    print("|" + "|".join(["---"] * 4 + ["---:"] * (len(head) - 4)) + "|")
    for r in records:
        print("| " + " | ".join(row(r)) + " |")
    if records:
        d = records[0]["device"]
        print(f"\nDevice: {d['name']} ({d['driver']}), subgroup {d['subgroup_size']}.")


if __name__ == "__main__":
    main()
