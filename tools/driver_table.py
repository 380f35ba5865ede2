#!/usr/bin/env python3
"""Markdown tables of Canopy against the driver's ray tracing, from tools/gpu_bench_driver.sh's
driver.jsonl (one canopy bench record per line): build ms, Mrays/s of eye and incoherent rays,
whole frames. Usage: tools/driver_table.py driver.jsonl > tables.md"""
import json
import os
import sys


def scene_name(record):
    path = record["scene"]["path"]
    return os.path.splitext(os.path.basename(path))[0] if "/" in path or "." in path else path


def key(record):
    c = record["config"]
    kind = "build" if c["build_only"] else c["rays"]
    build = c["driver_build"] if c["traversal"] == "driver" else ""
    return scene_name(record), kind, c["traversal"], build


def main():
    records, size = {}, ""
    triangles, devices, order = {}, set(), []
    for line in open(sys.argv[1]):
        if not line.strip():
            continue
        r = json.loads(line)
        k = key(r)
        records.setdefault(k, r)  # the first of duplicates (stack runs repeat in the build-flag sweep)
        name = k[0]
        if name not in triangles:
            order.append(name)
        triangles[name] = r["scene"]["triangles"]
        devices.add(r["device"]["name"] + ", " + r["device"]["driver"])
        size = f'{r["config"]["width"]}x{r["config"]["height"]}'

    def get(name, kind, traversal, build, field):
        r = records.get((name, kind, traversal, build))
        if r is None:
            return None
        if field == "build":
            return r["frame"]["build_ms"]
        if field == "mrays":
            return r["rays"]["mrays_per_s"]
        return r["frame"]["gpu_ms"]

    def cell(v, digits=2):
        return "" if v is None else f"{v:.{digits}f}"

    print("Device: " + "; ".join(sorted(devices)) + "\n")
    print("Build ms (Canopy's LBVH: morton + sort + leaves + hierarchy + bounds; the driver's: both levels)\n")
    print("| scene | triangles | Canopy LBVH | driver fast-trace | driver fast-build | LBVH / fast-build |")
    print("|---|---:|---:|---:|---:|---:|")
    for n in order:
        lbvh = get(n, "build", "stack", "", "build")
        trace = get(n, "build", "driver", "fast-trace", "build")
        fast = get(n, "build", "driver", "fast-build", "build")
        ratio = lbvh / fast if lbvh and fast else None
        print(f"| {n} | {triangles[n]} | {cell(lbvh, 3)} | {cell(trace, 3)} | {cell(fast, 3)} | {cell(ratio)} |")
    for kind in ("eye", "incoherent"):
        print(f"\nM rays/s, {kind} rays ({size} rays, closest hit)\n")
        print("| scene | stack | treelet | driver (fast-trace) | driver (fast-build) | stack / driver |")
        print("|---|---:|---:|---:|---:|---:|")
        for n in order:
            s = get(n, kind, "stack", "", "mrays")
            t = get(n, kind, "treelet", "", "mrays")
            d = get(n, kind, "driver", "fast-trace", "mrays")
            f = get(n, kind, "driver", "fast-build", "mrays")
            if s is None and d is None:
                continue
            ratio = s / d if s and d else None
            print(f"| {n} | {cell(s, 0)} | {cell(t, 0)} | {cell(d, 0)} | {cell(f, 0)} | {cell(ratio)} |")
    frames = [n for n in order if get(n, "frame", "stack", "", "ms") is not None]
    if frames:
        print("\nWhole frames, GPU ms (eye, shadow and secondary rays; an animated scene's rebuild included)\n")
        print("| scene | stack | treelet | driver | stack build ms | driver build ms |")
        print("|---|---:|---:|---:|---:|---:|")
        for n in frames:
            print(f"| {n} | {cell(get(n, 'frame', 'stack', '', 'ms'))} | {cell(get(n, 'frame', 'treelet', '', 'ms'))} | "
                  f"{cell(get(n, 'frame', 'driver', 'fast-trace', 'ms'))} | {cell(get(n, 'frame', 'stack', '', 'build'), 3)} | "
                  f"{cell(get(n, 'frame', 'driver', 'fast-trace', 'build'), 3)} |")


if __name__ == "__main__":
    main()
