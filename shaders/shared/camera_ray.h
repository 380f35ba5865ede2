// The eye ray of a pixel's sample, one definition for raygen.comp, the CPU reference and the
// bench's eye rays (docs/shading.md, "Cameras"). (sx, sy) is the sample's position on the image in
// [-1, 1] (x right, y up; row 0 at the top).
// - Perspective (DESIGN.md's camera model): from the eye through
//   forward + sx * tanHalfFov * aspect * right + sy * tanHalfFov * up, normalised; t is the distance
//   from the eye.
// - Orthographic (glTF 2.0 3.10.3, its projection matrix read backwards): parallel rays along
//   forward from the point eye + sx * xmag * right + sy * ymag * up + znear * forward on the near
//   plane; t is the distance from that plane. xmag and ymag are the view's half-width and
//   half-height as the file gives them (the image's aspect does not change them).
#ifndef CANOPY_CAMERA_RAY_H
#define CANOPY_CAMERA_RAY_H
#include "gpu_layout.h"

#ifdef __cplusplus
namespace canopy::gpu {
#define CANOPY_FN inline
#define CANOPY_RAY(o, tmin, d, tmax) Ray{o, tmin, d, tmax}
using glm::normalize;
#else
#define CANOPY_FN
#define CANOPY_RAY(o, tmin, d, tmax) Ray(o, tmin, d, tmax)
#endif

/// The ray through image position `jitter` of pixel (x, y) (jitter in [0, 1)^2; 0.5, 0.5: its centre).
CANOPY_FN Ray cameraRay(CameraGpu cam, uint x, uint y, vec2 jitter) {
    float px = (float(x) + jitter.x) / float(cam.width) * 2.0f - 1.0f;
    float py = 1.0f - (float(y) + jitter.y) / float(cam.height) * 2.0f;
    if (cam.orthographic != 0u) {
        vec3 origin = cam.eye + (px * cam.xmag) * cam.right + (py * cam.ymag) * cam.up + cam.znear * cam.forward;
        return CANOPY_RAY(origin, 0.0f, cam.forward, kBig);
    }
    float sx = px * cam.tanHalfFov * cam.aspect;
    float sy = py * cam.tanHalfFov;
    vec3 dir = normalize(cam.forward + sx * cam.right + sy * cam.up);
    return CANOPY_RAY(cam.eye, 0.0f, dir, kBig);
}

#undef CANOPY_FN
#undef CANOPY_RAY
#ifdef __cplusplus
} // namespace canopy::gpu
#endif
#endif
