// Output files, judged before any work: the image format an extension names (an extension Canopy
// cannot write is a usage error) and whether a path can be written (else an Error: exit 1).
#pragma once
#include <string>

namespace canopy::cli {

enum class ImageFormat {
    Png, ///< the displayed image: exposed, tone mapped, 8-bit sRGB
    Hdr, ///< the linear radiance, Radiance RGBE
    Pfm, ///< the linear radiance, 32-bit float
};

/// The format of `path` by its extension (case-insensitive). Throws UsageError naming `option`
/// and the path for any other extension (.jpg, .exr, none).
ImageFormat imageFormatFor(const std::string& path, const std::string& option);

/// Throws canopy::Error ("-o /x/y.png: no folder /x") unless `path` could be written now: its
/// folder exists and is writable, and the path is no folder and, where it exists, writable.
/// Creates nothing.
void checkWritable(const std::string& path, const std::string& option);

} // namespace canopy::cli
