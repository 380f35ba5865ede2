// GPU struct layouts, shared by C++ and GLSL (one definition, never two).
// GLSL side: every buffer uses the scalar block layout (GL_EXT_scalar_block_layout), so a vec3 is
// 12 bytes aligned to 4, exactly as glm::vec3 on the C++ side. Sizes are static_asserted below.
// No bool in GPU structs. Buffers are passed as buffer device addresses in push constants.
#ifndef CANOPY_GPU_LAYOUT_H
#define CANOPY_GPU_LAYOUT_H

// CANOPY_REF(T): a buffer passed by device address: a buffer_reference of type T in GLSL, a
// uint64_t in C++ (the headers of the passes' push constants use it).
#ifdef __cplusplus
#define CANOPY_REF(T) uint64_t
#else
#define CANOPY_REF(T) T
#endif

#ifdef __cplusplus
#include <cstdint>
#include <glm/glm.hpp>
namespace canopy::gpu {
using uint = uint32_t;
using vec2 = glm::vec2;
using vec3 = glm::vec3;
using vec4 = glm::vec4;
using uvec2 = glm::uvec2;
using uvec4 = glm::uvec4;
#define CANOPY_CONST static constexpr
#else
#define CANOPY_CONST const
#endif

// Child references in BvhNode.left/right: the high bit marks a leaf index, otherwise an
// internal node index (Karras 2012 layout: internal nodes 0..L-2, leaves 0..L-1, node 0 the root).
CANOPY_CONST uint kLeafBit = 0x80000000u;
CANOPY_CONST uint kInvalid = 0xFFFFFFFFu;

// Internal node, traversal layout: both child boxes inline so one fetch tests both children.
// total: 64 bytes
struct BvhNode {
    vec3 lmin; uint left;
    vec3 lmax; uint right;
    vec3 rmin; uint parent;   // kInvalid for the root
    vec3 rmax; uint pad;
};

// Leaf: a range of the sorted primitive index array. total: 32 bytes
struct BvhLeaf {
    vec3 bmin; uint first;
    vec3 bmax; uint count;
};

// World-space triangle, flattened scene order. total: 48 bytes
struct Triangle {
    vec3 v0; uint material;
    vec3 v1; uint mesh;
    vec3 v2; uint pad;
};

// A ray in flight. dir need not be normalised for queries; eye rays are normalised so that
// t is the distance from the eye. total: 32 bytes
struct Ray {
    vec3 origin; float tmin;
    vec3 dir;    float tmax;
};

// Closest hit (or any-hit result). prim = kInvalid on a miss. total: 16 bytes
struct Hit {
    float t; uint prim; float u; float v;
};

// Material: what the shading of this build uses. total: 16 bytes
struct Material {
    vec4 baseColor;
};

CANOPY_CONST uint kLightDirectional = 0u;
CANOPY_CONST uint kLightPoint = 1u;
CANOPY_CONST uint kLightSpot = 2u;

// KHR_lights_punctual light in world space. total: 64 bytes
struct Light {
    vec3 position;  uint type;
    vec3 direction; float range;      // direction the light points to; range 0 = infinite
    vec3 color;     float intensity;  // candela (point, spot) or lux (directional)
    float innerCos; float outerCos; float pad0; float pad1;
};

// Pinhole camera of DESIGN.md's camera model. total: 64 bytes
struct CameraGpu {
    vec3 eye;     float tanHalfFov;
    vec3 forward; float aspect;
    vec3 right;   uint width;
    vec3 up;      uint height;
};

#ifdef __cplusplus
static_assert(sizeof(BvhNode) == 64, "BvhNode layout");
static_assert(sizeof(BvhLeaf) == 32, "BvhLeaf layout");
static_assert(sizeof(Triangle) == 48, "Triangle layout");
static_assert(sizeof(Ray) == 32, "Ray layout");
static_assert(sizeof(Hit) == 16, "Hit layout");
static_assert(sizeof(Material) == 16, "Material layout");
static_assert(sizeof(Light) == 64, "Light layout");
static_assert(sizeof(CameraGpu) == 64, "CameraGpu layout");
} // namespace canopy::gpu
#endif

#endif
