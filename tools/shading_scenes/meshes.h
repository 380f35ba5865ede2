// make_shading_scenes' geometry: triangle lists with optional per-vertex attributes
// (all-or-nothing per mesh), and the shapes its scenes are made of.
#pragma once
#include <array>
#include <cstdint>
#include <functional>
#include <vector>
#include <glm/glm.hpp>

namespace shading_scenes {

struct MeshData {
    std::vector<glm::vec3> positions, normals;
    std::vector<glm::vec2> uvs;
    std::vector<glm::vec4> colors;
    std::vector<uint32_t> indices;

    uint32_t vertex(glm::vec3 p, glm::vec3 n) {
        positions.push_back(p);
        normals.push_back(n);
        return uint32_t(positions.size() - 1);
    }
};

using QuadUv = std::array<glm::vec2, 4>;

// The corners top-left, bottom-left, bottom-right, top-right (counter-clockwise from the front)
// with the image upright on the front: uv (0,0) top-left, v growing downwards.
const QuadUv kUpright = {{{0, 0}, {0, 1}, {1, 1}, {1, 0}}};

// A planar quad a b c d, counter-clockwise seen from its front: its own four vertices with the
// flat normal and the given uvs; two triangles (a b c) and (a c d).
void addQuad(MeshData& m, glm::vec3 a, glm::vec3 b, glm::vec3 c, glm::vec3 d, glm::vec4 colour = glm::vec4(1),
             QuadUv uv = {{{0, 0}, {1, 0}, {1, 1}, {0, 1}}});

// A w x h panel in the z = 0 plane facing +z, centred at the origin, image upright seen from +z.
void addPanel(MeshData& m, float w, float h);

// Axis-aligned box of half extents h centred at `centre`, faces outwards, each face's image upright
// seen from outside (+y up on the side faces; the top's v runs toward +z, the bottom's toward -z).
// Objects standing on a floor are built with centre.y = h.y, so that their bottom is exactly 0.
void addBox(MeshData& m, glm::vec3 h, glm::vec3 centre = glm::vec3(0));

// UV sphere, shared vertices (seam column duplicated, pole vertices per column), smooth normals,
// counter-clockwise from outside; uv: u = longitude / 2pi, v = colatitude / pi.
void addSphere(MeshData& m, glm::vec3 centre, float radius, int slices, int stacks);

// Horizontal checker of n x n cells over [-half, half]^2 at height y, facing +y: `pick` chooses
// each cell's mesh (one per material) and vertex colour.
void addChecker(float half, int n, float y, const std::function<void(MeshData*&, glm::vec4&, int, int)>& pick);

} // namespace shading_scenes
