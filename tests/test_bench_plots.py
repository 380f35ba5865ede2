#!/usr/bin/python3
"""tools/bench_plots.py plots every option a bench sweeps, or names on stderr the ones it skips.

Run by ctest (tests/CMakeLists.txt) with the canopy binary as its argument: a real
`canopy bench --sweep traversal=stack,treelet --sweep treelet-depth=2,4 --sweep spp=1` on lavapipe,
its --jsonl, --json and --csv read back by bench_plots.py. Exits 77 (ctest: skipped) where
/usr/bin/python3 has no matplotlib (Debian's python3-matplotlib; tools/install_deps.sh installs it).
"""
import json
import os
import subprocess
import sys
import tempfile

PLOTS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tools", "bench_plots.py")


def main():
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        print("no python3-matplotlib: skipped", file=sys.stderr)
        return 77
    canopy = sys.argv[1]
    out = tempfile.mkdtemp(prefix="bench-plots-")
    bench = [canopy, "bench", "soup:64", "--device", "lavapipe", "--width", "16", "--height", "16", "--frames", "1",
             "--warmup", "0", "--error", "off", "--sweep", "traversal=stack,treelet", "--sweep", "treelet-depth=2,4",
             "--sweep", "spp=1", "--jsonl", out + "/s.jsonl", "--json", out + "/s.json", "--csv", out + "/s.csv"]
    r = subprocess.run(bench, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    records = [json.loads(line) for line in open(out + "/s.jsonl")]
    assert len(records) == 4, "--jsonl: one record per line and run"
    assert json.load(open(out + "/s.json")) == records, "--json: one document, the array of the same records"
    swept = list(records[0]["config"]["sweep"])
    assert sorted(swept) == ["spp", "traversal", "treelet-depth"], swept
    failures = []
    for source in ("s.jsonl", "s.json", "s.csv"):
        name = source.split(".")[1]
        p = subprocess.run(["/usr/bin/python3", PLOTS, out + "/" + source, "--out", out, "--name", name],
                           capture_output=True, text=True)
        if p.returncode != 0:
            failures.append(f"{source}: exit {p.returncode}: {p.stderr}")
            continue
        # Every swept option is plotted, or named as skipped; the two with two values are plotted,
        # each with both its values, from every run.
        for opt, values in (("traversal", "stack, treelet"), ("treelet-depth", "2, 4")):
            path = f"{out}/sweep-{name}-{opt}.png"
            line = f"bench_plots: {path}: --sweep {opt} = {values} (4 runs)"
            if line not in p.stderr.splitlines():
                failures.append(f"{source}: no line '{line}' in:\n{p.stderr}")
            if not os.path.exists(path) or open(path, "rb").read(8) != b"\x89PNG\r\n\x1a\n":
                failures.append(f"{source}: {path} is not a PNG")
        if "bench_plots: no plot of --sweep spp: one value only (1)" not in p.stderr.splitlines():
            failures.append(f"{source}: the single-valued --sweep spp is not named as skipped:\n{p.stderr}")
        if os.path.exists(f"{out}/sweep-{name}-spp.png"):
            failures.append(f"{source}: a plot of one value")
        for opt in swept:
            if f"--sweep {opt}" not in p.stderr:
                failures.append(f"{source}: --sweep {opt} neither plotted nor named")
    for f in failures:
        print("FAIL: " + f, file=sys.stderr)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
