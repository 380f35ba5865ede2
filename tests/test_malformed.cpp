// The malformed-glTF corpus (tests/data/malformed): `canopy info FILE` on each file gives the exit
// code and the single stderr line recorded in expected.txt (written from the importer's code, then
// confirmed by running; see the folder's README.md). Every corpus file must be listed there.
#include <gtest/gtest.h>
#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>
#include "support/test_support.h"

namespace fs = std::filesystem;
using namespace canopy;

namespace {

constexpr size_t kMinMalformed = 30;
constexpr uintmax_t kMaxCorpusFileBytes = 16 * 1024; // "tiny"

struct Expected {
    std::string file;
    int exitCode = -1;
    std::string line; // with {FILE} for the path
};

std::string corpusDir() { return test::sourcePath("tests/data/malformed"); }

std::vector<Expected> readExpected() {
    std::ifstream in(corpusDir() + "/expected.txt", std::ios::binary);
    EXPECT_TRUE(in) << "cannot open " << corpusDir() << "/expected.txt";
    std::vector<Expected> rows;
    std::string line;
    int lineNo = 0;
    while (std::getline(in, line)) {
        ++lineNo;
        if (line.empty() || line[0] == '#') continue;
        size_t a = line.find('\t'), b = a == std::string::npos ? a : line.find('\t', a + 1);
        if (b == std::string::npos) {
            ADD_FAILURE() << "expected.txt line " << lineNo << ": not FILE<TAB>EXIT<TAB>LINE: " << line;
            continue;
        }
        Expected e;
        e.file = line.substr(0, a);
        e.exitCode = std::stoi(line.substr(a + 1, b - a - 1));
        e.line = line.substr(b + 1);
        rows.push_back(e);
    }
    return rows;
}

std::string substitute(std::string text, const std::string& path) {
    for (size_t at; (at = text.find("{FILE}")) != std::string::npos;) text.replace(at, 6, path);
    return text;
}

std::vector<std::string> lines(const std::string& text) {
    std::vector<std::string> out;
    std::istringstream in(text);
    for (std::string l; std::getline(in, l);) out.push_back(l);
    return out;
}

// A scene file of the corpus: what `canopy info` is run on. Companion .bin buffers and the
// folder's own documents are not scenes.
bool isSceneFile(const fs::path& p) {
    std::string ext = p.extension().string();
    return ext == ".gltf" || ext == ".glb";
}

} // namespace

TEST(MalformedCorpus, EveryFileIsListedOnceAndThereAreEnough) {
    auto rows = readExpected();
    std::map<std::string, int> listed;
    size_t malformed = 0;
    for (const auto& r : rows) {
        ++listed[r.file];
        if (r.exitCode != 0) ++malformed;
    }
    for (const auto& [file, n] : listed) {
        EXPECT_EQ(n, 1) << file << " is listed " << n << " times in expected.txt";
        EXPECT_TRUE(fs::is_regular_file(corpusDir() + "/" + file)) << file << " is listed but missing";
    }
    std::set<std::string> known = {"README.md", "expected.txt"};
    size_t scenes = 0;
    for (const auto& entry : fs::directory_iterator(corpusDir())) {
        std::string name = entry.path().filename().string();
        EXPECT_TRUE(entry.is_regular_file()) << name << " is not a plain file";
        EXPECT_LE(entry.file_size(), kMaxCorpusFileBytes) << name << " is not tiny";
        if (known.count(name)) continue;
        if (isSceneFile(entry.path())) {
            ++scenes;
            EXPECT_EQ(listed.count(name), 1u) << name << " is in the corpus but not in expected.txt";
        } else {
            EXPECT_EQ(entry.path().extension(), ".bin") << name << ": only .gltf, .glb and .bin belong here";
        }
    }
    EXPECT_EQ(scenes, listed.size());
    EXPECT_GE(malformed, kMinMalformed) << "the corpus should hold at least " << kMinMalformed << " malformed files";
}

TEST(MalformedCorpus, CanopyInfoGivesTheExpectedOneLine) {
    auto rows = readExpected();
    ASSERT_FALSE(rows.empty());
    for (const auto& r : rows) {
        SCOPED_TRACE(r.file);
        const std::string path = corpusDir() + "/" + r.file;
        if (r.exitCode != 0) { // a failure names the command and the file first
            EXPECT_EQ(r.line.rfind("canopy info: {FILE}: ", 0), 0u) << "expected.txt line for " << r.file;
        }
        auto result = test::runCanopy("info '" + path + "'", 60);
        EXPECT_EQ(result.exitCode, r.exitCode) << "stderr: " << result.err;
        auto errLines = lines(result.err);
        ASSERT_EQ(errLines.size(), 1u) << "stderr: " << result.err;
        EXPECT_EQ(errLines[0], substitute(r.line, path));
        if (r.exitCode != 0) {
            EXPECT_TRUE(result.out.empty()) << "stdout: " << result.out;
        }
    }
}
