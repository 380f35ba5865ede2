#include "viewer.h"

namespace canopy::viewer {
namespace fs = std::filesystem;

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

Viewer::Viewer(const ViewOptions& options) : options_(options), scenePath_(options.scene), sceneFrame_(options.frame) {
    if (fileKindOf(options.scene) != FileKind::Scene) throw Error(notAScene(options.scene));
    scene_ = loadAnyScene(options.scene);
    cli::applyEnvironment(options.frame, scene_);
    for (auto& w : scene_.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
    controls_.settings = options.frame.settings;
    controls_.overlay = options.overlay;
    controls_.panels = options.panels;
    controls_.cameraMode = options.fly ? CameraMode::Fly : CameraMode::Orbit;
    controls_.playing = options.play;
    controls_.renderScale = options.renderScale;
    controls_.recordFps = options.recordFps;
    controls_.recording = options.record.has_value();
    controls_.accumulate = options.accumulate;
    lastGood_ = controls_.settings;
    adoptScene(options.frame);
    createWindow(window_, options.frame.width, options.frame.height, "canopy: " + fs::path(options.scene).filename().string());
    try {
        startGpu();
    } catch (...) {
        release(); // what was made so far, in reverse
        throw;
    }
}

// What follows from the scene: its camera (the frame options', else its first glTF camera, else
// the whole scene), the pivot at the scene's centre, the readout, the recent files.
void Viewer::adoptScene(const cli::FrameOptions& frame) {
    pose_ = cli::resolveCamera(frame, scene_);
    cameras_ = perspectiveCameras(scene_);
    cameraSlot_ = -1;
    if (frame.camera)
        for (size_t i = 0; i < cameras_.size(); ++i)
            if (cameras_[i] == *frame.camera) cameraSlot_ = int(i);
    if (!frame.camera && !frame.cameraFit && !frame.eye && !frame.target && !frame.up && !cameras_.empty())
        cameraSlot_ = 0; // resolveCamera took the first perspective camera
    pivot_ = frame.cameraFit ? glm::vec3(pose_.target)
                             : glm::vec3(scene_.origin + glm::dvec3((scene_.boundsMin + scene_.boundsMax) * 0.5f)); // world units
    fly_ = flyFromPose(pose_, defaultFlySpeed(scene_));
    controls_.cameraSpeed = fly_.speed;
    controls_.time = frame.time;
    readout_.scene = scenePath_;
    readout_.triangles = scene_.triangles.size();
    readout_.animated = scene_.animated;
    readout_.animations = animationNames(scene_);
    readout_.sceneCameras = uint32_t(scene_.cameras.size());
    readout_.bvhKnown = false;
    bvhFrom_ = nullptr;
    if (fileKindOf(scenePath_) == FileKind::Scene && fs::exists(scenePath_)) {
        std::string problem = recent_.add(scenePath_);
        if (!problem.empty()) std::fprintf(stderr, "warning: %s\n", problem.c_str());
        readout_.scenePath = recent_.files().front();
    }
    readout_.recent = recent_.files();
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
    cli::FrameOptions frame = sceneFrame_;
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
    if (options_.dropAt && options_.dropAt->frame == frame_) {
        const char* paths[] = {options_.dropAt->path.c_str()};
        deliverDrop(window_, 1, paths); // as GLFW's drop callback does
    }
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
    // A glTF camera the user picked follows its animated node (the fly input detaches it).
    if (cameraSlot_ >= 0 && scene_.cameras[size_t(cameras_[size_t(cameraSlot_)])].animated) {
        pose_ = cli::sceneCameraAt(scene_, cameras_[size_t(cameraSlot_)], session_->animationIndex, controls_.time);
        fly_ = flyFromPose(pose_, fly_.speed);
    }
    gpu::CameraGpu camera = cameraToGpu(pose_, session_->targets.width, session_->targets.height, scene_.origin);
    session_->time = controls_.time; // a static scene is the same at every time
    session_->accumulate = controls_.accumulate;
    try {
        session_->submit(camera, controls_.settings);
        lastGood_ = controls_.settings;
    } catch (const Error& e) {
        if (sameSettings(controls_.settings, lastGood_)) throw;
        readout_.message = std::string("not applied: ") + e.what();
        readout_.messageIsError = true;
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
    note("recorded " + std::to_string(sink_.written) + " frames to " + sink_.path);
    cli::closeFrameSink(sink_);
}

void Viewer::updateRecording(const Image8& frame) {
    if (!controls_.recording) {
        stopRecording();
        return;
    }
    if (!sinkOpen_) {
        std::string dir = options_.record && frame_ == 0 ? *options_.record : sceneStem(scenePath_) + "_rec_" + wallClockStamp() + "/";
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
        // Files dropped on the window (the last one wins), or picked in the overlay last frame.
        if (!events.dropped.empty()) controls_.open = events.dropped.back();
        if (!controls_.open.empty()) {
            std::string path = std::move(controls_.open);
            controls_.open.clear();
            openFile(path);
        }

        // Overlay first: it decides where the mouse and keys go, and edits the controls.
        beginOverlayFrame();
        layout_ = layoutWindow(presenter_.swapchain.extent.width, presenter_.swapchain.extent.height, controls_.overlay,
                               controls_.panels, overlayStripHeight(), overlayPanelWidth());
        handleKeys(events);
        flyCamera(dt);
        PointerInput pointer = pointerFromMouse(events);
        if (std::optional<PointerInput> scripted = pointerFromHooks()) pointer = *scripted;
        applyPointer(pointer);
        readout_.cameraArgs = cli::cameraArguments(pose_);
        readout_.camera = cameraSlot_ >= 0 ? cameras_[size_t(cameraSlot_)] : -1;
        drawOverlay(controls_, readout_, history_, layout_);
        endOverlayFrame();

        if (controls_.frameScene) fitScene();
        if (controls_.nextCamera) {
            if (cameras_.empty()) note("the scene has no perspective camera");
            else {
                int slot = (cameraSlot_ + 1) % int(cameras_.size());
                setPose(poseFromSceneCamera(scene_.cameras[size_t(cameras_[size_t(slot)])]), slot);
            }
        }
        controls_.frameScene = controls_.nextCamera = false;

        if (session_->moving && controls_.animation != session_->animationIndex &&
            size_t(controls_.animation) < scene_.animation.animations.size()) {
            session_->animationIndex = controls_.animation;
            controls_.time = 0.0;
        }
        readout_.duration = session_->moving && session_->animationIndex >= 0
                                ? scene_.animation.animations[size_t(session_->animationIndex)].duration
                                : 0.0;
        // Animation time: real time while playing, exact steps of 1/fps while recording.
        if (controls_.playing && frame_ > 0) {
            double step = controls_.recording ? 1.0 / controls_.recordFps : double(dt);
            controls_.time += step * controls_.speed;
            if (readout_.duration > 0.0 && controls_.time > readout_.duration)
                controls_.time = std::fmod(controls_.time, readout_.duration);
        }

        // The frame targets are the render area's size (the overlay beside it, never over it).
        uint32_t w = uint32_t(layout_.render.width), h = uint32_t(layout_.render.height);
        session_->resize(std::max(1u, uint32_t(float(w) * controls_.renderScale)),
                         std::max(1u, uint32_t(float(h) * controls_.renderScale)));
        FrameStats stats = renderFrameNow();
        readout_.stats = stats;
        readout_.width = session_->targets.width;
        readout_.samplesShown = session_->targets.samplesInSum;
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
            std::string name = screenshotName(scenePath_, controls_.time);
            writePng(name, frameImage);
            std::printf("screenshot: %s (the same image: %s)\n", name.c_str(), renderCommand(name).c_str());
            note("wrote " + name);
        }

        Image8 shot;
        bool capture = windowShot || (scriptedShot && readable);
        FrameSource source;
        source.size = {session_->targets.width, session_->targets.height};
        if (separate_) source.image = &frameImage;
        else source.buffer = &session_->targets.image;
        source.area = {{layout_.render.x, layout_.render.y}, {uint32_t(layout_.render.width), uint32_t(layout_.render.height)}};
        PresentResult result = presentFrame(presentContext(), presenter_, source, recordOverlay, capture ? &shot : nullptr);
        if (result == PresentResult::Skipped) continue; // out of date: made again next iteration
        if (windowShot) {
            std::string name = screenshotName(scenePath_, controls_.time);
            writePng(name, shot);
            std::printf("screenshot: %s (window, overlay included)\n", name.c_str());
            note("wrote " + name);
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
    std::printf("pivot: %s\n", vec3Text(pivot_).c_str());
    std::printf("camera mode: %s\n", controls_.cameraMode == CameraMode::Orbit ? "orbit" : "fly");
    std::printf("scene: %s\n", scenePath_.c_str());
    if (!readout_.message.empty()) std::printf("message: %s\n", readout_.message.c_str());
    auto rect = [](const char* name, const Rect& r) {
        if (!r.empty()) std::printf("%s: %d %d %d %d\n", name, r.x, r.y, r.width, r.height);
    };
    std::printf("overlay: %s\n", layout_.strip.empty() ? "hidden" : layout_.panel.empty() ? "strip" : "strip and panels");
    rect("strip", layout_.strip);
    rect("panels", layout_.panel);
    rect("render area", layout_.render);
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
