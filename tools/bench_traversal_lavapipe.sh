#!/usr/bin/env bash
# The lavapipe (CPU) half of docs/benchmarks.md's traversal tables: stack against treelet on eye,
# incoherent and whole-frame rays, and sweeps of the treelet tunables, at 256x256 on small scenes.
# Lavapipe timings are CPU timings: they show relative costs, never GPU speed.
# Usage: bash tools/bench_traversal_lavapipe.sh OUT.jsonl   (from the project root, after a build)
set -uo pipefail
OUTFILE=${1:-traversal-lavapipe.jsonl}
SHARED=${CANOPY_SHARED_DIR:-../shared}
TMP=$(mktemp -d)
: > "$OUTFILE"
run() {
  ./build/canopy bench "$1" --device lavapipe --width 256 --height 256 --frames 3 --warmup 1 --json "$TMP/r.json" "${@:2}" \
      > /dev/null 2> "$TMP/err" \
    && python3 -c "import json; [print(json.dumps(r)) for r in json.load(open('$TMP/r.json'))]" >> "$OUTFILE" \
    || echo "failed: $* :: $(tail -1 "$TMP/err")" >&2
}
scenes=(assets/cornell_box.gltf "$SHARED/scenes/Duck/Duck.glb" "$SHARED/scenes/StanfordBunny/StanfordBunny.glb"
        "$SHARED/scenes/2CylinderEngine/2CylinderEngine.glb")
for s in "${scenes[@]}"; do
  for rays in eye incoherent frame; do
    run "$s" --rays $rays --traversal stack
    run "$s" --rays $rays --traversal treelet
  done
done
for s in "$SHARED/scenes/StanfordBunny/StanfordBunny.glb" "$SHARED/scenes/2CylinderEngine/2CylinderEngine.glb"; do
  run "$s" --rays frame --traversal treelet --sweep treelet-depth=2,4,6,8 --sweep treelet-min=0,8,32
  run "$s" --rays frame --traversal treelet --sweep batch=4096,16384,65536
  run "$s" --rays frame --traversal treelet --sweep ray-hash=off,on --sweep zorder=off,on
  run "$s" --rays incoherent --traversal treelet --sweep ray-hash=off,on
  run "$s" --rays frame --traversal stack --sweep zorder=off,on
done
rm -rf "$TMP"
