#include "test_support.h"
#include <gtest/gtest.h>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <sys/wait.h>

namespace canopy::test {
namespace fs = std::filesystem;

// The compiled-in folders, unless the environment moves them (a bundle run on another machine).
static std::string folder(const char* env, const char* compiled) {
    const char* v = std::getenv(env);
    return v && *v ? v : compiled;
}

std::string sourcePath(const std::string& relative) { return folder("CANOPY_SOURCE_DIR", CANOPY_SOURCE_DIR) + "/" + relative; }

std::string binaryPath(const std::string& relative) { return folder("CANOPY_BINARY_DIR", CANOPY_BINARY_DIR) + "/" + relative; }

std::string fixturePath(const std::string& name) {
    const std::string base = binaryPath("fixtures/" + name + "/" + name);
    for (const char* ext : {".gltf", ".glb"})
        if (fs::exists(base + ext)) return base + ext;
    ADD_FAILURE() << "fixture " << name << " missing in " << binaryPath("fixtures") << " (the build writes it: tools/make_fixtures.cpp)";
    return base + ".gltf";
}

std::string corpusDir() {
    const char* scenes = std::getenv("CANOPY_SCENES");
    if (scenes && *scenes) return scenes;
    return folder("CANOPY_SHARED_DIR", CANOPY_SHARED_DIR) + "/scenes";
}

bool corpusRequired() {
    const char* v = std::getenv("CANOPY_REQUIRE_SCENES");
    return v && std::string(v) == "1";
}

std::string corpusScene(const std::string& name) {
    const fs::path dir = corpusDir();
    for (const fs::path& p : {dir / name / (name + ".glb"), dir / name / (name + ".gltf"),
                              dir / "Models" / name / "glTF-Binary" / (name + ".glb"), dir / "Models" / name / "glTF" / (name + ".gltf"),
                              dir / name / "glTF-Binary" / (name + ".glb"), dir / name / "glTF" / (name + ".gltf")})
        if (fs::exists(p)) return p.string();
    if (corpusRequired()) ADD_FAILURE() << corpusMissing(name) << " (CANOPY_REQUIRE_SCENES=1)";
    return "";
}

std::string corpusMissing(const std::string& name) {
    return "corpus scene " + name + " not found in " + corpusDir() +
           " (CANOPY_SCENES=DIR: a folder of NAME/NAME.gltf|glb or a glTF-Sample-Assets checkout)";
}

std::string scenePathOf(const std::string& n) {
    if (n.rfind("fixture:", 0) == 0) return fixturePath(n.substr(8));
    if (n.rfind("asset:", 0) == 0) return sourcePath("assets/" + n.substr(6) + ".gltf");
    if (n == "cornell_box") return sourcePath("assets/cornell_box.gltf");
    return corpusScene(n);
}

std::string tempDir(const std::string& name) {
    fs::path p = fs::path(binaryPath("test-output")) / name;
    fs::remove_all(p);
    fs::create_directories(p);
    return p.string();
}

static std::string savedLibraryPath;

bool useMesa25() {
    const std::string dir = folder("CANOPY_MESA25_DIR", CANOPY_MESA25_DIR);
    if (!fs::exists(dir + "/lvp_icd.json")) {
        ADD_FAILURE() << "Mesa 25's lavapipe missing in " << dir << " (run tools/get_mesa25.sh)";
        return false;
    }
    const char* lib = std::getenv("LD_LIBRARY_PATH");
    savedLibraryPath = lib ? lib : "";
    setenv("VK_DRIVER_FILES", (dir + "/lvp_icd.json").c_str(), 1);
    setenv("VK_ICD_FILENAMES", (dir + "/lvp_icd.json").c_str(), 1);
    setenv("LD_LIBRARY_PATH", (dir + "/usr/lib/x86_64-linux-gnu" + (lib && *lib ? ":" + savedLibraryPath : "")).c_str(), 1);
    return true;
}

void unsetMesa25() {
    unsetenv("VK_DRIVER_FILES");
    unsetenv("VK_ICD_FILENAMES");
    if (savedLibraryPath.empty()) unsetenv("LD_LIBRARY_PATH");
    else setenv("LD_LIBRARY_PATH", savedLibraryPath.c_str(), 1);
}

static std::string slurp(const std::string& path) {
    std::ifstream f(path);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
}

CommandResult runCanopy(const std::string& args, int timeoutSeconds) {
    static int counter = 0;
    std::string dir = binaryPath("test-output/cli");
    fs::create_directories(dir);
    std::string stem = dir + "/run" + std::to_string(::getpid()) + "_" + std::to_string(counter++);
    std::string cmd = "timeout " + std::to_string(timeoutSeconds) + " " + folder("CANOPY_EXE", CANOPY_EXE) + " " + args + " >" + stem +
                      ".out 2>" + stem + ".err";
    int status = std::system(cmd.c_str());
    CommandResult r;
    r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    r.out = slurp(stem + ".out");
    r.err = slurp(stem + ".err");
    return r;
}

void PrintTo(const SceneCase& c, std::ostream* os) { *os << c.name; }

std::string caseNameOf(const std::string& n) {
    const auto colon = n.find(':');
    return colon == std::string::npos ? n : n.substr(0, colon) + "_" + n.substr(colon + 1);
}

} // namespace canopy::test
