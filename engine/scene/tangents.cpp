// Tangent generation after Morten S. Mikkelsen, "Simulation of Wrinkled Surfaces Revisited",
// MSc thesis, University of Copenhagen, 2008 (MikkTSpace), which glTF 2.0 names for primitives
// without TANGENT. Written here from the thesis' rules, not from its reference code:
//   1. Per triangle, the tangent and bitangent are the surface's derivatives along u and v,
//      solved from the two edges and their uv differences (the triangle's uv map inverted).
//   2. Per corner, each is projected into the plane of the corner's normal and normalised, and
//      added to its vertex's sum weighted by the corner's angle (measured in that plane), so that
//      a vertex's tangent does not depend on how its fan is split into triangles.
//   3. Vertices are the corners equal in position, normal and uv; a vertex whose triangles map
//      uv with opposite orientations (a mirrored island) keeps one sum per orientation, so that
//      its two sides do not cancel.
//   4. The sum is orthonormalised against the normal; the handedness is the sign that makes
//      cross(normal, tangent) * w the bitangent glTF wants (along decreasing v, see tangents.h).
//   5. Triangles with degenerate uvs add nothing; their corners take the vertex's sum from the
//      other triangles where there is one, else any perpendicular tangent.
// Sums in double precision; the result is float.
#include "tangents.h"
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <map>

namespace canopy {

namespace {

// The plane's part of v (n unit), zero where it has none.
glm::dvec3 inPlane(glm::dvec3 v, glm::dvec3 n) { return v - n * glm::dot(n, v); }

glm::dvec3 unitOrZero(glm::dvec3 v) {
    const double len = glm::length(v);
    return len > 0.0 && std::isfinite(len) ? v / len : glm::dvec3(0.0);
}

// The key of a vertex: the bit patterns of position, normal and uv (+0 for -0).
using VertexKey = std::array<uint32_t, 8>;
VertexKey keyOf(const TangentCorner& c) {
    const float values[8] = {c.position.x, c.position.y, c.position.z, c.normal.x, c.normal.y, c.normal.z, c.uv.x, c.uv.y};
    VertexKey k;
    for (int i = 0; i < 8; ++i) {
        const float v = values[i] + 0.0f;
        std::memcpy(&k[size_t(i)], &v, 4);
    }
    return k;
}

struct Sum {
    glm::dvec3 tangent{0.0}, bitangent{0.0};
    double weight = 0.0;
};

} // namespace

glm::vec3 perpendicularTo(glm::vec3 n) {
    if (!(glm::dot(n, n) > 0.0f) || !std::isfinite(n.x + n.y + n.z)) return glm::vec3(1.0f, 0.0f, 0.0f);
    // Duff et al.'s first basis vector: unit and perpendicular for every unit n, no branch on
    // which component is small (the sign only avoids the division by zero at n.z = -1).
    const glm::dvec3 d = glm::normalize(glm::dvec3(n));
    const double sign = std::copysign(1.0, d.z);
    const double a = -1.0 / (sign + d.z), b = d.x * d.y * a;
    return glm::vec3(glm::dvec3(1.0 + sign * d.x * d.x * a, sign * b, -sign * d.x));
}

std::vector<glm::vec4> generateTangents(const std::vector<TangentCorner>& corners) {
    const size_t triangles = corners.size() / 3;
    std::map<VertexKey, uint32_t> vertexOf;
    std::vector<uint32_t> vertex(corners.size());
    for (size_t c = 0; c < triangles * 3; ++c)
        vertex[c] = vertexOf.emplace(keyOf(corners[c]), uint32_t(vertexOf.size())).first->second;
    // sums[2 * vertex + orientation]: orientation 1 where the triangle's uv map keeps its winding.
    std::vector<Sum> sums(vertexOf.size() * 2);
    std::vector<int> orientation(triangles, -1); // -1: degenerate uvs
    for (size_t t = 0; t < triangles; ++t) {
        const TangentCorner* c = &corners[3 * t];
        const glm::dvec3 e1 = glm::dvec3(c[1].position) - glm::dvec3(c[0].position);
        const glm::dvec3 e2 = glm::dvec3(c[2].position) - glm::dvec3(c[0].position);
        const glm::dvec2 d1 = glm::dvec2(c[1].uv) - glm::dvec2(c[0].uv), d2 = glm::dvec2(c[2].uv) - glm::dvec2(c[0].uv);
        const double det = d1.x * d2.y - d2.x * d1.y;
        if (!(det != 0.0) || !std::isfinite(det)) continue;
        // e1 = T d1.x + B d1.y, e2 = T d2.x + B d2.y, solved for T = dp/du and B = dp/dv.
        const glm::dvec3 tangent = (e1 * d2.y - e2 * d1.y) / det, bitangent = (e2 * d1.x - e1 * d2.x) / det;
        if (!std::isfinite(glm::dot(tangent, tangent) + glm::dot(bitangent, bitangent))) continue;
        orientation[t] = det > 0.0 ? 1 : 0;
        for (int k = 0; k < 3; ++k) {
            const glm::dvec3 n = unitOrZero(glm::dvec3(c[k].normal));
            const glm::dvec3 p = glm::dvec3(c[k].position);
            const glm::dvec3 a = unitOrZero(inPlane(glm::dvec3(c[(k + 1) % 3].position) - p, n));
            const glm::dvec3 b = unitOrZero(inPlane(glm::dvec3(c[(k + 2) % 3].position) - p, n));
            const double angle = std::acos(std::clamp(glm::dot(a, b), -1.0, 1.0));
            Sum& s = sums[2 * vertex[3 * t + size_t(k)] + size_t(orientation[t])];
            s.tangent += angle * unitOrZero(inPlane(tangent, n));
            s.bitangent += angle * unitOrZero(inPlane(bitangent, n));
            s.weight += angle;
        }
    }
    std::vector<glm::vec4> out(corners.size(), glm::vec4(1.0f, 0.0f, 0.0f, 1.0f));
    for (size_t c = 0; c < triangles * 3; ++c) {
        const glm::dvec3 n = unitOrZero(glm::dvec3(corners[c].normal));
        const Sum* pair = &sums[2 * vertex[c]];
        const int o = orientation[c / 3];
        // A degenerate triangle's corner: the vertex's larger sum, if any.
        const Sum& s = o >= 0 ? pair[o] : pair[1].weight > pair[0].weight ? pair[1] : pair[0];
        const glm::dvec3 t = unitOrZero(inPlane(s.tangent, n));
        if (glm::dot(n, n) == 0.0 || glm::dot(t, t) == 0.0) {
            out[c] = glm::vec4(perpendicularTo(corners[c].normal), 1.0f);
            continue;
        }
        // glTF's bitangent is cross(n, t) * w along -dp/dv.
        const double w = glm::dot(glm::cross(n, t), s.bitangent) > 0.0 ? -1.0 : 1.0;
        out[c] = glm::vec4(glm::vec3(t), float(w));
    }
    return out;
}

} // namespace canopy
