#include "viewer.h"

namespace canopy::viewer {
namespace fs = std::filesystem;

void Viewer::fitScene() {
    int animation = session_ && session_->animated ? session_->animationIndex : -1;
    setPose(fitFraming(scene_, animation), -1);
    pivot_ = pose_.target;
}

void Viewer::note(const std::string& message) {
    readout_.message = message;
    readout_.messageIsError = false;
}

void Viewer::fail(const std::string& message) {
    readout_.message = message;
    readout_.messageIsError = true;
    std::fprintf(stderr, "canopy view: %s\n", message.c_str());
}

// A file dropped on the window or picked in the overlay, by its extension.
void Viewer::openFile(const std::string& path) {
    switch (fileKindOf(path)) {
    case FileKind::Environment: openEnvironment(path); return;
    case FileKind::Other: fail(notAScene(path)); return;
    case FileKind::Scene: break;
    }
    Scene next;
    try {
        next = loadAnyScene(path);
        cli::applyEnvironment(options_.frame, next); // the light from outside stays the one chosen
    } catch (const Error& e) {
        fail(e.what()); // the scene shown stays
        return;
    }
    for (auto& w : next.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
    replaceScene(std::move(next), path);
    note("opened " + path);
}

// The place where .hdr environments plug in, once the engine takes one (`--environment FILE.hdr`).
// A dropped .hdr becomes the light from outside the scene (--environment FILE.hdr); the scene,
// the camera and the pivot stay. A file that does not load leaves everything as it was.
void Viewer::openEnvironment(const std::string& path) {
    Scene next = scene_;
    cli::FrameOptions frame = options_.frame;
    frame.environment = path;
    try {
        cli::applyEnvironment(frame, next);
    } catch (const Error& e) {
        fail(e.what());
        return;
    }
    const CameraPose pose = pose_;
    const int slot = cameraSlot_;
    const glm::vec3 pivot = pivot_;
    options_.frame.environment = path; // a scene dropped later keeps this light
    replaceScene(std::move(next), scenePath_);
    setPose(pose, slot);
    pivot_ = pivot;
    note("environment " + path);
}

// The new scene gets a session of its own. On a window with its own device (lavapipe) only the
// engine's session is made again; where the window shares the engine's device, the window's
// Vulkan objects (surface, swapchain, overlay) go with it and are made again on the new one.
void Viewer::replaceScene(Scene next, const std::string& path) {
    session_->drain();
    stopRecording();
    controls_.recording = false;
    vkDeviceWaitIdle(presentContext().device);
    if (separate_) {
        session_.reset();
    } else {
        destroyOverlay(presentContext(), overlay_);
        destroyPresenter(presentContext(), presenter_);
        if (surface_) vkDestroySurfaceKHR(surfaceInstance_, surface_, nullptr);
        surface_ = VK_NULL_HANDLE;
        session_.reset();
    }
    scene_ = std::move(next);
    scenePath_ = path;
    // The command line's camera options were for the first scene; --camera fit holds for every scene.
    cli::FrameOptions frame = options_.frame;
    frame.camera.reset();
    frame.eye.reset();
    frame.target.reset();
    frame.up.reset();
    frame.fov.reset();
    frame.animation.clear();
    frame.time = 0.0;
    frame.settings = controls_.settings;
    sceneFrame_ = frame;
    adoptScene(frame);
    history_ = StatsHistory{};
    lastStats_ = FrameStats{};
    glfwSetWindowTitle(window_.handle, ("canopy: " + fs::path(path).filename().string()).c_str());
    if (separate_) {
        frame.width = std::max(1u, uint32_t(float(layout_.render.width) * controls_.renderScale));
        frame.height = std::max(1u, uint32_t(float(layout_.render.height) * controls_.renderScale));
        frame.rayTracing = true;
        session_ = std::make_unique<FrameSession>(cli::sessionOptions(frame, scene_), scene_);
        controls_.animation = std::max(session_->animationIndex, 0);
    } else {
        startGpu();
    }
}

} // namespace canopy::viewer
