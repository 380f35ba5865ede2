#version 460
// driver_hit: the closest (or, for shadow rays, first) hit of --traversal driver as Canopy's hit
// record. One geometry of the world triangles in order, so the primitive id is Canopy's triangle
// index; the barycentrics are (weight of v1, weight of v2), as Canopy's u, v.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_ray_tracing : require
#include "shared/buffers.glsl"

layout(location = 0) rayPayloadInEXT Hit payload;
hitAttributeEXT vec2 barycentrics;

void main() { payload = Hit(gl_HitTEXT, uint(gl_PrimitiveID), barycentrics.x, barycentrics.y); }
