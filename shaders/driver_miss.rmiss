#version 460
// driver_miss: a ray of --traversal driver that hits nothing (Canopy's miss record).
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_ray_tracing : require
#include "shared/buffers.glsl"

layout(location = 0) rayPayloadInEXT Hit payload;

// u and v stay: a shadow ray's transmittance (surface.glsl's acceptShadowHit) is kept there.
void main() {
    payload.t = kBig;
    payload.prim = kInvalid;
}
