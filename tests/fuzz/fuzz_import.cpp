// libFuzzer target for the glTF importer (canopy::loadScene). Built and run by
// tools/fuzz_import.sh, not by CMake. Each input is written to a file in a private temp folder
// (.glb when it starts with the GLB magic, else .gltf) and loaded. A canopy::Error is the
// expected outcome for bad input; its message must be one non-empty line naming the file.
// Anything else escaping loadScene, a crash, or a sanitizer report is a finding.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>
#include "engine/core/error.h"
#include "engine/scene/scene.h"

namespace fs = std::filesystem;

namespace {

fs::path g_folder;

void writeFile(const fs::path& p, const unsigned char* data, size_t size) {
    std::ofstream f(p, std::ios::binary | std::ios::trunc);
    f.write(reinterpret_cast<const char*>(data), std::streamsize(size));
    if (!f) {
        std::fprintf(stderr, "fuzz_import: cannot write %s\n", p.string().c_str());
        std::abort();
    }
}

// Companion buffers that inputs may name by relative URI (the corpus uses these names).
void writeCompanions() {
    std::vector<unsigned char> tri(36, 0);
    const float p[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    std::memcpy(tri.data(), p, sizeof p);
    writeFile(g_folder / "triangle.bin", tri.data(), tri.size());
    writeFile(g_folder / "buffer_short.bin", tri.data(), 20);
    std::vector<unsigned char> longer = tri;
    longer.resize(48, 0);
    writeFile(g_folder / "buffer_long.bin", longer.data(), longer.size());
}

} // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    std::string tmpl = (fs::temp_directory_path() / "canopy-fuzz-XXXXXX").string();
    if (!mkdtemp(tmpl.data())) {
        std::perror("fuzz_import: mkdtemp");
        std::abort();
    }
    g_folder = tmpl;
    writeCompanions();
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const bool glb = size >= 4 && std::memcmp(data, "glTF", 4) == 0;
    const fs::path file = g_folder / (glb ? "input.glb" : "input.gltf");
    writeFile(file, data, size);
    const std::string path = file.string();
    try {
        canopy::Scene scene = canopy::loadScene(path);
        (void)scene;
    } catch (const canopy::Error& e) {
        // The importer's contract: one line, "FILE: what is wrong".
        std::string msg = e.what();
        if (msg.find('\n') != std::string::npos || msg.find('\r') != std::string::npos ||
            msg.rfind(path + ": ", 0) != 0 || msg.size() <= path.size() + 2) {
            std::fprintf(stderr, "fuzz_import: canopy::Error breaks the one-line 'FILE: what' contract: [%s]\n",
                         msg.c_str());
            std::abort();
        }
    }
    // Anything else (std::exception or not) escapes: libFuzzer reports it as a crash.
    return 0;
}
