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
#define CANOPY_INIT(x) = x
#else
#define CANOPY_CONST const
#define CANOPY_INIT(x)
#endif

// Child references in BvhNode.left/right: the high bit marks a leaf index, otherwise an
// internal node index (Karras 2012 layout: internal nodes 0..L-2, leaves 0..L-1, node 0 the root).
CANOPY_CONST uint kLeafBit = 0x80000000u;
CANOPY_CONST uint kInvalid = 0xFFFFFFFFu;
CANOPY_CONST float kBig = 3.0e38f;      // t of a miss, and tmax of a ray without an end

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

// Triangle.flags: what a traversal must check before it accepts a hit on this triangle (set at
// import from the material; 0 for most triangles, so the check costs one compare).
CANOPY_CONST uint kTriangleAlphaMask = 1u; // material alphaMode MASK: alpha below the cutoff is no hit
CANOPY_CONST uint kTriangleCullBack = 2u;  // single-sided, not transmissive: its back face is no hit
// Transmissive (transmission > 0) or alphaMode BLEND: a shadow ray crosses it, attenuated by its
// transmittance (surface.glsl's acceptShadowHit, docs/shading.md "Shadow rays"); other rays hit it.
CANOPY_CONST uint kTriangleShadowTransmit = 4u;

// World-space triangle, flattened scene order. total: 48 bytes
struct Triangle {
    vec3 v0; uint material;
    vec3 v1; uint mesh;
    vec3 v2; uint flags;
};

// Per-triangle vertex attributes, one entry per triangle in the same order, each array present
// only when the scene needs it (SceneRefs address 0 otherwise). Corner a is v0, b v1, c v2.
struct TriangleNormals {   // world-space unit vertex normals (the face normal where a primitive has none). 36 bytes
    vec3 a; vec3 b; vec3 c;
};
struct TriangleUvs {       // one TEXCOORD_n set (zero where a primitive lacks it). 24 bytes
    vec2 a; vec2 b; vec2 c;
};
struct TriangleColors {    // COLOR_0 as linear RGBA (white where a primitive lacks it). 48 bytes
    vec4 a; vec4 b; vec4 c;
};
// World-space unit vertex tangents (xyz) with the bitangent's sign (w = +1 or -1: bitangent =
// cross(normal, tangent) * w, glTF's TANGENT), present when a used material has a normal
// texture: TANGENT where a primitive has it, else generated (engine/scene/tangents.cpp). 48 bytes
struct TriangleTangents {
    vec4 a; vec4 b; vec4 c;
};

// A ray in flight. dir need not be normalised for queries; eye rays are normalised so that
// t is the distance from the eye. tmin = -0.0 (the sign bit alone) marks a ray that leaves a
// surface (shadow, reflection, refraction): its hits within float error of t = 0 are rejected
// (intersect.glsl); it compares as 0 everywhere else. tmax < tmin: inactive. total: 32 bytes
struct Ray {
    vec3 origin; float tmin;
    vec3 dir;    float tmax;
};

// Closest hit (or any-hit result). prim = kInvalid on a miss. total: 16 bytes
struct Hit {
    float t; uint prim; float u; float v;
};

// Sampler wrap modes (glTF sampler wrapS / wrapT).
CANOPY_CONST uint kWrapRepeat = 0u;
CANOPY_CONST uint kWrapClamp = 1u;
CANOPY_CONST uint kWrapMirror = 2u;

// A decoded texture: RGBA8 texels (r in the low byte) of a full mip chain, level 0 first, each
// level max(1, w >> l) x max(1, h >> l), row 0 at the top (the image's first row), in
// SceneRefs.texels from texelOffset on. srgb: texels hold sRGB-encoded colour (decoded to linear
// per texel before filtering); the levels below 0 were averaged in linear space. total: 32 bytes
struct Texture {
    uint texelOffset; uint width; uint height; uint levels;
    uint wrapS; uint wrapT; uint srgb; uint nearest; // nearest: magFilter NEAREST (else bilinear)
};

// A material's use of a texture, KHR_texture_transform folded in:
// uv' = offset + rotate(rotation) * (scale * uv) as the extension defines. total: 32 bytes
struct TextureRef {
    int texture;     // index into the scene's textures; -1: none
    uint texCoord;   // TEXCOORD_n set: 0 or 1
    float rotation;  // radians
    float pad;
    vec2 offset;
    vec2 scale;
};

CANOPY_CONST uint kAlphaOpaque = 0u;
CANOPY_CONST uint kAlphaMask = 1u;
CANOPY_CONST uint kAlphaBlend = 2u;   // shaded with weight alpha, a continuation ray straight on with 1 - alpha

// Material.layers: which of KHR_materials_specular, _clearcoat, _volume a material has (the shade
// pass runs a layer's code only where its variant is compiled in and the bit is set).
CANOPY_CONST uint kLayerSpecular = 1u;
CANOPY_CONST uint kLayerClearcoat = 2u;
CANOPY_CONST uint kLayerVolume = 4u;

// Material: glTF metallic-roughness with KHR_materials_transmission, _ior, _emissive_strength,
// _specular, _clearcoat, _volume, normal and occlusion textures. C++ defaults are glTF's (a
// default-constructed Material is glTF's default material). total: 400 bytes
struct Material {
    vec4 baseColor CANOPY_INIT(vec4(1.0f));
    vec3 emissive CANOPY_INIT(vec3(0.0f)); float metallic CANOPY_INIT(1.0f); // emissive: factor x strength
    float roughness CANOPY_INIT(1.0f); float transmission CANOPY_INIT(0.0f);
    float ior CANOPY_INIT(1.5f); float alphaCutoff CANOPY_INIT(0.5f);
    uint alphaMode CANOPY_INIT(0u); uint doubleSided CANOPY_INIT(0u);
    float normalScale CANOPY_INIT(1.0f);        // normalTexture.scale: the texel's x and y times it
    float occlusionStrength CANOPY_INIT(1.0f);  // occlusionTexture.strength: 1 + strength * (texel.r - 1)
    TextureRef baseColorTexture CANOPY_INIT((TextureRef{-1, 0u, 0.0f, 0.0f, vec2(0.0f), vec2(1.0f)}));
    TextureRef metallicRoughnessTexture CANOPY_INIT((TextureRef{-1, 0u, 0.0f, 0.0f, vec2(0.0f), vec2(1.0f)}));
    TextureRef emissiveTexture CANOPY_INIT((TextureRef{-1, 0u, 0.0f, 0.0f, vec2(0.0f), vec2(1.0f)}));
    TextureRef normalTexture CANOPY_INIT((TextureRef{-1, 0u, 0.0f, 0.0f, vec2(0.0f), vec2(1.0f)}));     // linear
    TextureRef occlusionTexture CANOPY_INIT((TextureRef{-1, 0u, 0.0f, 0.0f, vec2(0.0f), vec2(1.0f)}));  // linear, red
    vec3 specularColor CANOPY_INIT(vec3(1.0f)); float specular CANOPY_INIT(1.0f); // KHR_materials_specular factors
    // KHR_materials_volume: the absorption coefficient per unit distance, -ln(attenuationColor) /
    // attenuationDistance (computed at import; 0: none).
    vec3 attenuation CANOPY_INIT(vec3(0.0f)); uint layers CANOPY_INIT(0u); // kLayerSpecular | kLayerClearcoat | kLayerVolume
    float clearcoat CANOPY_INIT(0.0f); float clearcoatRoughness CANOPY_INIT(0.0f); // KHR_materials_clearcoat factors
    float layerPad0 CANOPY_INIT(0.0f); float layerPad1 CANOPY_INIT(0.0f);
    TextureRef specularTexture CANOPY_INIT((TextureRef{-1, 0u, 0.0f, 0.0f, vec2(0.0f), vec2(1.0f)}));       // linear, alpha
    TextureRef specularColorTexture CANOPY_INIT((TextureRef{-1, 0u, 0.0f, 0.0f, vec2(0.0f), vec2(1.0f)}));  // sRGB, rgb
    TextureRef clearcoatTexture CANOPY_INIT((TextureRef{-1, 0u, 0.0f, 0.0f, vec2(0.0f), vec2(1.0f)}));      // linear, red
    TextureRef clearcoatRoughnessTexture CANOPY_INIT((TextureRef{-1, 0u, 0.0f, 0.0f, vec2(0.0f), vec2(1.0f)})); // linear, green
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

// One emissive triangle as a light (docs/shading.md, "Sampled lights"; engine/scene/emissive_lights.h):
// chosen with probability `probability` (its power, emissive luminance x area, over the scene's),
// by the first entry whose `cdf` exceeds a number in [0, 1). total: 16 bytes
struct EmissiveTriangle {
    uint prim; float cdf; float probability; uint pad;
};

// The frame's camera (shared/camera_ray.h makes its rays): DESIGN.md's pinhole, or a glTF
// orthographic camera. Positions are relative to the scene's origin (Scene::origin). total: 96 bytes
struct CameraGpu {
    vec3 eye;     float tanHalfFov;   // perspective: tan(vertical fov / 2)
    vec3 forward; float aspect;       // width / height
    vec3 right;   uint width;
    vec3 up;      uint height;
    float xmag; float ymag; float znear; uint orthographic; // orthographic (1): half-width, half-height, ray start
    // The eye's rounding residual: eye + eyeLow, summed in double, is the eye relative to the origin
    // to the precision of double. The shaders never read it: the frame session re-expresses the
    // camera about the origin it re-centred the scene on (engine/scene/scene_recentre.h).
    vec3 eyeLow;  uint pad;
};


// Treelets (the report's III.C and IV.C): the BVH cut into subtrees that each fit one workgroup's
// shared memory. A treelet's internal nodes are stored contiguously, depth-first from its root
// (local node 0); a child word tells in its top two bits what the child is.
CANOPY_CONST uint kChildKindMask = 0xC0000000u;
CANOPY_CONST uint kChildIndexMask = 0x3FFFFFFFu;
CANOPY_CONST uint kChildInner = 0x00000000u;    // local node index in the same treelet
CANOPY_CONST uint kChildLeaf = 0x40000000u;     // local index in the treelet's leaf table
CANOPY_CONST uint kChildTreelet = 0x80000000u;  // id of a child treelet, entered at its root

// Internal node of a treelet: the BvhNode's boxes with child words. total: 64 bytes
struct TreeletNode {
    vec3 lmin; uint left;
    vec3 lmax; uint right;
    vec3 rmin; uint parent;      // local index of the parent; kInvalid at the treelet's root
    vec3 rmax; uint globalNode;  // index of this node in the LBVH (tests, debugging)
};

// One treelet. total: 32 bytes
struct Treelet {
    uint nodeBase;       // first TreeletNode
    uint nodeCount;      // 0 only for the one-leaf tree (then leafCount = 1: the whole tree is a leaf)
    uint leafBase;       // first TreeletLeaf
    uint leafCount;
    uint parentTreelet;  // kInvalid for the root treelet
    uint parentNode;     // local index, in the parent treelet, of the node whose child is our root
    uint rootNode;       // LBVH index of the root node
    uint rootDepth;      // depth of the root in the LBVH (root = 0)
};

// A leaf as the treelet traversal needs it: a range of the sorted primitive indices. total: 8 bytes
struct TreeletLeaf {
    uint first; uint count;
};

// A ray's place in the treelet traversal between rounds. total: 24 bytes
CANOPY_CONST uint kTreeletDone = 0xFFFFFFFFu;  // TraversalState.treelet of a finished ray
struct TraversalState {
    uint treelet;        // next treelet to visit, kTreeletDone when finished
    uint node;           // kInvalid: enter at the treelet's root; else the local node to back-track from
    uint from;           // child word (of `node`) the ray comes back up from
    uint pad;
    uvec2 trail;         // bit trail (Afra & Szirmay-Kalos 2013), 64 bits: x low, y high; bit 0 is
                         // the level of `node` (1 = its other child is still to visit)
};

#ifdef __cplusplus
static_assert(sizeof(TreeletNode) == 64, "TreeletNode layout");
static_assert(sizeof(Treelet) == 32, "Treelet layout");
static_assert(sizeof(TreeletLeaf) == 8, "TreeletLeaf layout");
static_assert(sizeof(TraversalState) == 24, "TraversalState layout");
static_assert(sizeof(BvhNode) == 64, "BvhNode layout");
static_assert(sizeof(BvhLeaf) == 32, "BvhLeaf layout");
static_assert(sizeof(Triangle) == 48, "Triangle layout");
static_assert(sizeof(Ray) == 32, "Ray layout");
static_assert(sizeof(Hit) == 16, "Hit layout");
static_assert(sizeof(Material) == 400 && sizeof(Material) % 16 == 0, "Material layout");
static_assert(sizeof(TextureRef) == 32, "TextureRef layout");
static_assert(sizeof(Texture) == 32, "Texture layout");
static_assert(sizeof(TriangleNormals) == 36, "TriangleNormals layout");
static_assert(sizeof(TriangleUvs) == 24, "TriangleUvs layout");
static_assert(sizeof(TriangleColors) == 48, "TriangleColors layout");
static_assert(sizeof(TriangleTangents) == 48, "TriangleTangents layout");
static_assert(sizeof(Light) == 64, "Light layout");
static_assert(sizeof(EmissiveTriangle) == 16, "EmissiveTriangle layout");
static_assert(sizeof(CameraGpu) == 96, "CameraGpu layout");
} // namespace canopy::gpu
#endif

#endif
