// What the tests ask of the canopy command line's errors (every one is a single line naming the
// option or file, exit 2 for a usage error and 1 for any other), and the files they read back.
#pragma once
#include <string>
#include <nlohmann/json.hpp>
#include "support/test_support.h"

namespace canopy::test {

/// Lines of `s`; a last line without '\n' counts.
int lineCount(const std::string& s);

/// `canopy ARGS` exits with `exitCode` (1: the input cannot be honoured; 2: a mistake of the
/// command line itself) and writes one line to stderr that contains `mustMention`. Returns the run.
CommandResult expectOneLineError(const std::string& args, const std::string& mustMention, int exitCode = 1);
/// A mistake in the command line itself: exit 2.
inline CommandResult expectUsageError(const std::string& args, const std::string& mustMention) {
    return expectOneLineError(args, mustMention, 2);
}

/// assets/cornell_box.gltf, the scene most CLI tests render.
std::string cornell();

/// The JSON document in `path` (a stats file, bench's --json).
nlohmann::json readJson(const std::string& path);

} // namespace canopy::test
