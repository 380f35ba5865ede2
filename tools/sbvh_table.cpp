// sbvh_table SCENE...: the binned SAH tree (--bvh sah) against the SBVH (--bvh sbvh) of each scene
// (a glTF path or a generated scene: soup:N, city:N), as one Markdown table on stdout: SAH cost
// (bvhStats: Ct = Ci = 1), references (primIndices entries) against triangles, leaves, depth and
// the CPU build time (one thread, this machine). The SAH costs do not depend on the device; the
// times are the CPU's. docs/benchmarks.md "Spatial splits" is its output.
#include <chrono>
#include <cstdio>
#include <exception>
#include <string>
#include "engine/reference/cpu_sah.h"
#include "engine/scene/generated_scene.h"

using namespace canopy;

int main(int argc, char** argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: sbvh_table SCENE... (glTF paths or soup:N, city:N)\n");
        return 2;
    }
    std::printf("| scene | triangles | SAH cost: sah | sbvh | references: sah | sbvh | depth: sah | sbvh | CPU build ms: sah | sbvh |\n");
    std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    for (int i = 1; i < argc; ++i) {
        try {
            const std::string name = argv[i];
            const Scene scene = loadAnyScene(name);
            reference::Bvh trees[2];
            double ms[2];
            for (int k = 0; k < 2; ++k) {
                const auto start = std::chrono::steady_clock::now();
                trees[k] = reference::buildBinnedSah(scene.triangles, k ? reference::sbvhOptions() : reference::SahOptions{});
                ms[k] = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
            }
            const reference::BvhStats a = reference::bvhStats(trees[0]), b = reference::bvhStats(trees[1]);
            const std::string shortName = name.substr(name.find_last_of('/') + 1);
            std::printf("| %s | %zu | %.1f | %.1f | %zu | %zu (%.2fx) | %u | %u | %.0f | %.0f |\n", shortName.c_str(),
                        scene.triangles.size(), a.sahCost, b.sahCost, trees[0].primIndices.size(), trees[1].primIndices.size(),
                        scene.triangles.empty() ? 0.0 : double(trees[1].primIndices.size()) / double(scene.triangles.size()),
                        a.depth, b.depth, ms[0], ms[1]);
            std::fflush(stdout);
        } catch (const std::exception& e) {
            std::fprintf(stderr, "sbvh_table: %s: %s\n", argv[i], e.what());
            return 1;
        }
    }
    return 0;
}
