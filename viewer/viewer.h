// The Viewer behind runViewer (viewer_app.h): its state and its members, spread over
// viewer_app.cpp (the GPU, the loop, the test hooks, recording), viewer_camera_input.cpp (keys,
// the fly camera, the mouse) and viewer_open_files.cpp (opening scenes and environment maps).
#pragma once
#include "viewer_app.h"
#include <algorithm>
#include <cctype>
#include <optional>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <memory>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>
#include "engine/frame/bvh_builder.h"
#include "engine/frame/camera_fit.h"
#include "engine/scene/generated_scene.h"
#include "fly_camera.h"
#include "orbit_camera.h"
#include "recent_files.h"
#include "view_layout.h"
#include "engine/frame/session.h"
#include "frame_sink.h"
#include "overlay.h"
#include "overlay_panel.h"
#include "presenter.h"
#include "render_args.h"
#include "window.h"

namespace canopy::viewer {

using Clock = std::chrono::steady_clock;

/// What a drag does: orbit about the pivot, pan in the view plane, or look around (turn in place).
enum class Drag { None, Orbit, Pan, Look };

/// The mouse's input for one frame, in framebuffer pixels, from GLFW or from a test hook.
struct PointerInput {
    glm::vec2 cursor{0.0f};
    Drag drag = Drag::None;
    glm::vec2 motion{0.0f}; ///< cursor motion during the drag
    float wheel = 0.0f;     ///< over the render area
    bool doubleClick = false;
};

inline std::string vec3Text(glm::vec3 v) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "%.9g,%.9g,%.9g", v.x, v.y, v.z);
    return buf;
}

class Viewer {
public:
    explicit Viewer(const ViewOptions& options);
    ~Viewer() { release(); }
    Viewer(const Viewer&) = delete;
    Viewer& operator=(const Viewer&) = delete;
    int run();

private:
    void startGpu();
    ContextOptions windowContext();
    void release();
    const VulkanContext& presentContext() const { return separate_ ? display_ : session_->ctx; }
    void handleKeys(const WindowEvents& events);
    void flyCamera(float dt);
    PointerInput pointerFromMouse(const WindowEvents& events);
    std::optional<PointerInput> pointerFromHooks() const;
    void applyPointer(const PointerInput& in);
    std::optional<glm::vec3> pickPoint(glm::vec2 cursor);
    void adoptScene(const cli::FrameOptions& frame);
    void openFile(const std::string& path);
    void openEnvironment(const std::string& path);
    void replaceScene(Scene next, const std::string& path);
    void fail(const std::string& message);
    void note(const std::string& message);
    void fitScene();
    void setPose(const CameraPose& pose, int camera);
    void applyTestHooks();
    FrameStats renderFrameNow();
    void afterRender();
    void updateRecording(const Image8& frame);
    void stopRecording();
    void copyCamera();
    std::string renderCommand(const std::string& out) const;
    bool ensureSwapchain();

    ViewOptions options_;
    Scene scene_;
    Window window_;
    std::unique_ptr<FrameSession> session_;
    bool separate_ = false;       ///< the window has a device of its own (display_)
    VulkanContext display_;
    VkSurfaceKHR surface_ = VK_NULL_HANDLE;
    VkInstance surfaceInstance_ = VK_NULL_HANDLE;
    Presenter presenter_;
    Overlay overlay_;

    ViewControls controls_;
    ViewReadout readout_;
    const Tracer* bvhFrom_ = nullptr; ///< the tracer whose tree readout_.bvh describes
    StatsHistory history_;
    FrameSettings lastGood_;
    FrameStats lastStats_;  ///< the newest collected frame's (frames in flight: one or two frames late)
    CameraPose pose_;
    FlyCamera fly_;
    std::vector<int> cameras_;
    int cameraSlot_ = -1;         ///< index into cameras_ of the glTF camera shown, -1: free pose
    glm::vec3 pivot_{0.0f};       ///< what orbit turns about: the scene centre, or the point double-clicked
    Drag drag_ = Drag::None;      ///< the drag in progress (begun over the render area)
    bool pressedElsewhere_ = false; ///< the buttons held were pressed over the overlay
    glm::vec2 lastCursor_{0.0f};
    ViewLayout layout_;
    std::string scenePath_;       ///< the scene shown (the command line's, then what was opened)
    cli::FrameOptions sceneFrame_; ///< the frame options of the scene shown (camera options: the first scene's only)
    RecentFiles recent_;
    uint32_t frame_ = 0;          ///< frames presented

    cli::FrameSink sink_;
    bool sinkOpen_ = false;
    std::ofstream cameraPath_;
};

} // namespace canopy::viewer
