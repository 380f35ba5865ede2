// Vertex tangents for normal textures where a primitive has no TANGENT: glTF 2.0 3.7.2.1 asks
// for MikkTSpace (Mikkelsen 2008); tangents.cpp writes its rules out. Internal to engine/scene
// (and its tests).
#pragma once
#include <vector>
#include <glm/glm.hpp>

namespace canopy {

/// One corner of a triangle list: its position, unit normal and the uv of the set the normal
/// texture reads. Triangle t is corners 3t, 3t + 1, 3t + 2, counter-clockwise seen from the front.
struct TangentCorner {
    glm::vec3 position{0.0f};
    glm::vec3 normal{0.0f, 0.0f, 1.0f};
    glm::vec2 uv{0.0f};
};

/// One tangent per corner: xyz a unit vector perpendicular to the corner's normal along
/// increasing u, w = +1 or -1 so that cross(normal, xyz) * w points along decreasing v (glTF's
/// convention: the normal texture's +Y is up in the image, and v = 0 is the image's top row).
/// Corners equal in position, normal and uv share their tangent where their triangles' uv maps
/// have the same orientation (a mirrored uv island gets its own). Never NaN: a corner whose
/// triangles all have degenerate uvs (or a zero normal) gets perpendicularTo(normal) with w = +1.
std::vector<glm::vec4> generateTangents(const std::vector<TangentCorner>& corners);

/// A unit vector perpendicular to unit `n` (Duff et al. 2017, "Building an Orthonormal Basis,
/// Revisited", JCGT 6(1)); (1, 0, 0) for a zero or non-finite n.
glm::vec3 perpendicularTo(glm::vec3 n);

} // namespace canopy
