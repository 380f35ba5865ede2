#include "aov.h"
#include <cstdio>
#include <limits>
#include <sstream>
#include "core/error.h"
#include "image/image.h"

namespace canopy {

std::vector<Aov> parseAovList(const std::string& list) {
    std::vector<Aov> out;
    std::stringstream ss(list);
    std::string name;
    while (std::getline(ss, name, ',')) {
        if (name == "depth") out.push_back(Aov::Depth);
        else if (name == "normal") out.push_back(Aov::Normal);
        else if (name == "prim") out.push_back(Aov::Prim);
        else throw Error("option --aov: unknown AOV '" + name + "' (depth, normal, prim)");
    }
    if (out.empty()) throw Error("option --aov: empty list (depth, normal, prim)");
    return out;
}

glm::vec3 geometricNormal(const gpu::Triangle& t) {
    glm::vec3 n = glm::cross(t.v1 - t.v0, t.v2 - t.v0);
    float len = glm::length(n);
    return len > 0.0f ? n / len : glm::vec3(0.0f);
}

void writeAovs(const std::string& prefix, const std::vector<Aov>& aovs, const Scene& scene,
               const std::vector<gpu::Hit>& hits, uint32_t width, uint32_t height) {
    size_t pixels = size_t(width) * height;
    for (Aov aov : aovs) {
        if (aov == Aov::Depth) {
            std::vector<float> depth(pixels);
            for (size_t i = 0; i < pixels; ++i)
                depth[i] = hits[i].prim == gpu::kInvalid ? std::numeric_limits<float>::infinity() : hits[i].t;
            writePfm(prefix + ".depth.pfm", width, height, 1, depth);
        } else if (aov == Aov::Normal) {
            std::vector<float> normal(pixels * 3, 0.0f);
            for (size_t i = 0; i < pixels; ++i) {
                if (hits[i].prim == gpu::kInvalid) continue;
                glm::vec3 n = geometricNormal(scene.triangles[hits[i].prim]);
                normal[3 * i] = n.x, normal[3 * i + 1] = n.y, normal[3 * i + 2] = n.z;
            }
            writePfm(prefix + ".normal.pfm", width, height, 3, normal);
        } else {
            std::string path = prefix + ".prim.bin";
            FILE* f = std::fopen(path.c_str(), "wb");
            if (!f) throw Error(path + ": cannot write");
            std::vector<uint32_t> prim(pixels);
            for (size_t i = 0; i < pixels; ++i) prim[i] = hits[i].prim; // x86 and every Vulkan host here: little-endian
            bool ok = std::fwrite(prim.data(), 4, pixels, f) == pixels;
            ok = (std::fclose(f) == 0) && ok;
            if (!ok) throw Error(path + ": write failed");
        }
    }
}

} // namespace canopy
