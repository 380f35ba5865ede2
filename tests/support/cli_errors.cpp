#include "support/cli_errors.h"
#include <fstream>

namespace canopy::test {

int lineCount(const std::string& s) {
    int n = 0;
    for (char c : s) n += c == '\n';
    return n + (!s.empty() && s.back() != '\n');
}

CommandResult expectOneLineError(const std::string& args, const std::string& mustMention, int exitCode) {
    CommandResult r = runCanopy(args);
    EXPECT_EQ(r.exitCode, exitCode) << args << "\n" << r.err;
    EXPECT_EQ(lineCount(r.err), 1) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(mustMention), std::string::npos) << args << ": '" << r.err << "' should name " << mustMention;
    return r;
}

std::string cornell() { return sourcePath("assets/cornell_box.gltf"); }

nlohmann::json readJson(const std::string& path) {
    std::ifstream f(path);
    EXPECT_TRUE(f.good()) << path << " was not written";
    return nlohmann::json::parse(f);
}

} // namespace canopy::test
