// The environment map and its sampling CDFs (PBRT v3, 14.2.4, "Infinite Area Lights": the
// piecewise-constant 2D distribution over the equirectangular image, each texel weighted by its
// luminance x sin(theta) so that the poles' small solid angles are not oversampled).
#include "environment_map.h"

#include <cmath>

#include "core/error.h"
#include "image/image.h"
#include "scene/scene.h"

namespace canopy {
namespace {

// Prefix sums in double, stored as floats normalised so that the last is 1 exactly; all-zero
// weights give the uniform CDF.
void writeCdf(const double* weights, size_t n, float* out) {
    double total = 0.0;
    for (size_t i = 0; i < n; ++i) total += weights[i];
    double run = 0.0;
    for (size_t i = 0; i < n; ++i) {
        run += total > 0.0 ? weights[i] : 1.0;
        out[i] = float(run / (total > 0.0 ? total : double(n)));
    }
    out[n - 1] = 1.0f;
}

} // namespace

EnvironmentMap environmentFromImage(const ImageF& image, const std::string& path) {
    if (image.width == 0 || image.height == 0 || image.channels < 3)
        throw Error(path + ": empty environment image (an RGB equirectangular .hdr is needed)");
    EnvironmentMap m;
    m.kind = EnvironmentKind::Map;
    m.path = path;
    m.width = image.width;
    m.height = image.height;
    const size_t w = m.width, h = m.height;
    m.radiance.resize(w * h);
    std::vector<double> weights(w * h), rows(h);
    for (size_t y = 0; y < h; ++y) {
        const double sinTheta = std::sin(M_PI * (double(y) + 0.5) / double(h));
        for (size_t x = 0; x < w; ++x) {
            const float* t = &image.data[(y * w + x) * image.channels];
            const glm::vec3 c(t[0], t[1], t[2]);
            if (!std::isfinite(c.r) || !std::isfinite(c.g) || !std::isfinite(c.b) || c.r < 0.0f || c.g < 0.0f || c.b < 0.0f)
                throw Error(path + ": texel (" + std::to_string(x) + ", " + std::to_string(y) + ") is negative or not finite");
            m.radiance[y * w + x] = c;
            weights[y * w + x] = (0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b) * sinTheta;
            rows[y] += weights[y * w + x];
        }
    }
    m.rowCdf.resize(h);
    m.texelCdf.resize(w * h);
    writeCdf(rows.data(), h, m.rowCdf.data());
    for (size_t y = 0; y < h; ++y) writeCdf(&weights[y * w], w, &m.texelCdf[y * w]);
    return m;
}

EnvironmentMap loadEnvironmentMap(const std::string& path) {
    return environmentFromImage(readHdr(path), path);
}

void setEnvironment(Scene& scene, const std::string& spec) {
    if (spec == "sky" || spec.empty()) {
        scene.environment = EnvironmentMap{};
        return;
    }
    scene.environment = spec == "none" ? EnvironmentMap{EnvironmentKind::None, "", 0, 0, {}, {}, {}} : loadEnvironmentMap(spec);
    if (scene.defaultLight) { // the default sun is part of the default sky
        scene.lights.clear();
        scene.defaultLight = false;
    }
}

} // namespace canopy
