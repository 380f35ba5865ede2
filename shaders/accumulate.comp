#version 460
// accumulate: after one sample's last iteration, each slot's unblocked last shadow rays are folded
// into its sum (those that no next shade folded in), and the slot's radiance goes into its pixel's
// running sum: written by the sample that restarts the sum, added by every later one, in sample
// order (the samples of one frame, then those of the frames after it while nothing changes:
// FrameSession's accumulation). One thread per ray slot; the slot's pixel is pixelOfRay[slot] in
// Z-order, else the slot's index. Each pixel has one slot, so no atomics.
// The sum is compensated (Kahan 1965, "Further remarks on reducing truncation errors"): a float
// sum of n samples loses up to n / 2 x 2^-24 of itself to rounding, systematically where every
// sample is alike (0.1% at 32768 samples: enough to move 8-bit codes of a converged image), so
// each pixel keeps the low bits its additions lost (sum.v[slotCount + pixel]) and adds them back
// with the next sample. `precise`: no reassociation or fused multiply-add may fold them away.
#extension GL_GOOGLE_include_directive : require
#include "shared/compute.glsl"
#include "shared/texture_sample.glsl"
#include "shared/surface.glsl"

layout(push_constant, scalar) uniform Push { AccumulateArgs args; };

void main() {
    uint slot = threadIndex();
    if (slot >= args.slotCount) return;
    vec3 color = args.states.v[slot].radiance;
    for (uint l = 0u; l < args.lightCount; ++l) {
        uint s = slot * args.lightCount + l;
        Hit sh = args.shadowHits.v[s];
        if (sh.prim == kInvalid) color += unblockedShadow(sh, args.shadowContribution.v[s], args.shadows);
    }
    uint pixel = uint64_t(args.pixelOfRay) != 0ul ? args.pixelOfRay.v[slot] : slot;
    if (args.restart != 0u) {
        args.sum.v[pixel] = color;
        args.sum.v[args.slotCount + pixel] = vec3(0.0);
        return;
    }
    precise vec3 sum = args.sum.v[pixel];
    precise vec3 y = color - args.sum.v[args.slotCount + pixel];
    precise vec3 t = sum + y;
    args.sum.v[args.slotCount + pixel] = (t - sum) - y;
    args.sum.v[pixel] = t;
}
