// `canopy --version`.
#pragma once
#include <string>

namespace canopy::cli {

/// "canopy 0.1 (git 0123456789ab)": CMake's project version and the commit at configure time,
/// or "canopy 0.1" where git could not say.
std::string versionLine();

} // namespace canopy::cli
