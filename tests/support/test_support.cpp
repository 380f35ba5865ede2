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

std::string sharedPath(const std::string& relative) {
    std::string p = folder("CANOPY_SHARED_DIR", CANOPY_SHARED_DIR) + "/" + relative;
    if (!fs::exists(p)) ADD_FAILURE() << "shared file missing: " << p << " (tests expect ../shared beside the repo)";
    return p;
}

std::string binaryPath(const std::string& relative) { return folder("CANOPY_BINARY_DIR", CANOPY_BINARY_DIR) + "/" + relative; }

std::string scenePath(const std::string& name) {
    std::string base = folder("CANOPY_SHARED_DIR", CANOPY_SHARED_DIR) + "/scenes/" + name + "/" + name;
    if (fs::exists(base + ".glb")) return base + ".glb";
    return sharedPath("scenes/" + name + "/" + name + ".gltf");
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

VulkanContext& lavapipe() {
    static VulkanContext ctx = [] {
        ContextOptions o;
        // CANOPY_TEST_DEVICE=gpu runs the same checks on a GPU (the device tool's machine).
        const char* device = std::getenv("CANOPY_TEST_DEVICE");
        o.device = device && *device ? device : "lavapipe";
        const char* validation = std::getenv("CANOPY_VALIDATION");
        o.validation = !(validation && std::string(validation) == "0");
        // CANOPY_TEST_STAGING=1: buffers unmapped, copies through staging, as on a GPU.
        const char* staging = std::getenv("CANOPY_TEST_STAGING");
        o.stagingOnly = staging && std::string(staging) == "1";
        o.rayTracing = true; // where the device has it (Mesa 25's lavapipe, the GPU): test_driver_gpu
        return createContext(o);
    }();
    return ctx;
}

std::string SceneCase::path() const {
    std::string n = name;
    if (n.rfind("asset:", 0) == 0) return sourcePath("assets/" + n.substr(6) + ".gltf");
    return n == "cornell_box" ? sourcePath("assets/cornell_box.gltf") : scenePath(n);
}

void PrintTo(const SceneCase& c, std::ostream* os) { *os << c.name; }

} // namespace canopy::test
