// The viewer's recent files: the scenes opened last, newest first, at most kRecentCap, kept one
// path a line in $XDG_STATE_HOME/canopy/recent.txt (else ~/.local/state/canopy/recent.txt, the
// XDG base directory spec's default) so that the next run offers them too.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

namespace canopy::viewer {

inline constexpr size_t kRecentCap = 10;

/// The file the list lives in, from the environment ("" where neither XDG_STATE_HOME nor HOME is set).
std::string recentFilesPath();

class RecentFiles {
public:
    /// Reads `path` (a missing file is an empty list); "" keeps the list in memory only.
    explicit RecentFiles(std::string path = recentFilesPath());
    /// `file` (made absolute) goes to the front, an earlier entry of it goes, the list is capped and
    /// written back. Returns "" or one line saying why the list could not be written.
    std::string add(const std::string& file);
    const std::vector<std::string>& files() const { return files_; }
    const std::string& path() const { return path_; }

private:
    std::string path_;
    std::vector<std::string> files_;
};

} // namespace canopy::viewer
