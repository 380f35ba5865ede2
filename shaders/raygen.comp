#version 460
// raygen: one eye ray per pixel through sample `sampleIndex`'s sub-pixel position (sample_sequence.h;
// sample 0 is the pixel centre), by the camera's rule (shared/camera_ray.h: DESIGN.md's pinhole,
// or parallel rays from the near plane of an orthographic camera; row 0 at the top). Directions
// are normalised, so t is the distance from the ray's origin (the eye, or the near plane). With a
// pixelOfRay table (--zorder on, engine/frame/zorder.h) ray i goes through pixel pixelOfRay[i]:
// Z-order, so that neighbouring rays take similar paths through the tree; without, pixel i.
#extension GL_GOOGLE_include_directive : require
#include "shared/compute.glsl"
#include "shared/intersect.glsl"
#include "shared/sample_sequence.h"
#include "shared/camera_ray.h"

layout(push_constant, scalar) uniform Push { RaygenArgs args; };

void main() {
    uint index = threadIndex();
    CameraGpu cam = args.camera;
    if (index >= cam.width * cam.height) return;
    uint pixel = uint64_t(args.pixelOfRay) != 0ul ? args.pixelOfRay.v[index] : index;
    uint x = pixel % cam.width, y = pixel / cam.width;
    storeRay(args.rays, index, cameraRay(cam, x, y, samplePixelOffset(args.sampleIndex)));
    if (uint64_t(args.states) != 0ul) { // the slot's random numbers key on them (shade.comp)
        args.states.v[index].pixel = pixel;
        args.states.v[index].sampleIndex = args.sampleIndex;
    }
}
