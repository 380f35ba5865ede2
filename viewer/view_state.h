// What the overlay shows and what it changes, as plain data: the panel (overlay_panel.h) draws
// from ViewReadout and StatsHistory and writes ViewControls; the viewer applies the controls
// from the next frame. No window, no Vulkan: testable as it is.
#pragma once
#include <cstdint>
#include <string>
#include <vector>
#include "engine/frame/frame.h"
#include "engine/reference/cpu_lbvh.h"

namespace canopy::viewer {

/// The mouse camera: orbit about a pivot (the default, as glTF viewers do) or fly (WASD, look).
enum class CameraMode { Orbit, Fly };

struct ViewControls {
    bool overlay = true;            ///< F1: the stats strip (and the panels when on)
    bool panels = false;            ///< Tab or the strip's button: the full panels, docked at the right
    CameraMode cameraMode = CameraMode::Orbit; ///< M or the camera combo
    FrameSettings settings;         ///< the tunables (settings.stats: the traversal counters)
    bool playing = true;            ///< animation (Space)
    float speed = 1.0f;             ///< animation time per second
    double time = 0.0;              ///< animation time, seconds
    int animation = 0;              ///< which of the scene's animations plays
    float cameraSpeed = 1.0f;       ///< scene units per second (the wheel)
    float renderScale = 1.0f;       ///< render size / window size
    bool screenshotOverlay = false; ///< screenshots of the window (overlay included) instead of the frame
    bool recording = false;         ///< record toggle
    float recordFps = 30.0f;        ///< recording steps the animation by 1 / recordFps per frame
    bool accumulate = true;         ///< a still view adds each frame's samples to the image's mean
    // One-shot requests from buttons and keys, taken by the viewer each frame.
    bool screenshot = false, copyCamera = false, frameScene = false, nextCamera = false;
    std::string open;               ///< a file to open (recent files, the path field), "" for none
};

struct ViewReadout {
    std::string scene, device, message;
    uint32_t width = 0, height = 0;   ///< render size
    uint32_t samplesShown = 0;        ///< samples per pixel of the image shown (accumulated while still)
    uint32_t windowWidth = 0, windowHeight = 0;
    uint64_t triangles = 0;
    bool animated = false;
    double duration = 0.0;            ///< the playing animation's, seconds (0: static)
    std::vector<std::string> animations; ///< the scene's, by index
    FrameStats stats;
    bool bvhKnown = false;
    reference::BvhStats bvh;
    bool rayTracing = false;          ///< the device offers --traversal driver
    uint64_t driverBytes = 0;         ///< the driver's acceleration structure (both levels), with --traversal driver
    std::string cameraArgs;
    int camera = -1;                  ///< the glTF camera shown, -1: a free pose
    uint32_t sceneCameras = 0;
    std::string recordPath;
    uint32_t recordedFrames = 0;
    bool messageIsError = false;      ///< `message` says what failed (drawn in the error colour)
    std::vector<std::string> recent;  ///< recent files, newest first
    std::string scenePath;            ///< the scene shown, as the recent files name it (absolute)
};

/// The last frames' times, oldest first, for the overlay's plots.
class StatsHistory {
public:
    static constexpr size_t kLength = 120;
    struct Series {
        std::string name;
        std::vector<float> ms;
        bool live = false; ///< ran in the last frame
    };
    /// One frame: its GPU passes and its wall time (the whole loop, ms).
    void push(const FrameStats& stats, double wallMs);
    const std::vector<float>& gpuMs() const { return gpu_; }
    const std::vector<float>& wallMs() const { return wall_; }
    const std::vector<Series>& passes() const { return passes_; }
    /// Mean wall time over the history (0 when empty).
    double meanWallMs() const;

private:
    std::vector<float> gpu_, wall_;
    std::vector<Series> passes_;
};

/// Equal in every field (the viewer keeps the last settings that rendered).
bool sameSettings(const FrameSettings& a, const FrameSettings& b);

} // namespace canopy::viewer
