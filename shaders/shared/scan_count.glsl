// The elements of one level of a prefix scan (shaders/scan_*.comp): the push constant's count, or,
// for a count that the GPU wrote (the treelet rounds' list, or the radix sort's table of so many
// digits per tile of keys), that count carried down `level` levels of tile sums. The grid is sized
// for the most elements; the workgroups past the count return at once.
uint scanCount() {
    if (uint64_t(args.countRef) == 0ul) return args.count;
    uint n = args.countRef.v[0];
    if (args.countTile != 0u) n = args.countMul * ((n + args.countTile - 1u) / args.countTile);
    const uint tile = gl_WorkGroupSize.x * kScanItemsPerThread;
    for (uint k = 0u; k < args.level; ++k) n = (n + tile - 1u) / tile;
    return min(n, args.count);
}
