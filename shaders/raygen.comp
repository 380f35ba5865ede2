#version 460
// raygen: one eye ray per pixel through sample `sampleIndex`'s sub-pixel position (sample_sequence.h;
// sample 0 is the pixel centre), by DESIGN.md's camera model (row 0 at the top). Directions are
// normalised, so t is the distance from the eye. With a pixelOfRay table (--zorder on,
// engine/frame/zorder.h) ray i goes through pixel pixelOfRay[i]: Z-order, so that neighbouring
// rays take similar paths through the tree; without, pixel i.
#extension GL_GOOGLE_include_directive : require
#include "shared/compute.glsl"
#include "shared/intersect.glsl"
#include "shared/sample_sequence.h"

layout(push_constant, scalar) uniform Push { RaygenArgs args; };

void main() {
    uint index = threadIndex();
    CameraGpu cam = args.camera;
    if (index >= cam.width * cam.height) return;
    uint pixel = uint64_t(args.pixelOfRay) != 0ul ? args.pixelOfRay.v[index] : index;
    uint x = pixel % cam.width, y = pixel / cam.width;
    vec2 jitter = samplePixelOffset(args.sampleIndex);
    float sx = ((float(x) + jitter.x) / float(cam.width) * 2.0 - 1.0) * cam.tanHalfFov * cam.aspect;
    float sy = (1.0 - (float(y) + jitter.y) / float(cam.height) * 2.0) * cam.tanHalfFov;
    vec3 dir = normalize(cam.forward + sx * cam.right + sy * cam.up);
    storeRay(args.rays, index, Ray(cam.eye, 0.0, dir, kBig));
    if (uint64_t(args.states) != 0ul) { // the slot's random numbers key on them (shade.comp)
        args.states.v[index].pixel = pixel;
        args.states.v[index].sampleIndex = args.sampleIndex;
    }
}
