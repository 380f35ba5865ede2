#include "output_paths.h"
#include <algorithm>
#include <filesystem>
#include <unistd.h>
#include "args.h"

namespace canopy::cli {
namespace fs = std::filesystem;

ImageFormat imageFormatFor(const std::string& path, const std::string& option) {
    std::string ext = fs::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    if (ext == ".png") return ImageFormat::Png;
    if (ext == ".hdr") return ImageFormat::Hdr;
    if (ext == ".pfm") return ImageFormat::Pfm;
    const std::string what = option + " " + path + ": ";
    if (ext == ".exr")
        throw UsageError(what + "Canopy cannot write OpenEXR (no OpenEXR dependency); the linear image is .hdr or .pfm");
    if (ext.empty()) throw UsageError(what + "no extension: .png (the displayed image), .hdr or .pfm (linear)");
    throw UsageError(what + "Canopy cannot write " + ext + " images; it writes .png (the displayed image), .hdr or .pfm (linear)");
}

void checkWritable(const std::string& path, const std::string& option) {
    const std::string what = option + " " + path + ": ";
    if (path.empty()) throw UsageError("option " + option + ": empty path");
    std::error_code ec;
    fs::path p(path);
    fs::path folder = p.parent_path().empty() ? fs::path(".") : p.parent_path();
    if (!fs::is_directory(folder, ec)) throw Error(what + "no folder " + folder.string());
    if (fs::is_directory(p, ec)) throw Error(what + "is a folder");
    if (fs::exists(p, ec)) {
        if (access(path.c_str(), W_OK) != 0) throw Error(what + "cannot be written (no permission)");
    } else if (access(folder.c_str(), W_OK | X_OK) != 0) {
        throw Error(what + "cannot write in the folder " + folder.string() + " (no permission)");
    }
}

} // namespace canopy::cli
