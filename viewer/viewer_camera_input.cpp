#include "viewer.h"

namespace canopy::viewer {

namespace {

bool inside(const Rect& r, glm::vec2 p) {
    return p.x >= float(r.x) && p.y >= float(r.y) && p.x < float(r.x + r.width) && p.y < float(r.y + r.height);
}

/// The key map of a drag: orbit mode left orbits, middle or Shift+left pans, right looks; fly
/// mode left and right look, middle or Shift+left pans.
Drag dragOf(int button, bool shift, CameraMode mode) {
    if (button == GLFW_MOUSE_BUTTON_MIDDLE || (button == GLFW_MOUSE_BUTTON_LEFT && shift)) return Drag::Pan;
    if (button == GLFW_MOUSE_BUTTON_LEFT) return mode == CameraMode::Orbit ? Drag::Orbit : Drag::Look;
    if (button == GLFW_MOUSE_BUTTON_RIGHT) return Drag::Look;
    return Drag::None;
}

} // namespace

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
    if (session_->moving && session_->animationIndex > 0)
        std::snprintf(time + std::strlen(time), sizeof time - std::strlen(time), " --animation %d", session_->animationIndex);
    return "canopy render " + scenePath_ + " -o " + out + " --width " + std::to_string(session_->targets.width) +
           " --height " + std::to_string(session_->targets.height) + " " + cli::cameraArguments(pose_) +
           (tunables.empty() ? "" : " " + tunables) + time +
           (options_.frame.environment == "sky" ? "" : " --environment " + options_.frame.environment);
}

void Viewer::copyCamera() {
    std::string args = cli::cameraArguments(pose_);
    glfwSetClipboardString(window_.handle, args.c_str());
    std::printf("camera: %s\n", args.c_str());
    std::fflush(stdout);
    note("camera copied to the clipboard");
}

void Viewer::handleKeys(const WindowEvents& events) {
    bool typing = ImGui::GetIO().WantCaptureKeyboard;
    for (int key : events.keysPressed) {
        if (key == GLFW_KEY_F1) controls_.overlay = !controls_.overlay;
        if (key == GLFW_KEY_F12) controls_.screenshot = true;
        if (typing) continue;
        if (key == GLFW_KEY_TAB) {
            controls_.panels = !controls_.panels || !controls_.overlay;
            controls_.overlay = true;
        }
        if (key == GLFW_KEY_ESCAPE) glfwSetWindowShouldClose(window_.handle, GLFW_TRUE);
        if (key == GLFW_KEY_F) controls_.frameScene = true;
        if (key == GLFW_KEY_C) controls_.nextCamera = true;
        if (key == GLFW_KEY_P) controls_.copyCamera = true;
        if (key == GLFW_KEY_SPACE) controls_.playing = !controls_.playing;
        if (key == GLFW_KEY_M)
            controls_.cameraMode = controls_.cameraMode == CameraMode::Orbit ? CameraMode::Fly : CameraMode::Orbit;
    }
}

// WASD QE in either mode (in orbit mode the pivot goes along, so that orbiting stays about the
// same point of the picture).
void Viewer::flyCamera(float dt) {
    if (ImGui::GetIO().WantCaptureKeyboard) return;
    GLFWwindow* w = window_.handle;
    auto down = [&](int key) { return glfwGetKey(w, key) == GLFW_PRESS; };
    FlyInput in;
    in.forward = down(GLFW_KEY_W);
    in.back = down(GLFW_KEY_S);
    in.left = down(GLFW_KEY_A);
    in.right = down(GLFW_KEY_D);
    in.down = down(GLFW_KEY_Q);
    in.up = down(GLFW_KEY_E);
    in.run = down(GLFW_KEY_LEFT_SHIFT) || down(GLFW_KEY_RIGHT_SHIFT);
    fly_.speed = controls_.cameraSpeed;
    glm::vec3 before = fly_.eye;
    if (updateFly(fly_, in, dt)) {
        pose_ = poseOf(fly_);
        pivot_ += glm::vec3(glm::dvec3(fly_.eye) - glm::dvec3(before));
        cameraSlot_ = -1;
    }
}

// The mouse as GLFW reports it. A drag belongs to the render area where it began (not to the
// overlay) and to the button that began it, until that button is released.
PointerInput Viewer::pointerFromMouse(const WindowEvents& events) {
    const ImGuiIO& io = ImGui::GetIO();
    GLFWwindow* w = window_.handle;
    double x = 0.0, y = 0.0;
    glfwGetCursorPos(w, &x, &y);
    int ww = 0, wh = 0;
    glfwGetWindowSize(w, &ww, &wh);
    uint32_t fw = 0, fh = 0;
    framebufferSize(window_, fw, fh);
    PointerInput in;
    in.cursor = glm::vec2(float(x) * (ww > 0 ? float(fw) / float(ww) : 1.0f), float(y) * (wh > 0 ? float(fh) / float(wh) : 1.0f));
    bool overArea = inside(layout_.render, in.cursor) && !io.WantCaptureMouse;
    bool shift = glfwGetKey(w, GLFW_KEY_LEFT_SHIFT) == GLFW_PRESS || glfwGetKey(w, GLFW_KEY_RIGHT_SHIFT) == GLFW_PRESS;
    int held = -1;
    for (int b : {GLFW_MOUSE_BUTTON_LEFT, GLFW_MOUSE_BUTTON_MIDDLE, GLFW_MOUSE_BUTTON_RIGHT})
        if (glfwGetMouseButton(w, b) == GLFW_PRESS && held < 0) held = b;
    if (held < 0) {
        drag_ = Drag::None;
        pressedElsewhere_ = false;
    } else if (drag_ != Drag::None) {
        in.motion = in.cursor - lastCursor_;
    } else if (!pressedElsewhere_) {
        // A press over the overlay (a slider dragged out of it, say) never becomes a camera drag.
        if (overArea) drag_ = dragOf(held, shift, controls_.cameraMode);
        else pressedElsewhere_ = true;
    }
    in.drag = drag_;
    lastCursor_ = in.cursor;
    if (overArea) {
        in.wheel = events.scroll;
        in.doubleClick = ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left);
    }
    return in;
}

// The test hooks' mouse for this frame (--drag-at, --wheel-at, --double-click-at), else none.
std::optional<PointerInput> Viewer::pointerFromHooks() const {
    std::optional<PointerInput> in;
    auto at = [&](const std::optional<ViewOptions::Pointer>& p) { return p && p->frame == frame_; };
    if (at(options_.dragAt)) {
        const auto& d = *options_.dragAt;
        in = PointerInput{};
        int button = d.button == "middle" ? GLFW_MOUSE_BUTTON_MIDDLE : d.button == "right" ? GLFW_MOUSE_BUTTON_RIGHT : GLFW_MOUSE_BUTTON_LEFT;
        in->drag = dragOf(button, d.button == "shift-left", controls_.cameraMode);
        in->cursor = d.at + d.move;
        in->motion = d.move;
    }
    if (at(options_.wheelAt)) {
        if (!in) in = PointerInput{};
        in->cursor = options_.wheelAt->at;
        in->wheel = options_.wheelAt->steps;
    }
    if (at(options_.doubleClickAt)) {
        if (!in) in = PointerInput{};
        in->cursor = options_.doubleClickAt->at;
        in->doubleClick = true;
    }
    return in;
}

// The surface point under `cursor` (framebuffer pixels): the last frame's eye ray through that
// pixel of the render area and its hit; none where it missed or the cursor is not over the picture.
std::optional<glm::vec3> Viewer::pickPoint(glm::vec2 cursor) {
    const Rect& area = layout_.render;
    const FrameTargets& t = session_->targets;
    if (frame_ == 0 || !inside(area, cursor) || t.width == 0 || t.height == 0) return std::nullopt;
    uint32_t px = std::min(uint32_t((cursor.x - float(area.x)) * float(t.width) / float(area.width)), t.width - 1);
    uint32_t py = std::min(uint32_t((cursor.y - float(area.y)) * float(t.height) / float(area.height)), t.height - 1);
    session_->drain(); // the last frame's hits
    std::vector<gpu::Hit> hits = readPrimaryHits(session_->ctx, t);
    std::vector<gpu::Ray> rays = readPrimaryRays(session_->ctx, t);
    size_t i = size_t(py) * t.width + px;
    if (i >= hits.size() || i >= rays.size() || hits[i].prim == gpu::kInvalid) return std::nullopt;
    // Eye rays are unit length: t is the distance. The traced coordinates are relative to the
    // session's centre (re-centred as the camera flies), the pivot to the scene's origin.
    return glm::vec3((session_->centre() - session_->origin) + glm::dvec3(rays[i].origin + rays[i].dir * hits[i].t));
}

void Viewer::applyPointer(const PointerInput& in) {
    bool moved = false;
    std::optional<glm::vec3> picked;
    if (in.doubleClick || (in.wheel != 0.0f && controls_.cameraMode == CameraMode::Orbit)) picked = pickPoint(in.cursor);
    if (in.doubleClick && picked) {
        // Re-centre: the point becomes the pivot and the camera turns to look at it.
        pivot_ = *picked;
        if (glm::length(glm::dvec3(*picked) - pose_.eye) > 0.0) pose_.target = glm::dvec3(*picked);
        moved = true;
        note("pivot " + vec3Text(pivot_));
    }
    if (in.motion != glm::vec2(0.0f)) {
        if (in.drag == Drag::Orbit) {
            pose_ = orbitDrag(pose_, pivot_, in.motion);
            moved = true;
        } else if (in.drag == Drag::Pan) {
            float depth = depthAlongView(pose_, pivot_);
            if (!(depth > 1e-6f)) depth = glm::length(pose_.target - pose_.eye);
            glm::vec3 shift{0.0f};
            pose_ = pan(pose_, in.motion, uint32_t(layout_.render.height), depth, &shift);
            pivot_ += shift;
            moved = true;
        } else if (in.drag == Drag::Look) {
            moveFly(fly_, glm::vec3(0.0f), in.motion.x * kLookRadiansPerPixel, -in.motion.y * kLookRadiansPerPixel);
            pose_ = poseOf(fly_);
            moved = true;
        }
    }
    if (in.wheel != 0.0f) {
        if (controls_.cameraMode == CameraMode::Fly) {
            controls_.cameraSpeed = std::clamp(controls_.cameraSpeed * std::pow(kWheelFactor, in.wheel), 1e-6f, 1e9f);
        } else {
            // Toward the surface under the cursor; over the sky, toward the pivot's depth along the cursor's ray.
            glm::vec3 point;
            if (picked) point = *picked;
            else {
                const Rect& a = layout_.render;
                glm::vec3 ray = pixelRay(pose_, in.cursor.x - float(a.x) - 0.5f, in.cursor.y - float(a.y) - 0.5f, uint32_t(a.width),
                                         uint32_t(a.height));
                float depth = depthAlongView(pose_, pivot_);
                if (!(depth > 1e-6f)) depth = glm::length(pose_.target - pose_.eye);
                float along = glm::dot(ray, glm::normalize(glm::vec3(pose_.target - pose_.eye)));
                point = glm::vec3(pose_.eye + glm::dvec3(ray * (depth / std::max(along, 1e-3f))));
            }
            pose_ = dollyToward(pose_, point, in.wheel);
            moved = true;
        }
    }
    if (moved) {
        cameraSlot_ = -1;
        fly_ = flyFromPose(pose_, controls_.cameraSpeed);
    }
}

} // namespace canopy::viewer
