#include "meshes.h"
#include <cmath>
#include "gltf_document.h"

namespace shading_scenes {

// A planar quad a b c d, counter-clockwise seen from its front: its own four vertices with the
// flat normal and the given uvs; two triangles (a b c) and (a c d).
void addQuad(MeshData& m, glm::vec3 a, glm::vec3 b, glm::vec3 c, glm::vec3 d, glm::vec4 colour, QuadUv uv) {
    glm::vec3 n = glm::normalize(glm::cross(b - a, d - a));
    uint32_t base = uint32_t(m.positions.size());
    const glm::vec3 corners[4] = {a, b, c, d};
    for (int k = 0; k < 4; ++k) {
        m.vertex(corners[k], n);
        m.uvs.push_back(uv[size_t(k)]);
        m.colors.push_back(colour);
    }
    m.indices.insert(m.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
}

// A w x h panel in the z = 0 plane facing +z, centred at the origin, image upright seen from +z.
void addPanel(MeshData& m, float w, float h) {
    addQuad(m, {-w / 2, h / 2, 0}, {-w / 2, -h / 2, 0}, {w / 2, -h / 2, 0}, {w / 2, h / 2, 0}, glm::vec4(1), kUpright);
}

// Axis-aligned box of half extents h centred at `centre`, faces outwards, each face's image upright
// seen from outside (+y up on the side faces; the top's v runs toward +z, the bottom's toward -z).
// Objects standing on a floor are built with centre.y = h.y, so that their bottom is exactly 0.
void addBox(MeshData& m, glm::vec3 h, glm::vec3 centre) {
    auto p = [&](float x, float y, float z) { return centre + glm::vec3(x * h.x, y * h.y, z * h.z); };
    const std::array<glm::vec3, 4> faces[6] = {
        // top-left, bottom-left, bottom-right, top-right
        {p(-1, 1, 1), p(-1, -1, 1), p(1, -1, 1), p(1, 1, 1)},     // +z
        {p(1, 1, -1), p(1, -1, -1), p(-1, -1, -1), p(-1, 1, -1)}, // -z
        {p(1, 1, 1), p(1, -1, 1), p(1, -1, -1), p(1, 1, -1)},     // +x
        {p(-1, 1, -1), p(-1, -1, -1), p(-1, -1, 1), p(-1, 1, 1)}, // -x
        {p(-1, 1, -1), p(-1, 1, 1), p(1, 1, 1), p(1, 1, -1)},     // +y
        {p(-1, -1, 1), p(-1, -1, -1), p(1, -1, -1), p(1, -1, 1)}, // -y
    };
    for (const auto& f : faces) addQuad(m, f[0], f[1], f[2], f[3], glm::vec4(1), kUpright);
}

// UV sphere, shared vertices (seam column duplicated, pole vertices per column), smooth normals,
// counter-clockwise from outside; uv: u = longitude / 2pi, v = colatitude / pi.
void addSphere(MeshData& m, glm::vec3 centre, float radius, int slices, int stacks) {
    uint32_t base = uint32_t(m.positions.size());
    for (int i = 0; i <= stacks; ++i) {
        double theta = kPi * i / stacks;
        for (int j = 0; j <= slices; ++j) {
            double phi = 2.0 * kPi * j / slices;
            glm::vec3 n(float(std::sin(theta) * std::cos(phi)), float(std::cos(theta)),
                        float(-std::sin(theta) * std::sin(phi)));
            if (i == 0 || i == stacks) n = glm::vec3(0.0f, i == 0 ? 1.0f : -1.0f, 0.0f);
            m.vertex(centre + radius * n, n);
            m.uvs.push_back({float(j) / float(slices), float(i) / float(stacks)});
            m.colors.push_back(glm::vec4(1));
        }
    }
    auto at = [&](int i, int j) { return base + uint32_t(i * (slices + 1) + j); };
    for (int i = 0; i < stacks; ++i)
        for (int j = 0; j < slices; ++j) {
            uint32_t a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
            if (i != 0) m.indices.insert(m.indices.end(), {a, b, d});
            if (i != stacks - 1) m.indices.insert(m.indices.end(), {d, b, c});
        }
}

// Horizontal checker of n x n cells over [-half, half]^2 at height y, facing +y: `pick` chooses
// each cell's mesh (one per material) and vertex colour.
void addChecker(float half, int n, float y, const std::function<void(MeshData*&, glm::vec4&, int, int)>& pick) {
    float cell = 2.0f * half / float(n);
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            float x0 = -half + cell * float(i), z0 = -half + cell * float(j);
            MeshData* target = nullptr;
            glm::vec4 colour(1);
            pick(target, colour, i, j);
            addQuad(*target, {x0, y, z0 + cell}, {x0 + cell, y, z0 + cell}, {x0 + cell, y, z0}, {x0, y, z0}, colour);
        }
}

} // namespace shading_scenes
