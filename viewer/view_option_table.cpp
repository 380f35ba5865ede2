#include "view_option_table.h"

namespace canopy::viewer {
namespace {

cli::OptionSections makeSections() {
    using namespace cli;
    OptionSections s;
    s.push_back({"view options",
                 {intOption("frames", "N", "quit after N frames (scripts, tests)", 1, double(1 << 30), std::nullopt),
                  textOption("screenshot", "OUT.png",
                             "the window as shown (overlay included when on) at the last of --frames N, else at the first frame"),
                  onOffOption("overlay", "the overlay at start (F1 or Tab toggles it)", true),
                  onOffOption("counters", "the traversal counters compiled in (warp occupancy, nodes and leaves per ray; they cost time)",
                              false),
                  onOffOption("play", "the animation runs from --time, or waits there", true),
                  onOffOption("vsync", "FIFO, or mailbox/immediate where the surface has them", true),
                  choiceOption("present-device",
                               "the window on the engine's VkDevice, or on one of its own fed the frame through the host "
                               "(auto: separate on CPU devices)",
                               {"same", "separate", "auto"}, "auto"),
                  choiceOption("render-scale", "render at a fraction of the window (scaled up by the blit)",
                               {"1", "0.5", "0.25"}, "1"),
                  textOption("record", "DIR/", "record from the first frame (as the record toggle)"),
                  realOption("fps", "F", "the recording's frames per second of animation time", 1.0, 1000.0, 30.0),
                  onOffOption("accumulate", "while the view is still, each frame adds its samples to the image's mean", true),
                  onOffOption("panels", "the full panels at start (Tab toggles them; off: the stats strip alone)", false),
                  choiceOption("camera-mode", "the mouse camera at start (M toggles it)", {"orbit", "fly"}, "orbit")}});
    s.push_back({"view test hooks",
                 {textOption("resize-at", "K:WxH", "resize the window before frame K"),
                  textOption("fly-at", "K:RIGHT,UP,FORWARD,YAW,PITCH",
                             "before frame K move the camera by that many scene units and turn it by that many degrees"),
                  textOption("drag-at", "K:BUTTON,X,Y,DX,DY",
                             "before frame K drag from window pixel X,Y by DX,DY (BUTTON left, middle, shift-left or right)"),
                  textOption("wheel-at", "K:X,Y,STEPS", "before frame K turn the wheel by STEPS over window pixel X,Y"),
                  textOption("double-click-at", "K:X,Y", "before frame K double-click window pixel X,Y"),
                  textOption("drop-at", "K:PATH", "before frame K drop the file PATH on the window (GLFW's drop callback's code)"),
                  intOption("lose-device-at", "K", "before frame K a Vulkan call returns VK_ERROR_DEVICE_LOST", 0,
                            double(1 << 30), std::nullopt)}});
    for (const OptionSection& f : frameSections()) s.push_back(f);
    return s;
}

} // namespace

const cli::OptionSections& viewOptionSections() {
    static const cli::OptionSections sections = makeSections();
    return sections;
}

} // namespace canopy::viewer
