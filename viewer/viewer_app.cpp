#include "viewer_app.h"
#include <cctype>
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
#include "engine/scene/generated_scene.h"
#include "fly_camera.h"
#include "engine/frame/session.h"
#include "frame_sink.h"
#include "overlay.h"
#include "overlay_panel.h"
#include "presenter.h"
#include "render_args.h"
#include "window.h"

namespace canopy::viewer {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

std::string sceneStem(const std::string& scene) {
    std::string stem = fs::path(scene).stem().string();
    for (char& c : stem)
        if (!std::isalnum((unsigned char)c) && c != '_' && c != '-') c = '_';
    return stem.empty() ? "scene" : stem;
}

std::string wallClockStamp() {
    std::time_t now = std::time(nullptr);
    char buf[32];
    std::strftime(buf, sizeof buf, "%Y%m%d-%H%M%S", std::localtime(&now));
    return buf;
}

/// NAME_t1.250_20250101-120000.png, or with -2, -3 ... where that exists.
std::string screenshotName(const std::string& scene, double time) {
    char t[32];
    std::snprintf(t, sizeof t, "_t%.3f_", time);
    std::string base = sceneStem(scene) + t + wallClockStamp();
    std::string name = base + ".png";
    for (int k = 2; fs::exists(name); ++k) name = base + "-" + std::to_string(k) + ".png";
    return name;
}

std::vector<std::string> animationNames(const Scene& scene) {
    std::vector<std::string> names;
    for (size_t i = 0; i < scene.animation.animations.size(); ++i) {
        const std::string& n = scene.animation.animations[i].name;
        names.push_back(std::to_string(i) + (n.empty() ? "" : ": " + n));
    }
    return names;
}

std::vector<int> perspectiveCameras(const Scene& scene) {
    std::vector<int> v;
    for (size_t i = 0; i < scene.cameras.size(); ++i)
        if (!scene.cameras[i].orthographic) v.push_back(int(i));
    return v;
}

} // namespace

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
    void flyCamera(const WindowEvents& events, float dt);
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
    bool looking_ = false;
    double lastCursorX_ = 0.0, lastCursorY_ = 0.0;
    uint32_t frame_ = 0;          ///< frames presented
    PanelRect panel_;
    bool panelDrawn_ = false;

    cli::FrameSink sink_;
    bool sinkOpen_ = false;
    std::ofstream cameraPath_;
};

Viewer::Viewer(const ViewOptions& options) : options_(options) {
    scene_ = loadAnyScene(options.scene);
    cli::applyEnvironment(options.frame, scene_);
    for (auto& w : scene_.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
    pose_ = cli::resolveCamera(options.frame, scene_);
    cameras_ = perspectiveCameras(scene_);
    if (options.frame.camera)
        for (size_t i = 0; i < cameras_.size(); ++i)
            if (cameras_[i] == *options.frame.camera) cameraSlot_ = int(i);
    if (!options.frame.camera && !options.frame.eye && !options.frame.target && !options.frame.up && !cameras_.empty())
        cameraSlot_ = 0; // resolveCamera took the first perspective camera
    fly_ = flyFromPose(pose_, defaultFlySpeed(scene_));
    controls_.settings = options.frame.settings;
    controls_.overlay = options.overlay;
    controls_.playing = options.play;
    controls_.renderScale = options.renderScale;
    controls_.cameraSpeed = fly_.speed;
    controls_.recordFps = options.recordFps;
    controls_.recording = options.record.has_value();
    controls_.accumulate = options.accumulate;
    lastGood_ = controls_.settings;
    readout_.scene = options.scene;
    readout_.triangles = scene_.triangles.size();
    readout_.animated = scene_.animated;
    readout_.animations = animationNames(scene_);
    controls_.time = options.frame.time;
    readout_.sceneCameras = uint32_t(scene_.cameras.size());
    createWindow(window_, options.frame.width, options.frame.height, "canopy: " + fs::path(options.scene).filename().string());
    try {
        startGpu();
    } catch (...) {
        release(); // what was made so far, in reverse
        throw;
    }
}

ContextOptions Viewer::windowContext() {
    ContextOptions context;
    context.device = options_.frame.device;
    context.validation = options_.frame.validate;
    context.instanceExtensions = windowInstanceExtensions();
    context.deviceExtensions = {VK_KHR_SWAPCHAIN_EXTENSION_NAME};
    // The surface is made from the instance before a queue family is chosen: the family must
    // present to it and draw the overlay (graphics) as well as run the frame (compute).
    context.queueFamilyFilter = [this](VkInstance instance, VkPhysicalDevice physical, uint32_t family) {
        if (!surface_) {
            surface_ = createWindowSurface(instance, window_);
            surfaceInstance_ = instance;
        }
        uint32_t n = 0;
        vkGetPhysicalDeviceQueueFamilyProperties(physical, &n, nullptr);
        std::vector<VkQueueFamilyProperties> families(n);
        vkGetPhysicalDeviceQueueFamilyProperties(physical, &n, families.data());
        if (family >= n || !(families[family].queueFlags & VK_QUEUE_GRAPHICS_BIT)) return false;
        VkBool32 present = VK_FALSE;
        vkGetPhysicalDeviceSurfaceSupportKHR(physical, family, surface_, &present);
        return present == VK_TRUE;
    };
    return context;
}

// One device or two. On a GPU the engine renders on the window's device and its frame is copied
// into the swapchain on the device. On lavapipe the window gets a VkDevice of its own, fed the
// frame through the host (a memcpy there): llvmpipe writes a timestamp query when its rasterizer
// next runs once a device has bound a framebuffer, so after the overlay's first render pass every
// pass of the engine would read about 0 ms (Mesa's lp_setup_end_query). The engine's device stays
// headless, exactly as `canopy render` makes it.
void Viewer::startGpu() {
    separate_ = options_.presentDevice == "separate";
    if (options_.presentDevice == "auto") {
        display_ = createContext(windowContext());
        separate_ = display_.isCpu;
        if (!separate_) {
            vkDestroySurfaceKHR(surfaceInstance_, surface_, nullptr);
            surface_ = VK_NULL_HANDLE;
            destroyContext(display_);
        }
    }
    uint32_t width = 0, height = 0;
    framebufferSize(window_, width, height);
    cli::FrameOptions frame = options_.frame;
    frame.width = std::max(1u, uint32_t(float(width) * controls_.renderScale));
    frame.height = std::max(1u, uint32_t(float(height) * controls_.renderScale));
    frame.rayTracing = true; // where the device has it: the overlay may switch to --traversal driver
    if (separate_) {
        if (!display_.device) display_ = createContext(windowContext());
        session_ = std::make_unique<FrameSession>(cli::sessionOptions(frame, scene_), scene_);
    } else {
        session_ = std::make_unique<FrameSession>(cli::sessionOptions(frame, scene_, windowContext()), scene_);
    }
    readout_.device = session_->ctx.deviceName;
    readout_.rayTracing = session_->ctx.rayTracing;
    controls_.animation = std::max(session_->animationIndex, 0);
    presenter_ = createPresenter(presentContext(), surface_, {width, height}, options_.vsync);
    overlay_ = createOverlay(presentContext(), window_, presenter_.renderPass, presenter_.swapchain);
}

void Viewer::release() {
    try {
        stopRecording();
    } catch (const std::exception& e) {
        std::fprintf(stderr, "canopy view: %s\n", e.what());
    }
    if (display_.device || session_) {
        const VulkanContext& ctx = presentContext();
        destroyOverlay(ctx, overlay_);
        destroyPresenter(ctx, presenter_);
    }
    if (surface_) vkDestroySurfaceKHR(surfaceInstance_, surface_, nullptr);
    surface_ = VK_NULL_HANDLE;
    destroyContext(display_);
    session_.reset();
    destroyWindow(window_);
}

void Viewer::setPose(const CameraPose& pose, int cameraSlot) {
    pose_ = pose;
    cameraSlot_ = cameraSlot;
    float speed = fly_.speed;
    fly_ = flyFromPose(pose_, speed);
}

std::string Viewer::renderCommand(const std::string& out) const {
    // The image shown holds the samples accumulated so far: one frame of that many samples per
    // pixel is the same image (the same samples summed in the same order).
    FrameSettings settings = controls_.settings;
    settings.spp = std::max(session_->targets.samplesInSum, 1u);
    std::string tunables = cli::tunableArguments(settings, options_.frame);
    char time[64] = "";
    if (session_->animated) std::snprintf(time, sizeof time, " --time %.17g", controls_.time);
    if (session_->animated && session_->animationIndex > 0)
        std::snprintf(time + std::strlen(time), sizeof time - std::strlen(time), " --animation %d", session_->animationIndex);
    return "canopy render " + options_.scene + " -o " + out + " --width " + std::to_string(session_->targets.width) +
           " --height " + std::to_string(session_->targets.height) + " " + cli::cameraArguments(pose_) +
           (tunables.empty() ? "" : " " + tunables) + time +
           (options_.frame.environment == "sky" ? "" : " --environment " + options_.frame.environment);
}

void Viewer::copyCamera() {
    std::string args = cli::cameraArguments(pose_);
    glfwSetClipboardString(window_.handle, args.c_str());
    std::printf("camera: %s\n", args.c_str());
    std::fflush(stdout);
    readout_.message = "camera copied to the clipboard";
}

void Viewer::handleKeys(const WindowEvents& events) {
    bool typing = ImGui::GetIO().WantCaptureKeyboard;
    for (int key : events.keysPressed) {
        if (key == GLFW_KEY_F1 || (key == GLFW_KEY_TAB && !typing)) controls_.overlay = !controls_.overlay;
        if (key == GLFW_KEY_F12) controls_.screenshot = true;
        if (typing) continue;
        if (key == GLFW_KEY_ESCAPE) glfwSetWindowShouldClose(window_.handle, GLFW_TRUE);
        if (key == GLFW_KEY_F) controls_.frameScene = true;
        if (key == GLFW_KEY_C) controls_.nextCamera = true;
        if (key == GLFW_KEY_P) controls_.copyCamera = true;
        if (key == GLFW_KEY_SPACE) controls_.playing = !controls_.playing;
    }
}

void Viewer::flyCamera(const WindowEvents& events, float dt) {
    const ImGuiIO& io = ImGui::GetIO();
    GLFWwindow* w = window_.handle;
    FlyInput in;
    if (!io.WantCaptureKeyboard) {
        auto down = [&](int key) { return glfwGetKey(w, key) == GLFW_PRESS; };
        in.forward = down(GLFW_KEY_W);
        in.back = down(GLFW_KEY_S);
        in.left = down(GLFW_KEY_A);
        in.right = down(GLFW_KEY_D);
        in.down = down(GLFW_KEY_Q);
        in.up = down(GLFW_KEY_E);
        in.run = down(GLFW_KEY_LEFT_SHIFT) || down(GLFW_KEY_RIGHT_SHIFT);
    }
    double x = 0.0, y = 0.0;
    glfwGetCursorPos(w, &x, &y);
    bool right = glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS;
    if (right && (looking_ || !io.WantCaptureMouse)) {
        if (looking_) in.look = glm::vec2(float(x - lastCursorX_), float(y - lastCursorY_));
        looking_ = true;
    } else {
        looking_ = false;
    }
    lastCursorX_ = x;
    lastCursorY_ = y;
    if (!io.WantCaptureMouse) in.wheel = events.scroll;
    fly_.speed = controls_.cameraSpeed;
    if (updateFly(fly_, in, dt)) {
        pose_ = poseOf(fly_);
        cameraSlot_ = -1;
    }
    controls_.cameraSpeed = fly_.speed;
}

void Viewer::applyTestHooks() {
    if (options_.resizeAt && options_.resizeAt->frame == frame_) {
        const auto& r = *options_.resizeAt;
        glfwSetWindowSize(window_.handle, int(r.width), int(r.height));
        // The window system answers asynchronously; wait (briefly) until the framebuffer has the size.
        auto start = Clock::now();
        uint32_t w = 0, h = 0;
        do {
            glfwWaitEventsTimeout(0.05);
            framebufferSize(window_, w, h);
        } while ((w != r.width || h != r.height) && Clock::now() - start < std::chrono::seconds(5));
    }
    if (options_.loseDeviceAt && *options_.loseDeviceAt == frame_) vkCheck(VK_ERROR_DEVICE_LOST, "vkQueueSubmit (--lose-device-at)");
    if (options_.flyAt && options_.flyAt->frame == frame_) {
        const auto& f = *options_.flyAt;
        moveFly(fly_, f.move, glm::radians(f.yawDegrees), glm::radians(f.pitchDegrees));
        pose_ = poseOf(fly_);
        cameraSlot_ = -1;
    }
}

// The frame at the controls' settings, submitted with frames in flight (--frames-in-flight): the
// host poses and records the next frame while the GPU runs this one, and the window shows each
// frame in queue order behind it. The stats are those of the newest frame collected. A tunable the
// device refuses (a treelet depth beyond its shared memory, say) is reported in the overlay and
// the last settings that rendered come back; an error with those is the viewer's end.
FrameStats Viewer::renderFrameNow() {
    gpu::CameraGpu camera = cameraToGpu(pose_, session_->targets.width, session_->targets.height);
    session_->time = controls_.time; // a static scene is the same at every time
    session_->accumulate = controls_.accumulate;
    try {
        session_->submit(camera, controls_.settings);
        lastGood_ = controls_.settings;
    } catch (const Error& e) {
        if (sameSettings(controls_.settings, lastGood_)) throw;
        readout_.message = std::string("not applied: ") + e.what();
        std::fprintf(stderr, "canopy view: %s (settings restored)\n", e.what());
        controls_.settings = lastGood_;
        session_->drain();
        session_->finished(); // of the refused settings
        session_->submit(camera, controls_.settings);
    }
    for (FrameStats& f : session_->finished()) lastStats_ = std::move(f);
    return lastStats_;
}

void Viewer::stopRecording() {
    if (!sinkOpen_) return;
    sinkOpen_ = false;
    cameraPath_.close();
    std::printf("recorded %u frames to %s\n", sink_.written, sink_.path.c_str());
    readout_.message = "recorded " + std::to_string(sink_.written) + " frames to " + sink_.path;
    cli::closeFrameSink(sink_);
}

void Viewer::updateRecording(const Image8& frame) {
    if (!controls_.recording) {
        stopRecording();
        return;
    }
    if (!sinkOpen_) {
        std::string dir = options_.record && frame_ == 0 ? *options_.record : sceneStem(options_.scene) + "_rec_" + wallClockStamp() + "/";
        sink_ = cli::openFrameSink(dir, session_->targets.width, session_->targets.height, controls_.recordFps);
        sinkOpen_ = true;
        cameraPath_.open(sink_.path + "camera_path.txt");
        if (!cameraPath_) throw Error(sink_.path + "camera_path.txt: cannot write");
        readout_.recordPath = sink_.path;
    }
    std::string name = cli::frameFileName(sink_.written);
    cli::writeFrame(sink_, frame);
    // One line per frame: the arguments that render it again.
    cameraPath_ << renderCommand(sink_.path + name) << "\n";
    readout_.recordedFrames = sink_.written;
}

bool Viewer::ensureSwapchain() {
    uint32_t w = 0, h = 0;
    framebufferSize(window_, w, h);
    if (w == 0 || h == 0) return false; // minimised: no swapchain of size 0
    // The surface's extent may differ from the framebuffer's (it decides): compare what was asked.
    if (!presenter_.swapchain.handle || presenter_.outOfDate || presenter_.framebuffer.width != w ||
        presenter_.framebuffer.height != h) {
        recreateSwapchain(presentContext(), presenter_, {w, h});
        overlaySwapchainChanged(presenter_.swapchain);
    }
    return presenter_.swapchain.handle != VK_NULL_HANDLE;
}

int Viewer::run() {
    const VulkanContext& ctx = session_->ctx;
    auto last = Clock::now();
    bool screenshotTaken = false;
    for (;;) {
        glfwPollEvents();
        if (windowShouldClose(window_)) break;
        applyTestHooks();
        if (!ensureSwapchain()) {
            glfwWaitEvents(); // minimised: sleep until something happens
            last = Clock::now();
            continue;
        }
        auto now = Clock::now();
        float dt = std::chrono::duration<float>(now - last).count();
        double wallMs = std::chrono::duration<double, std::milli>(now - last).count();
        last = now;
        WindowEvents events = takeEvents(window_);

        // Overlay first: it decides where the mouse and keys go, and edits the controls.
        beginOverlayFrame();
        handleKeys(events);
        flyCamera(events, dt);
        readout_.cameraArgs = cli::cameraArguments(pose_);
        readout_.camera = cameraSlot_ >= 0 ? cameras_[size_t(cameraSlot_)] : -1;
        panelDrawn_ = controls_.overlay;
        if (controls_.overlay) panel_ = drawOverlayPanel(controls_, readout_, history_);
        endOverlayFrame();

        if (controls_.frameScene) setPose(defaultFraming(scene_), -1);
        if (controls_.nextCamera) {
            if (cameras_.empty()) readout_.message = "the scene has no perspective camera";
            else {
                int slot = (cameraSlot_ + 1) % int(cameras_.size());
                setPose(poseFromSceneCamera(scene_.cameras[size_t(cameras_[size_t(slot)])]), slot);
            }
        }
        controls_.frameScene = controls_.nextCamera = false;

        if (session_->animated && controls_.animation != session_->animationIndex &&
            size_t(controls_.animation) < scene_.animation.animations.size()) {
            session_->animationIndex = controls_.animation;
            controls_.time = 0.0;
        }
        readout_.duration = session_->animated && session_->animationIndex >= 0
                                ? scene_.animation.animations[size_t(session_->animationIndex)].duration
                                : 0.0;
        // Animation time: real time while playing, exact steps of 1/fps while recording.
        if (controls_.playing && frame_ > 0) {
            double step = controls_.recording ? 1.0 / controls_.recordFps : double(dt);
            controls_.time += step * controls_.speed;
            if (readout_.duration > 0.0 && controls_.time > readout_.duration)
                controls_.time = std::fmod(controls_.time, readout_.duration);
        }

        uint32_t w = presenter_.swapchain.extent.width, h = presenter_.swapchain.extent.height;
        session_->resize(std::max(1u, uint32_t(float(w) * controls_.renderScale)),
                         std::max(1u, uint32_t(float(h) * controls_.renderScale)));
        FrameStats stats = renderFrameNow();
        readout_.stats = stats;
        readout_.width = session_->targets.width;
        readout_.height = session_->targets.height;
        history_.push(stats, wallMs);
        if (controls_.settings.traversal == Traversal::Driver) {
            readout_.driverBytes = session_->tracer() ? session_->tracer()->driverBytes() : 0;
        } else if (!readout_.bvhKnown || session_->tracer() != bvhFrom_ || (session_->animated && frame_ % 30 == 0)) {
            session_->drain(); // the tree of the frame just submitted (the LBVH, or the SAH tree of --bvh)
            readout_.bvh = session_->tracer()->treeStats();
            readout_.bvhKnown = true;
            bvhFrom_ = session_->tracer();
        }
        // Screenshots of the window need readable swapchain images; without them, of the frame.
        bool readable = presenter_.swapchain.readable;
        if (!readable) controls_.screenshotOverlay = false;
        bool lastFrame = options_.frames && frame_ + 1 >= options_.frames;
        bool scriptedShot = options_.screenshot && !screenshotTaken && (lastFrame || !options_.frames);
        bool frameShot = controls_.screenshot && !controls_.screenshotOverlay;
        bool windowShot = controls_.screenshot && controls_.screenshotOverlay;
        controls_.screenshot = false;

        // The frame on the host: the window's own device needs it, screenshots and recording too.
        Image8 frameImage;
        if (separate_ || controls_.recording || frameShot || (scriptedShot && !readable)) {
            session_->drain(); // this frame's image, exactly
            frameImage = readFrameImage(ctx, session_->targets);
        }
        updateRecording(frameImage);
        if (frameShot) {
            std::string name = screenshotName(options_.scene, controls_.time);
            writePng(name, frameImage);
            std::printf("screenshot: %s (the same image: %s)\n", name.c_str(), renderCommand(name).c_str());
            readout_.message = "wrote " + name;
        }

        Image8 shot;
        bool capture = windowShot || (scriptedShot && readable);
        FrameSource source;
        source.size = {session_->targets.width, session_->targets.height};
        if (separate_) source.image = &frameImage;
        else source.buffer = &session_->targets.image;
        PresentResult result = presentFrame(presentContext(), presenter_, source, recordOverlay, capture ? &shot : nullptr);
        if (result == PresentResult::Skipped) continue; // out of date: made again next iteration
        if (windowShot) {
            std::string name = screenshotName(options_.scene, controls_.time);
            writePng(name, shot);
            std::printf("screenshot: %s (window, overlay included)\n", name.c_str());
            readout_.message = "wrote " + name;
        }
        if (scriptedShot) {
            writePng(*options_.screenshot, readable ? shot : frameImage);
            screenshotTaken = true;
        }
        if (controls_.copyCamera) copyCamera();
        controls_.copyCamera = false;
        std::fflush(stdout);
        ++frame_;
        if (options_.frames && frame_ >= options_.frames) break;
    }
    session_->drain();
    for (FrameStats& f : session_->finished()) readout_.stats = std::move(f);
    vkDeviceWaitIdle(presentContext().device);
    stopRecording();
    std::printf("camera: %s\n", cli::cameraArguments(pose_).c_str());
    if (panelDrawn_) std::printf("overlay: %d %d %d %d\n", panel_.x, panel_.y, panel_.width, panel_.height);
    else std::printf("overlay: hidden\n");
    std::printf("frames: %u, last %ux%u\n", frame_, session_->targets.width, session_->targets.height);
    std::printf("samples: %u per pixel in the last frame\n", session_->targets.samplesInSum);
    std::printf("gpu: %.3f ms, the last frame's passes\n", readout_.stats.gpuMs);
    std::printf("swapchain: %u made, %u out of date or suboptimal\n", presenter_.swapchainsMade, presenter_.outOfDateCount);
    if (uint32_t n = validationMessageCount()) throw Error(std::to_string(n) + " Vulkan validation messages (above)");
    return 0;
}

int runViewer(const ViewOptions& options) {
    Viewer viewer(options);
    return viewer.run();
}

} // namespace canopy::viewer
