#include "version.h"
#include "canopy_version.h" // written by tools/CMakeLists.txt at configure time

namespace canopy::cli {

std::string versionLine() {
    std::string commit = CANOPY_GIT_COMMIT;
    return std::string("canopy ") + CANOPY_VERSION + (commit.empty() ? "" : " (git " + commit + ")");
}

} // namespace canopy::cli
