// Where recorded frames go: a folder of PNGs (frame_00000.png, ...) or a video written by ffmpeg
// from raw RGBA frames on a pipe. Shared by `canopy record` and the viewer's record toggle.
#pragma once
#include <cstdint>
#include <cstdio>
#include <string>
#include "engine/image/image.h"

namespace canopy::cli {

struct FrameSink {
    std::string path;        ///< the folder (with its '/') or the video file
    bool video = false;
    FILE* pipe = nullptr;    ///< ffmpeg's stdin
    uint32_t width = 0, height = 0; ///< the video's frame size (every frame must have it)
    uint32_t written = 0;
};

/// A path ending in '/', an existing folder or a name without extension is a PNG folder; .mp4,
/// .mkv, .webm, .mov, .avi and .gif are videos.
bool isVideoPath(const std::string& out);
/// frame_00000.png for k = 0.
std::string frameFileName(uint32_t k);
/// ffmpeg's path: $CANOPY_FFMPEG, else `ffmpeg` on PATH; empty when there is none.
std::string findFfmpeg();

/// Makes the folder, or starts ffmpeg for frames of width x height at fps. Throws canopy::Error
/// naming `out` (a folder that cannot be made; ffmpeg missing; an unknown extension).
FrameSink openFrameSink(const std::string& out, uint32_t width, uint32_t height, double fps);
/// Writes frame `sink.written` (throws when ffmpeg stopped reading or a PNG cannot be written).
void writeFrame(FrameSink& sink, const Image8& image);
/// Waits for ffmpeg; throws when it failed. Safe on a closed sink.
void closeFrameSink(FrameSink& sink);
/// Closes without checking (on an error path).
void abandonFrameSink(FrameSink& sink);

} // namespace canopy::cli
