// `canopy view [SCENE] [options]`: the frame options of every rendering command plus the
// viewer's own (window, overlay, scripted frames for tests).
#pragma once
#include <optional>
#include <string>
#include <glm/glm.hpp>
#include "frame_options.h"

namespace canopy::viewer {

struct ViewOptions {
    std::string scene;                     ///< a file or soup:N
    cli::FrameOptions frame;               ///< --width/--height: the window's size
    uint32_t frames = 0;                   ///< --frames N: quit after N frames (0: when closed)
    std::optional<std::string> screenshot; ///< --screenshot OUT.png: the window at the last frame
    bool overlay = true;                   ///< --overlay on|off: the stats strip (and panels)
    bool panels = false;                   ///< --panels on|off: the full panels at start
    bool fly = false;                      ///< --camera-mode orbit|fly
    bool play = true;                      ///< --play on|off: the animation runs from --time
    bool vsync = true;                     ///< --vsync on|off
    /// --present-device same|separate|auto: the window on the engine's own VkDevice, or on a device
    /// of its own fed the frame through the host (auto: separate on CPU devices; see viewer_app.cpp).
    std::string presentDevice = "auto";
    float renderScale = 1.0f;              ///< --render-scale 1|0.5|0.25
    std::optional<std::string> record;     ///< --record DIR/: record from the first frame
    float recordFps = 30.0f;               ///< --fps F
    /// --accumulate on|off: while nothing changes, each frame adds its samples to the image's
    /// running mean (FrameSession::accumulate); any change starts it again.
    bool accumulate = true;
    /// --resize-at K:WxH (tests): the window is resized before frame K.
    struct Resize {
        uint32_t frame = 0, width = 0, height = 0;
    };
    std::optional<Resize> resizeAt;
    /// --fly-at K:RIGHT,UP,FORWARD,YAW,PITCH (tests): before frame K the camera moves by that many
    /// scene units and turns by that many degrees, as the keys and the mouse would.
    struct Fly {
        uint32_t frame = 0;
        glm::vec3 move{0.0f};
        float yawDegrees = 0.0f, pitchDegrees = 0.0f;
    };
    std::optional<Fly> flyAt;
    /// Scripted mouse input (tests), given to the camera exactly as the mouse's would be, in
    /// window pixels. --drag-at K:BUTTON,X,Y,DX,DY: in frame K a drag of (DX, DY) starting at
    /// (X, Y) with BUTTON left, middle, shift-left or right. --wheel-at K:X,Y,STEPS: wheel steps
    /// with the cursor at (X, Y). --double-click-at K:X,Y.
    struct Pointer {
        uint32_t frame = 0;
        std::string button;
        glm::vec2 at{0.0f}, move{0.0f};
        float steps = 0.0f;
    };
    std::optional<Pointer> dragAt, wheelAt, doubleClickAt;
    /// --drop-at K:PATH (tests): before frame K, PATH is dropped on the window (through the code of
    /// GLFW's drop callback).
    struct Drop {
        uint32_t frame = 0;
        std::string path;
    };
    std::optional<Drop> dropAt;
    /// --lose-device-at K (tests): before frame K a Vulkan call "returns" VK_ERROR_DEVICE_LOST, to
    /// check the one-line message and the clean teardown that follow a real loss.
    std::optional<uint32_t> loseDeviceAt;
};

/// Throws canopy::Error naming the option. `defaultScene` stands in when SCENE is absent.
ViewOptions parseViewOptions(int argc, char** argv, const std::string& defaultScene);

} // namespace canopy::viewer
