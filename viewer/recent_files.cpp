#include "recent_files.h"
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace canopy::viewer {
namespace fs = std::filesystem;

std::string recentFilesPath() {
    const char* state = std::getenv("XDG_STATE_HOME");
    if (state && *state == '/') return (fs::path(state) / "canopy" / "recent.txt").string(); // the spec: absolute only
    const char* home = std::getenv("HOME");
    if (home && *home) return (fs::path(home) / ".local" / "state" / "canopy" / "recent.txt").string();
    return "";
}

RecentFiles::RecentFiles(std::string path) : path_(std::move(path)) {
    if (path_.empty()) return;
    std::ifstream in(path_);
    for (std::string line; std::getline(in, line) && files_.size() < kRecentCap;)
        if (!line.empty() && std::find(files_.begin(), files_.end(), line) == files_.end()) files_.push_back(line);
}

std::string RecentFiles::add(const std::string& file) {
    std::error_code ec;
    fs::path absolute = fs::absolute(file, ec);
    std::string name = ec ? file : absolute.lexically_normal().string();
    files_.erase(std::remove(files_.begin(), files_.end(), name), files_.end());
    files_.insert(files_.begin(), name);
    if (files_.size() > kRecentCap) files_.resize(kRecentCap);
    if (path_.empty()) return "";
    fs::create_directories(fs::path(path_).parent_path(), ec);
    std::ofstream out(path_, std::ios::trunc);
    for (const std::string& f : files_) out << f << "\n";
    out.close();
    if (!out) return path_ + ": cannot write the recent files list";
    return "";
}

} // namespace canopy::viewer
