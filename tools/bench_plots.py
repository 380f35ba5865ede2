#!/usr/bin/python3
"""Plots and tables of `canopy bench` records: speed against error.

Usage: tools/bench_plots.py FILE... [--out DIR] [--name NAME] [--tables [FILE.md]] [--stat median|min]

FILE is a bench --json file (an array of records), a JSON-lines file of records (what
tools/bench_report.sh writes, each record tagged with its "experiment") or a bench --csv file.
Records without an "experiment" are sorted by what they sweep: batch -> batch, zorder or ray-hash
-> coherence, depth or min-weight -> pareto, nothing -> scenes. Writes into DIR (default .):
  pareto-NAME.png     ms against FLIP per scene, the Pareto front marked (pareto + scenes records)
  passes-NAME.png     per-pass stacked bars per scene, stack and treelet (the report's Fig. 8)
  depth-NAME.png      ms and FLIP against --depth (Fig. 9)
  batch-NAME.png      ms against --batch (Fig. 10)
  occupancy-NAME.png  warp occupancy, Z-order and ray hashing on and off (Fig. 11)
each only where the records hold that experiment, and for every option the records sweep
(config.sweep, or a CSV's leading columns: --sweep traversal=stack,treelet, treelet-depth, spp, ...)
  sweep-NAME-OPTION.png  ms against the option's values per scene, one line per combination of the
                         other swept options
or one stderr line naming the swept option and why it has no plot (one value only, no times); --tables prints the same data as Markdown
tables (to FILE.md, or stdout). Times are the GPU timestamps of the median timed frame
(frame.gpu_ms), or with --stat min of the fastest (frame.gpu_ms_spread.min; CSV min_ms): the
steadier figure on a machine shared with other work. On lavapipe those are CPU times, and the
axes say so. A configuration measured twice (the same scene, size and options in two
experiments) counts once in the Pareto front, at its lower time. Needs python3-matplotlib.
"""
import argparse
import csv
import json
import math
import os
import sys

DEFAULT = {"traversal": "stack", "depth": 4, "min_weight": 1e-4, "spp": 1}  # the engine's defaults (README)
PASS_GROUPS = [  # (label, test on a pass name), first match wins; in stacking order
    ("build", lambda n: n.split(".")[0] in ("animate", "morton", "sort", "leaves", "hierarchy", "bounds")),
    ("raygen", lambda n: n == "raygen"),
    ("queues", lambda n: n.startswith("queues")),
    ("traverse", lambda n: n == "traverse" or n.startswith("traverse.")),
    ("shade", lambda n: n.startswith("shade")),
    ("shadow traverse", lambda n: n.startswith("traverse_shadow")),
    ("resolve", lambda n: n == "resolve"),
    ("other", lambda n: True),
]


# ---- Reading ------------------------------------------------------------------------------------

def num(v):
    if v is None or v == "":
        return None
    try:
        return float(v)
    except (TypeError, ValueError):
        return None


def on_off(v):
    if isinstance(v, bool):
        return v
    return {"on": True, "off": False}.get(v)


def infer_experiment(sweep):
    keys = set(sweep)
    if "batch" in keys:
        return "batch"
    if keys & {"zorder", "ray-hash"}:
        return "coherence"
    if keys & {"depth", "min-weight"}:
        return "pareto"
    return "scenes"


STAT = "median"  # --stat


def from_record(r):
    c, err = r.get("config", {}), r.get("error") or {}
    spread = r["frame"].get("gpu_ms_spread") or {}
    return {
        "experiment": r.get("experiment") or infer_experiment(c.get("sweep", {})),
        "scene": os.path.basename(r["scene"]["path"]),
        "triangles": r["scene"]["triangles"],
        "device": r["device"]["name"],
        "width": r["frame"]["width"], "height": r["frame"]["height"],
        "traversal": c.get("traversal"), "depth": c.get("depth"), "min_weight": c.get("min_weight"),
        "spp": c.get("spp"), "batch": c.get("batch"), "zorder": c.get("zorder"), "ray_hash": c.get("ray_hash"),
        "sweep": c.get("sweep", {}),
        "ms": spread.get(STAT, r["frame"]["gpu_ms"]), "wall_ms": r["frame"].get("wall_ms"),
        "passes": {p["name"]: p["ms"] for p in r["frame"]["passes"]},
        "rays": r["rays"]["total"], "mrays": r["rays"]["mrays_per_s"],
        "occupancy": r["traversal"]["warp_occupancy"], "nodes_per_ray": r["traversal"]["nodes_per_ray"],
        "rounds": r["traversal"].get("queue_rounds"),
        "psnr": err.get("psnr"), "rmse": err.get("rmse"), "flip": err.get("flip"),
    }


FIXED_CSV = {"scene", "triangles", "device", "median_ms", "min_ms", "max_ms", "p25_ms", "p75_ms", "build_ms",
             "mrays_per_s", "wall_ms", "rays_total", "warp_occupancy", "psnr", "rmse", "flip"}


def from_csv(path):
    rows = []
    with open(path, newline="") as f:
        reader = csv.reader(f)
        header = next(reader)
        first = header.index("scene")
        swept = header[:first]
        for fields in reader:
            d = dict(zip(header, fields))
            sweep = {k: d[k] for k in swept}
            cfg = lambda key, name, conv: conv(sweep[name]) if name in sweep else None  # noqa: E731
            rows.append({
                "experiment": infer_experiment(sweep),
                "scene": os.path.basename(d["scene"]), "triangles": int(d["triangles"]), "device": d["device"],
                "width": cfg("width", "width", int), "height": cfg("height", "height", int),
                "traversal": sweep.get("traversal"), "depth": cfg("depth", "depth", int),
                "min_weight": cfg("min_weight", "min-weight", float), "batch": cfg("batch", "batch", int),
                "spp": cfg("spp", "spp", int),
                "zorder": on_off(sweep.get("zorder")), "ray_hash": on_off(sweep.get("ray-hash")), "sweep": sweep,
                "ms": num(d[STAT + "_ms"]), "wall_ms": num(d.get("wall_ms")),
                "passes": {k[:-3]: float(v) for k, v in d.items()
                           if k.endswith("_ms") and k not in FIXED_CSV and k not in swept and v != ""},
                "rays": num(d.get("rays_total")), "mrays": num(d["mrays_per_s"]),
                "occupancy": num(d.get("warp_occupancy")), "nodes_per_ray": None, "rounds": None,
                "psnr": num(d.get("psnr")), "rmse": num(d.get("rmse")), "flip": num(d.get("flip")),
            })
    return rows


def read(paths):
    rows = []
    for path in paths:
        if path.endswith(".csv"):
            rows += from_csv(path)
            continue
        text = open(path).read().strip()
        if not text:
            continue
        if text[0] == "[":
            records = json.loads(text)
        elif text[0] == "{" and "\n{" not in text:
            records = [json.loads(text)]
        else:
            records = [json.loads(line) for line in text.splitlines() if line.strip()]
        rows += [from_record(r) for r in records]
    return rows


# ---- Helpers ------------------------------------------------------------------------------------

def is_default(r):
    """The engine's default configuration; an option the records do not hold (CSV) counts as it."""
    return (r["traversal"] in (None, DEFAULT["traversal"]) and r["depth"] in (None, DEFAULT["depth"])
            and (r["min_weight"] is None or math.isclose(r["min_weight"], DEFAULT["min_weight"], rel_tol=1e-3))
            and r.get("spp") in (None, DEFAULT["spp"]))


def config_key(r):
    return (r["scene"], r["width"], r["height"], r["device"], r["traversal"], r["depth"], r["min_weight"],
            r.get("spp"), r["batch"], r["zorder"], r["ray_hash"])


def distinct(points):
    """One point per configuration: the lowest time of those measured."""
    best = {}
    for p in points:
        k = config_key(p)
        if k not in best or p["ms"] < best[k]["ms"]:
            best[k] = p
    return list(best.values())


def pareto_front(points):
    """The points no other point beats in both ms and flip (lower is better), by ms."""
    front, best = [], math.inf
    for p in sorted(distinct(points), key=lambda p: (p["ms"], p["flip"])):
        if p["flip"] < best:
            front.append(p)
            best = p["flip"]
    return front


def describe(r):
    parts = [r["traversal"] or "traversal as run"]  # a CSV holds only the swept options
    if r["depth"] is not None:
        parts.append(f"depth {r['depth']}")
    if r["min_weight"] is not None:
        parts.append(f"min-weight {r['min_weight']:g}")
    if r.get("spp") is not None:
        parts.append(f"spp {r['spp']}")
    return ", ".join(parts)


def ms_label(rows):
    if any("llvmpipe" in r["device"] for r in rows):
        return "lavapipe ms per frame (CPU time)"
    return "GPU ms per frame"


def by_scene(rows):
    out = {}
    for r in rows:
        out.setdefault(r["scene"], []).append(r)
    return out


def fmt(v, digits=3):
    if v is None:
        return "-"
    if isinstance(v, bool):
        return "on" if v else "off"
    if isinstance(v, int):
        return str(v)
    return f"{v:.{digits}f}"


def grid(n):
    cols = min(n, 3)
    return math.ceil(n / cols), cols


# ---- Plots --------------------------------------------------------------------------------------

def subplots(plt, n, width=4.6, height=3.4):
    rows, cols = grid(n)
    fig, axes = plt.subplots(rows, cols, figsize=(width * cols, height * rows), squeeze=False)
    flat = [a for row in axes for a in row]
    for a in flat[n:]:
        a.axis("off")
    return fig, flat


def title_of(rows, what):
    devices = sorted({r["device"] for r in rows})
    sizes = sorted({(r["width"], r["height"]) for r in rows if r["width"]})
    size = ", ".join(f"{w}x{h}" for w, h in sizes)
    cpu = any("llvmpipe" in d for d in devices)
    return (f"{what}\n{' / '.join(devices)}" + (f", {size}" if size else "") +
            (" (lavapipe: CPU timings, not GPU speed)" if cpu else ""))


def plot_pareto(plt, rows, path):
    scenes = {s: distinct([r for r in rs if r["flip"] is not None and r["ms"]])
              for s, rs in by_scene([r for r in rows if r["experiment"] in ("pareto", "scenes")]).items()
              if any(r["experiment"] == "pareto" for r in rs)}
    scenes = {s: rs for s, rs in scenes.items() if rs and max(r["flip"] for r in rs) > 0}
    if not scenes:
        return False
    fig, axes = subplots(plt, len(scenes))
    depths = sorted({r["depth"] for rs in scenes.values() for r in rs if r["depth"] is not None})
    cmap = plt.get_cmap("viridis")
    colour = {d: cmap(i / max(1, len(depths) - 1)) for i, d in enumerate(depths)}
    for ax, (scene, rs) in zip(axes, sorted(scenes.items())):
        for r in rs:
            ax.scatter(r["flip"], r["ms"], s=22, color=colour.get(r["depth"], "grey"),
                       marker="s" if r["traversal"] == "treelet" else "o", alpha=0.8, zorder=2)
        front = pareto_front(rs)
        xs = [p["flip"] for p in front]
        ys = [p["ms"] for p in front]
        ax.step(xs, ys, where="pre", color="crimson", lw=1.2, zorder=3, label="Pareto front")
        ax.scatter(xs, ys, s=60, facecolors="none", edgecolors="crimson", zorder=4)
        for d in [r for r in rs if is_default(r)][:1]:
            ax.scatter(d["flip"], d["ms"], s=140, marker="*", color="black", zorder=5, label="default")
        ax.set_xscale("symlog", linthresh=1e-3)
        ax.set_yscale("log")
        ax.set_title(scene, fontsize=9)
        ax.set_xlabel("FLIP against the reference (mean)")
        ax.set_ylabel(ms_label(rs), fontsize=7)
        ax.grid(alpha=0.3)
    handles = [plt.Line2D([], [], marker="o", ls="", color=colour[d], label=f"depth {d}") for d in depths]
    handles += [plt.Line2D([], [], marker="s", ls="", color="grey", label="treelet"),
                plt.Line2D([], [], color="crimson", label="Pareto front"),
                plt.Line2D([], [], marker="*", ls="", color="black", ms=10, label="default")]
    fig.legend(handles=handles, loc="lower center", ncol=min(len(handles), 6), fontsize=8)
    fig.suptitle(title_of([r for rs in scenes.values() for r in rs], "Speed against error"), fontsize=10)
    fig.tight_layout(rect=(0, 0.07, 1, 0.93))
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return True


def group_passes(passes):
    out = {label: 0.0 for label, _ in PASS_GROUPS}
    for name, ms in passes.items():
        for label, test in PASS_GROUPS:
            if test(name):
                out[label] += ms
                break
    return out


def plot_passes(plt, rows, path):
    scenes = by_scene([r for r in rows if r["experiment"] == "scenes"])
    if not scenes:
        return False
    fig, axes = subplots(plt, len(scenes), width=3.2, height=3.2)
    colours = dict(zip([g for g, _ in PASS_GROUPS], plt.get_cmap("tab10").colors))
    for ax, (scene, rs) in zip(axes, sorted(scenes.items())):
        rs = sorted(rs, key=lambda r: r["traversal"] or "")
        bottoms = [0.0] * len(rs)
        for label, _ in PASS_GROUPS:
            heights = [group_passes(r["passes"])[label] for r in rs]
            if any(heights):
                ax.bar(range(len(rs)), heights, bottom=bottoms, color=colours[label], label=label, width=0.6)
                bottoms = [b + h for b, h in zip(bottoms, heights)]
        ax.set_xticks(range(len(rs)), [r["traversal"] or "?" for r in rs], fontsize=8)
        ax.set_title(f"{scene} ({rs[0]['triangles']} tris)", fontsize=8)
        ax.set_ylabel(ms_label(rs), fontsize=6)
        ax.tick_params(axis="y", labelsize=7)
    handles = [plt.Rectangle((0, 0), 1, 1, color=colours[g]) for g, _ in PASS_GROUPS[:-1]]
    fig.legend(handles, [g for g, _ in PASS_GROUPS[:-1]], loc="lower center", ncol=7, fontsize=8)
    fig.suptitle(title_of(rows, "Time per pass (report Fig. 8)"), fontsize=10)
    fig.tight_layout(rect=(0, 0.05, 1, 0.95))
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return True


def depth_rows(rows):
    """Pareto records of the stack traversal at the default --min-weight, by scene, by depth."""
    out = {}
    for s, rs in by_scene([r for r in rows if r["experiment"] == "pareto" and r["traversal"] in (None, "stack")]).items():
        rs = [r for r in rs if (r["min_weight"] is None or math.isclose(r["min_weight"], DEFAULT["min_weight"], rel_tol=1e-3))
              and r.get("spp") in (None, DEFAULT["spp"])]
        if rs:
            out[s] = sorted(rs, key=lambda r: r["depth"])
    return out


def plot_depth(plt, rows, path):
    scenes = depth_rows(rows)
    if not scenes:
        return False
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 3.8))
    for scene, rs in sorted(scenes.items()):
        a.plot([r["depth"] for r in rs], [r["ms"] for r in rs], marker="o", label=scene)
        if all(r["flip"] is not None for r in rs):
            b.plot([r["depth"] for r in rs], [r["flip"] for r in rs], marker="o", label=scene)
    a.set_xlabel("--depth")
    a.set_ylabel(ms_label(rows), fontsize=8)
    a.set_yscale("log")
    b.set_xlabel("--depth")
    b.set_ylabel("FLIP against the reference")
    b.set_yscale("symlog", linthresh=1e-3)
    for ax in (a, b):
        ax.grid(alpha=0.3)
    a.legend(fontsize=7)
    fig.suptitle(title_of(rows, "Cost and error of depth (report Fig. 9), min-weight 1e-4, stack"), fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 0.93))
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return True


def plot_batch(plt, rows, path):
    scenes = by_scene([r for r in rows if r["experiment"] == "batch"])
    if not scenes:
        return False
    fig, ax = plt.subplots(figsize=(6, 4))
    for scene, rs in sorted(scenes.items()):
        rs = sorted(rs, key=lambda r: r["batch"] or 0)
        ax.plot([r["batch"] for r in rs], [r["ms"] for r in rs], marker="o", label=scene)
        for r in rs:
            if r["rounds"] is not None:
                ax.annotate(f"{int(r['rounds'])} rounds", (r["batch"], r["ms"]), fontsize=6,
                            textcoords="offset points", xytext=(3, 3))
    ax.set_xscale("log", base=2)
    ax.set_yscale("log")
    ax.set_xlabel("--batch (rays in flight per traversal)")
    ax.set_ylabel(ms_label(rows), fontsize=8)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    ax.set_title(title_of(rows, "Treelet traversal against batch size (report Fig. 10)"), fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return True


def coherence_label(r):
    z = "Z-order" if r["zorder"] else "row order"
    if r["traversal"] == "treelet":
        return f"treelet\n{z}\nhash {'on' if r['ray_hash'] else 'off'}"
    return f"stack\n{z}"


def coherence_rows(rows):
    out = {}
    for s, rs in by_scene([r for r in rows if r["experiment"] == "coherence"]).items():
        out[s] = sorted(rs, key=lambda r: (r["traversal"] != "stack", bool(r["ray_hash"]), bool(r["zorder"])))
    return out


def plot_occupancy(plt, rows, path):
    scenes = coherence_rows(rows)
    if not scenes:
        return False
    fig, axes = subplots(plt, len(scenes), width=5.2, height=3.6)
    for ax, (scene, rs) in zip(axes, sorted(scenes.items())):
        occ = [r["occupancy"] or 0 for r in rs]
        bars = ax.bar(range(len(rs)), occ, color=["tab:blue" if r["zorder"] else "tab:gray" for r in rs])
        for bar, r in zip(bars, rs):
            ax.annotate(f"{r['ms']:.3g} ms", (bar.get_x() + bar.get_width() / 2, bar.get_height()),
                        ha="center", fontsize=6, textcoords="offset points", xytext=(0, 2))
        ax.set_xticks(range(len(rs)), [coherence_label(r) for r in rs], fontsize=6)
        ax.set_ylim(0, 1.05)
        ax.set_ylabel("warp occupancy")
        ax.set_title(scene, fontsize=9)
    fig.suptitle(title_of(rows, "Warp occupancy, Z-order and ray hashing (report Fig. 11)"), fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 0.92))
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return True


def sweep_names(rows):
    names = []
    for r in rows:
        for k in r["sweep"]:
            if k not in names:
                names.append(k)
    return names


def as_number(v):
    try:
        return float(v)
    except (TypeError, ValueError):
        return None


def plot_sweeps(plt, rows, out, name):
    """One plot per swept option: ms against its values. Returns (made, skipped): made holds
    (path, option, values, runs), skipped one line per option without a plot, saying why."""
    made, skipped = [], []
    for opt in sweep_names(rows):
        rs = [r for r in rows if opt in r["sweep"] and r["ms"] is not None]
        values = []
        for r in rs:
            if str(r["sweep"][opt]) not in values:
                values.append(str(r["sweep"][opt]))
        if len(values) < 2:
            why = f"one value only ({values[0]})" if values else "no run with a time"
            skipped.append(f"--sweep {opt}: {why}")
            continue
        numeric = all(as_number(v) is not None for v in values)
        if numeric:
            values.sort(key=as_number)
        scenes = by_scene(rs)
        fig, axes = subplots(plt, len(scenes), width=6.4, height=4.0)
        times = [r["ms"] for r in rs if r["ms"] > 0]
        for ax, (scene, srs) in zip(axes, sorted(scenes.items())):
            series = {}
            for r in srs:
                others = tuple(sorted((k, str(v)) for k, v in r["sweep"].items() if k != opt))
                series.setdefault(others, []).append(r)
            for others, points in sorted(series.items()):
                points = sorted(points, key=lambda r: values.index(str(r["sweep"][opt])))
                xs = [as_number(r["sweep"][opt]) if numeric else values.index(str(r["sweep"][opt])) for r in points]
                label = ", ".join(f"{k}={v}" for k, v in others) or scene
                ax.plot(xs, [r["ms"] for r in points], marker="o", label=label)
            if not numeric:
                ax.set_xticks(range(len(values)), values, fontsize=8)
            ax.set_xlabel("--" + opt)
            if times and max(times) > 20 * min(times):
                ax.set_yscale("log")
            ax.set_ylabel(ms_label(srs), fontsize=7)
            ax.set_title(f"{scene} ({srs[0]['triangles']} tris)", fontsize=9)
            ax.grid(alpha=0.3)
            if len(series) > 1:
                ax.legend(fontsize=6)
        fig.suptitle(title_of(rs, f"Time against --{opt}"), fontsize=8)
        fig.tight_layout(rect=(0, 0, 1, 0.9))
        path = os.path.join(out, f"sweep-{name}-{opt}.png")
        fig.savefig(path, dpi=110)
        plt.close(fig)
        made.append((path, opt, values, len(rs)))
    return made, skipped


# ---- Tables -------------------------------------------------------------------------------------

def table(header, lines):
    out = ["| " + " | ".join(header) + " |",
           "|" + "|".join("---" if i == 0 or not h.endswith(("ms", "/s", "psnr", "rmse", "flip", "occ.", "ray",
                                                               "rays", "rounds", "tris", "depth", "batch"))
                          else "---:" for i, h in enumerate(header)) + "|"]
    out += ["| " + " | ".join(str(x) for x in line) + " |" for line in lines]
    return "\n".join(out) + "\n"


def tables(rows):
    md = []
    label = "lavapipe ms" if any("llvmpipe" in r["device"] for r in rows) else "gpu ms"
    scenes = by_scene([r for r in rows if r["experiment"] == "scenes"])
    if scenes:
        md.append("Per scene, default settings (" + title_of(rows, "device").replace("\n", ": ") + "):\n")
        lines = []
        for scene, rs in sorted(scenes.items()):
            for r in sorted(rs, key=lambda r: r["traversal"] or ""):
                lines.append([scene, r["triangles"], r["traversal"], fmt(r["ms"]), fmt(r["wall_ms"], 1),
                              fmt(r["mrays"], 2), fmt(r["rays"] and int(r["rays"])), fmt(r["occupancy"], 2),
                              fmt(r["nodes_per_ray"], 1), fmt(r["psnr"], 2), fmt(r["rmse"], 5), fmt(r["flip"], 4)])
        md.append(table(["scene", "tris", "traversal", label, "wall ms", "Mrays/s", "rays", "warp occ.",
                         "nodes/ray", "psnr", "rmse", "flip"], lines))
    pareto = by_scene([r for r in rows if r["experiment"] in ("pareto", "scenes") and r["flip"] is not None])
    pareto = {s: distinct(rs) for s, rs in pareto.items() if any(r["experiment"] == "pareto" for r in rs)}
    if pareto:
        md.append("\nPareto fronts (no other configuration is both faster and more exact); `*` marks the "
                  "default (stack, depth 4, min-weight 1e-4), listed also where it is off the front:\n")
        lines = []
        for scene, rs in sorted(pareto.items()):
            front = pareto_front(rs)
            default = next((r for r in rs if is_default(r)), None)
            shown = front + ([default] if default is not None and default not in front else [])
            for r in shown:
                where = "front" if r in front else "dominated by " + "; ".join(
                    describe(p) for p in front if p["ms"] <= r["ms"] and p["flip"] <= r["flip"])[:80]
                lines.append([scene, describe(r) + (" *" if r is default else ""), fmt(r["ms"]), fmt(r["flip"], 4),
                              fmt(r["psnr"], 2), fmt(r["rmse"], 5), where])
        md.append(table(["scene", "configuration", label, "flip", "psnr", "rmse", "on the front"], lines))
    depth = depth_rows(rows)
    if depth:
        md.append("\nCost and error of depth (stack, min-weight 1e-4):\n")
        lines = [[s, r["depth"], fmt(r["ms"]), fmt(r["flip"], 4), fmt(r["psnr"], 2), fmt(r["rays"] and int(r["rays"]))]
                 for s, rs in sorted(depth.items()) for r in rs]
        md.append(table(["scene", "depth", label, "flip", "psnr", "rays"], lines))
    batch = by_scene([r for r in rows if r["experiment"] == "batch"])
    if batch:
        md.append("\nTreelet traversal against --batch:\n")
        lines = [[s, r["batch"], fmt(r["ms"]), fmt(r["wall_ms"], 1), fmt(r["rounds"] and int(r["rounds"]))]
                 for s, rs in sorted(batch.items()) for r in sorted(rs, key=lambda r: r["batch"] or 0)]
        md.append(table(["scene", "batch", label, "wall ms", "rounds"], lines))
    coherence = coherence_rows(rows)
    if coherence:
        md.append("\nWarp occupancy with Z-order and ray hashing:\n")
        lines = [[s, r["traversal"], fmt(r["zorder"]), fmt(r["ray_hash"]) if r["traversal"] == "treelet" else "-",
                  fmt(r["occupancy"], 3), fmt(r["ms"]), fmt(r["flip"], 4)]
                 for s, rs in sorted(coherence.items()) for r in rs]
        md.append(table(["scene", "traversal", "zorder", "ray hash", "warp occ.", label, "flip"], lines))
    return "\n".join(md)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("files", nargs="+")
    ap.add_argument("--out", default=".")
    ap.add_argument("--name", default="bench")
    ap.add_argument("--tables", nargs="?", const="-", default=None)
    ap.add_argument("--stat", choices=("median", "min"), default="median")
    args = ap.parse_args()
    global STAT
    STAT = args.stat
    rows = read(args.files)
    if not rows:
        sys.exit("bench_plots: no records in " + " ".join(args.files))
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        sys.exit("bench_plots: needs matplotlib: Debian's python3-matplotlib for /usr/bin/python3 "
                 "(tools/install_deps.sh installs it; " + sys.executable + " has none)")
    os.makedirs(args.out, exist_ok=True)
    made = []
    for kind, fn in (("pareto", plot_pareto), ("passes", plot_passes), ("depth", plot_depth),
                     ("batch", plot_batch), ("occupancy", plot_occupancy)):
        path = os.path.join(args.out, f"{kind}-{args.name}.png")
        if fn(plt, rows, path):
            made.append(path)
    swept, skipped = plot_sweeps(plt, rows, args.out, args.name)
    made += [path for path, _, _, _ in swept]
    print("wrote " + (", ".join(made) if made else "no plot (no experiment found)"), file=sys.stderr)
    for path, opt, values, runs in swept:
        print(f"bench_plots: {path}: --sweep {opt} = {', '.join(values)} ({runs} runs)", file=sys.stderr)
    for line in skipped:
        print(f"bench_plots: no plot of {line}", file=sys.stderr)
    if args.tables is not None:
        text = tables(rows)
        if args.tables == "-":
            sys.stdout.write(text)
        else:
            open(args.tables, "w").write(text)


if __name__ == "__main__":
    main()
