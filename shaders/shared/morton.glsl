// Morton codes exactly as engine/reference/cpu_lbvh.cpp (rules 1-3), so that the GPU build makes
// the same codes bit for bit: a float centroid ((v0+v1)+v2)*(1/3), quantised against the
// centroid bounds with a correctly rounded scale, bits interleaved x highest.
// Vulkan allows 2.5 ulp for a float division, so the scale is corrected to the IEEE quotient.

// Order-preserving map of floats to uints (negative floats reversed), for atomicMin/atomicMax.
uint orderedFromFloat(float f) {
    uint u = floatBitsToUint(f);
    return (u & 0x80000000u) != 0u ? ~u : (u | 0x80000000u);
}
float floatFromOrdered(uint u) {
    return uintBitsToFloat((u & 0x80000000u) != 0u ? (u & 0x7FFFFFFFu) : ~u);
}

vec3 centroidOf(Triangle t) {
    precise vec3 sum = t.v0 + t.v1;
    precise vec3 total = sum + t.v2;
    precise vec3 c = total * uintBitsToFloat(0x3EAAAAABu); // 1.0f / 3.0f
    return c;
}

// a / b rounded to nearest, for positive finite normal a and b. Products of two floats are
// exact in double, so the residual q*b - a ranks the candidates around the approximate quotient.
float correctlyRoundedQuotient(float a, float b) {
    float q = a / b;
    float best = q;
    double bestResidual = abs(double(q) * double(b) - double(a));
    for (int step = -2; step <= 2; ++step) {
        float c = uintBitsToFloat(uint(int(floatBitsToUint(q)) + step));
        double r = abs(double(c) * double(b) - double(a));
        if (r < bestResidual) { best = c; bestResidual = r; }
    }
    return best;
}

uint quantise(float c, float cmin, float extent, uint bits) {
    const float minExtent = uintBitsToFloat(0x0D800000u); // 2^-100, as the CPU reference
    if (!(extent >= minExtent)) return 0u;
    float cells = float(1u << bits);
    float scale = correctlyRoundedQuotient(cells, extent);
    precise float offset = c - cmin;
    precise float f = offset * scale;
    float fl = floor(f);
    if (!(fl > 0.0)) return 0u;
    uint maxQ = (1u << bits) - 1u;
    if (fl >= cells) return maxQ;
    return min(uint(fl), maxQ);
}

uint64_t spreadBits3(uint v) {
    uint64_t x = uint64_t(v) & 0x1FFFFFul;
    x = (x | (x << 32)) & 0x1F00000000FFFFul;
    x = (x | (x << 16)) & 0x1F0000FF0000FFul;
    x = (x | (x << 8)) & 0x100F00F00F00F00Ful;
    x = (x | (x << 4)) & 0x10C30C30C30C30C3ul;
    x = (x | (x << 2)) & 0x1249249249249249ul;
    return x;
}

uint64_t mortonCode(vec3 c, vec3 cmin, vec3 extent, uint mortonBits) {
    uint bits = mortonBits / 3u;
    uint qx = quantise(c.x, cmin.x, extent.x, bits);
    uint qy = quantise(c.y, cmin.y, extent.y, bits);
    uint qz = quantise(c.z, cmin.z, extent.z, bits);
    return (spreadBits3(qx) << 2) | (spreadBits3(qy) << 1) | spreadBits3(qz);
}
