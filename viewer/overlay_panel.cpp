#include "overlay_panel.h"
#include <algorithm>
#include <cinttypes>
#include <cmath>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>
#include <imgui.h>
#include "engine/frame/tunables.h"

namespace canopy::viewer {

static float maxOf(const std::vector<float>& v) {
    float m = 0.0f;
    for (float x : v) m = std::max(m, x);
    return m;
}

static void plot(const char* id, const std::vector<float>& v, float height) {
    if (v.empty()) return;
    // PlotLines (1.86) takes its size as it is: no -1 for "the rest of the row".
    float width = std::max(ImGui::GetContentRegionAvail().x, 8.0f);
    ImGui::PlotLines(id, v.data(), int(v.size()), 0, nullptr, 0.0f, maxOf(v) * 1.1f + 1e-3f, ImVec2(width, height));
}

// Each pass's GPU time with its history, the whole frame's below them, then the rays by kind.
static void passesSection(const ViewReadout& r, const StatsHistory& h) {
    const FrameStats& s = r.stats;
    if (ImGui::BeginTable("passes", 3, ImGuiTableFlags_SizingStretchProp | ImGuiTableFlags_RowBg)) {
        ImGui::TableSetupColumn("pass", ImGuiTableColumnFlags_WidthFixed, ImGui::GetFontSize() * 8.0f);
        ImGui::TableSetupColumn("ms", ImGuiTableColumnFlags_WidthFixed, ImGui::GetFontSize() * 4.5f);
        ImGui::TableSetupColumn("history");
        auto row = [](const char* name, float ms, const std::vector<float>& history, float height) {
            ImGui::TableNextRow();
            ImGui::TableNextColumn();
            ImGui::TextUnformatted(name);
            ImGui::TableNextColumn();
            ImGui::Text("%.3f", ms);
            ImGui::TableNextColumn();
            ImGui::PushID(name);
            plot("##h", history, height);
            ImGui::PopID();
        };
        for (const auto& p : h.passes())
            if (p.live) row(p.name.c_str(), p.ms.empty() ? 0.0f : p.ms.back(), p.ms, 16.0f); // not: a pass of earlier frames only
        row("GPU frame", float(s.gpuMs), h.gpuMs(), 24.0f);
        ImGui::EndTable();
    }
    uint64_t total = s.primaryRays + s.shadowRays + s.reflectionRays + s.refractionRays;
    ImGui::TextDisabled("rays %" PRIu64 ": primary %" PRIu64 ", shadow %" PRIu64, total, s.primaryRays, s.shadowRays);
    if (s.reflectionRays || s.refractionRays)
        ImGui::TextDisabled("reflection %" PRIu64 ", refraction %" PRIu64 ", %u iterations", s.reflectionRays, s.refractionRays,
                            s.shadeIterations);
}

static void traversalSection(ViewControls& c, const ViewReadout& r) {
    if (c.settings.traversal == Traversal::Driver) {
        ImGui::TextDisabled("the driver's traversal: no counters (its time is the traverse passes)");
        return;
    }
    ImGui::Checkbox("count (costs time)", &c.settings.stats);
    const gpu::TraversalCounters& k = r.stats.counters;
    uint64_t total = r.stats.primaryRays + r.stats.shadowRays + r.stats.reflectionRays + r.stats.refractionRays;
    bool counted = (k.nodeVisits > 0 || k.leafVisits > 0) && total > 0;
    if (!counted) {
        ImGui::TextDisabled("warp occupancy: counters off");
        return;
    }
    ImGui::Text("warp occupancy %.3f", k.leafSlots ? double(k.leafVisits) / double(k.leafSlots) : 0.0);
    ImGui::Text("nodes/ray %.2f  leaves/ray %.2f", double(k.nodeVisits) / double(total), double(k.leafVisits) / double(total));
    if (r.stats.treelets)
        ImGui::Text("treelets/ray %.2f  queue rounds %u", double(k.treeletVisits) / double(total), r.stats.queueRounds);
}

static void bvhSection(const ViewControls& c, const ViewReadout& r) {
    if (c.settings.traversal == Traversal::Driver) {
        ImGui::Text("driver's structure %.2f MiB (%s)", double(r.driverBytes) / (1024.0 * 1024.0),
                    c.settings.driverFastBuild ? "fast-build" : "fast-trace");
        return;
    }
    if (!r.bvhKnown) {
        ImGui::TextDisabled("BVH: not read yet");
        return;
    }
    ImGui::Text("nodes %u  leaves %u  max leaf %u", r.bvh.nodes, r.bvh.leaves, r.bvh.maxLeafSize);
    ImGui::Text("depth %u  SAH %.2f", r.bvh.depth, r.bvh.sahCost);
    if (r.stats.treelets) ImGui::Text("treelets %u", r.stats.treelets);
    else ImGui::TextDisabled("treelets: stack traversal");
}

// One widget per live row of the tunables table (engine/frame/tunables.h), over the range the
// command line accepts (and the row's default, where that lies outside: --batch's 0, all rays).
static void tunableWidget(const Tunable& t, Tunables& v, const ViewReadout& r) {
    double x = t.get(v);
    switch (t.kind) {
    case TunableKind::Choice: {
        std::vector<const char*> items;
        for (const std::string& name : t.choices) items.push_back(name.c_str());
        // The driver's ray tracing only where the device has it.
        if (std::string_view(t.name) == "traversal" && !r.rayTracing) items.resize(size_t(Traversal::Driver));
        int i = int(x);
        if (ImGui::Combo(t.name, &i, items.data(), int(items.size()))) t.set(v, double(i));
        break;
    }
    case TunableKind::OnOff: {
        bool on = x != 0.0;
        if (ImGui::Checkbox(t.name, &on)) t.set(v, on ? 1.0 : 0.0);
        break;
    }
    case TunableKind::Int: {
        const double def = tunableDefault(t, v);
        const int lo = int(std::min(t.min, def)), hi = int(std::max(t.max, def));
        int i = int(x);
        bool changed = hi - lo <= 64 ? ImGui::SliderInt(t.name, &i, lo, hi) : ImGui::InputInt(t.name, &i);
        if (changed) t.set(v, double(std::clamp(i, lo, hi)));
        break;
    }
    case TunableKind::Real: {
        float f = float(x);
        if (t.minOpen) { // a weight: a logarithmic scale, the open end kept out
            const float lo = std::nextafter(float(t.min), float(t.max));
            if (ImGui::InputFloat(t.name, &f, 0.0f, 0.0f, "%.1e")) t.set(v, double(std::clamp(f, lo, float(t.max))));
        } else if (ImGui::SliderFloat(t.name, &f, float(t.min), float(t.max), "%.3f")) {
            t.set(v, double(f));
        }
        break;
    }
    }
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("--%s %s: %s", t.name, tunableRange(t).c_str(), t.help);
}

static void tunablesSection(ViewControls& c, const ViewReadout& r) {
    Tunables v{c.settings, {}};
    for (const Tunable& t : tunableTable()) {
        if (!t.live) continue;
        if (std::string_view(t.name) == "driver-build" && v.settings.traversal != Traversal::Driver) continue;
        tunableWidget(t, v, r);
    }
    c.settings = v.settings;
    if (ImGui::Button("defaults")) {
        bool stats = c.settings.stats;
        c.settings = FrameSettings{};
        c.settings.stats = stats;
    }
}

static void animationSection(ViewControls& c, const ViewReadout& r) {
    if (r.animations.size() > 1) {
        const char* current = r.animations[size_t(std::clamp(c.animation, 0, int(r.animations.size()) - 1))].c_str();
        if (ImGui::BeginCombo("animation", current)) {
            for (size_t i = 0; i < r.animations.size(); ++i)
                if (ImGui::Selectable(r.animations[i].c_str(), int(i) == c.animation)) c.animation = int(i);
            ImGui::EndCombo();
        }
    }
    if (ImGui::Button(c.playing ? "pause" : "play")) c.playing = !c.playing;
    ImGui::SameLine();
    ImGui::SetNextItemWidth(120.0f);
    ImGui::SliderFloat("speed##anim", &c.speed, 0.0f, 4.0f, "%.2fx");
    float t = float(c.time);
    float end = float(std::max(r.duration, 0.0));
    if (ImGui::SliderFloat("time", &t, 0.0f, end > 0.0f ? end : 1.0f, "%.3f s")) c.time = std::max(0.0f, t);
    if (!r.animated) ImGui::TextDisabled("static scene: every time looks the same");
}

static const char* kModeNames[] = {"orbit", "fly"};

static void cameraSection(ViewControls& c, const ViewReadout& r) {
    int mode = int(c.cameraMode);
    if (ImGui::Combo("mode (M)", &mode, kModeNames, 2)) c.cameraMode = CameraMode(mode);
    ImGui::SliderFloat("fly speed", &c.cameraSpeed, 1e-4f, 1e4f, "%.3g u/s", ImGuiSliderFlags_Logarithmic);
    if (ImGui::Button("fit scene (F)")) c.frameScene = true;
    ImGui::SameLine();
    if (ImGui::Button("next camera (C)")) c.nextCamera = true;
    ImGui::SameLine();
    if (ImGui::Button("copy pose (P)")) c.copyCamera = true;
    if (r.camera >= 0) ImGui::Text("glTF camera %d of %u", r.camera, r.sceneCameras);
    ImGui::PushTextWrapPos(0.0f);
    ImGui::TextDisabled("%s", r.cameraArgs.c_str());
    ImGui::PopTextWrapPos();
}

static void outputSection(ViewControls& c, const ViewReadout& r) {
    int scale = c.renderScale >= 1.0f ? 0 : c.renderScale >= 0.5f ? 1 : 2;
    if (ImGui::Combo("render scale", &scale, "1\0001/2\0001/4\0")) c.renderScale = scale == 0 ? 1.0f : scale == 1 ? 0.5f : 0.25f;
    if (ImGui::Button("screenshot (F12)")) c.screenshot = true;
    ImGui::SameLine();
    ImGui::Checkbox("with overlay", &c.screenshotOverlay);
    ImGui::Checkbox("accumulate", &c.accumulate);
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("--accumulate on|off: a still view adds each frame's samples to the image");
    ImGui::Checkbox("record", &c.recording);
    ImGui::SameLine();
    ImGui::SetNextItemWidth(80.0f);
    if (ImGui::InputFloat("fps", &c.recordFps, 0.0f, 0.0f, "%.0f")) c.recordFps = std::clamp(c.recordFps, 1.0f, 1000.0f);
    if (!r.recordPath.empty()) ImGui::Text("%s: %u frames", r.recordPath.c_str(), r.recordedFrames);
}

static void fileSection(ViewControls& c, const ViewReadout& r) {
    static char path[1024] = "";
    ImGui::SetNextItemWidth(-64.0f);
    bool enter = ImGui::InputTextWithHint("##open", ".gltf / .glb path", path, sizeof path, ImGuiInputTextFlags_EnterReturnsTrue);
    ImGui::SameLine();
    if ((ImGui::Button("open") || enter) && path[0]) c.open = path;
    ImGui::TextDisabled("or drop a .gltf/.glb file on the window");
    if (r.recent.empty()) return;
    ImGui::TextUnformatted("recent");
    for (size_t i = 0; i < r.recent.size(); ++i) {
        ImGui::PushID(int(i));
        std::string name = std::filesystem::path(r.recent[i]).filename().string();
        if (ImGui::Selectable(name.c_str(), r.recent[i] == r.scenePath)) c.open = r.recent[i];
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", r.recent[i].c_str());
        ImGui::PopID();
    }
}

// The key map (README.md's "Keys"), one row per control.
static void helpSection() {
    static const char* rows[][2] = {
        {"left drag", "orbit about the pivot (fly: look)"},
        {"double-click", "pivot on the point clicked"},
        {"middle, Shift+left", "pan"},
        {"wheel", "dolly to the cursor (fly: speed)"},
        {"right drag", "look around"},
        {"W A S D, Q E", "move, down / up (Shift: x5)"},
        {"M   F   C", "orbit/fly, fit scene, next camera"},
        {"P   F12", "copy pose, screenshot"},
        {"Space", "play / pause"},
        {"Tab   F1   Esc", "panels, overlay, quit"},
    };
    if (!ImGui::BeginTable("keys", 2, ImGuiTableFlags_SizingFixedFit)) return;
    for (const auto& row : rows) {
        ImGui::TableNextRow();
        ImGui::TableNextColumn();
        ImGui::TextDisabled("%s", row[0]);
        ImGui::TableNextColumn();
        ImGui::TextUnformatted(row[1]);
    }
    ImGui::EndTable();
}

static float toUi(int pixels, float scale) { return float(pixels) / (scale > 0.0f ? scale : 1.0f); }

static constexpr ImGuiWindowFlags kDocked = ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                                            ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoFocusOnAppearing |
                                            ImGuiWindowFlags_NoBringToFrontOnFocus;

int overlayStripHeight() {
    const ImGuiStyle& s = ImGui::GetStyle();
    return int(std::ceil((ImGui::GetFrameHeight() + 2.0f * s.WindowPadding.y) * ImGui::GetIO().DisplayFramebufferScale.y));
}

int overlayPanelWidth() { return int(std::ceil(ImGui::GetFontSize() * 27.0f * ImGui::GetIO().DisplayFramebufferScale.x)); }

static void dock(const Rect& rect) {
    const ImVec2 scale = ImGui::GetIO().DisplayFramebufferScale;
    ImGui::SetNextWindowPos(ImVec2(toUi(rect.x, scale.x), toUi(rect.y, scale.y)));
    ImGui::SetNextWindowSize(ImVec2(toUi(rect.width, scale.x), toUi(rect.height, scale.y)));
}

static void drawStrip(ViewControls& c, const ViewReadout& r, const StatsHistory& h, const Rect& strip) {
    dock(strip);
    ImGui::PushStyleVar(ImGuiStyleVar_WindowBorderSize, 0.0f);
    if (ImGui::Begin("##strip", nullptr, kDocked | ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoScrollbar)) {
        const FrameStats& s = r.stats;
        double wall = h.meanWallMs();
        uint64_t rays = s.primaryRays + s.shadowRays + s.reflectionRays + s.refractionRays;
        ImGui::SetNextItemWidth(ImGui::GetFontSize() * 5.0f);
        int mode = int(c.cameraMode);
        if (ImGui::Combo("##mode", &mode, kModeNames, 2)) c.cameraMode = CameraMode(mode);
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("camera mode (M)");
        ImGui::SameLine();
        ImGui::Text("%5.1f fps   GPU %6.2f ms   %7.2f Mrays/s   %4u spp   %ux%u", wall > 0.0 ? 1000.0 / wall : 0.0, s.gpuMs,
                    s.gpuMs > 0.0 ? double(rays) / (s.gpuMs * 1e3) : 0.0, std::max(r.samplesShown, 1u), r.width, r.height);
        const char* label = c.panels ? "hide panels (Tab)" : "panels (Tab)";
        float button = ImGui::CalcTextSize(label).x + 2.0f * ImGui::GetStyle().FramePadding.x;
        float right = ImGui::GetWindowContentRegionMax().x - button;
        if (!r.message.empty()) {
            ImGui::SameLine();
            float room = right - ImGui::GetCursorPosX() - ImGui::GetStyle().ItemSpacing.x;
            if (room > ImGui::GetFontSize() * 4.0f) {
                ImVec4 colour = r.messageIsError ? ImVec4(1.0f, 0.45f, 0.4f, 1.0f) : ImVec4(1.0f, 0.8f, 0.3f, 1.0f);
                ImGui::PushClipRect(ImGui::GetCursorScreenPos(), ImVec2(ImGui::GetCursorScreenPos().x + room, ImGui::GetCursorScreenPos().y + ImGui::GetFrameHeight()), true);
                ImGui::TextColored(colour, "%s", r.message.c_str());
                ImGui::PopClipRect();
                if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", r.message.c_str());
            }
        }
        ImGui::SameLine(std::max(right, ImGui::GetCursorPosX()));
        if (ImGui::Button(label)) c.panels = !c.panels;
    }
    ImGui::End();
    ImGui::PopStyleVar();
}

static void drawPanels(ViewControls& c, const ViewReadout& r, const StatsHistory& h, const Rect& panel) {
    dock(panel);
    if (ImGui::Begin("canopy", nullptr, kDocked | ImGuiWindowFlags_NoTitleBar)) {
        ImGui::TextUnformatted(std::filesystem::path(r.scene).filename().string().c_str());
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", r.scene.c_str());
        ImGui::TextDisabled("%ux%u  %" PRIu64 " triangles  %s", r.width, r.height, r.triangles, r.device.c_str());
        if (!r.message.empty()) {
            ImGui::PushTextWrapPos(0.0f);
            ImGui::TextColored(r.messageIsError ? ImVec4(1.0f, 0.45f, 0.4f, 1.0f) : ImVec4(1.0f, 0.8f, 0.3f, 1.0f), "%s",
                               r.message.c_str());
            ImGui::PopTextWrapPos();
        }
        if (ImGui::CollapsingHeader("file")) fileSection(c, r);
        if (ImGui::CollapsingHeader("passes", ImGuiTreeNodeFlags_DefaultOpen)) passesSection(r, h);
        if (ImGui::CollapsingHeader("camera", ImGuiTreeNodeFlags_DefaultOpen)) cameraSection(c, r);
        if (ImGui::CollapsingHeader("keys", ImGuiTreeNodeFlags_DefaultOpen)) helpSection();
        if (ImGui::CollapsingHeader("tunables")) tunablesSection(c, r);
        if (ImGui::CollapsingHeader("animation", r.animated ? ImGuiTreeNodeFlags_DefaultOpen : 0)) animationSection(c, r);
        if (ImGui::CollapsingHeader("traversal")) traversalSection(c, r);
        if (ImGui::CollapsingHeader("BVH")) bvhSection(c, r);
        if (ImGui::CollapsingHeader("output")) outputSection(c, r);
    }
    ImGui::End();
}

void drawOverlay(ViewControls& c, const ViewReadout& r, const StatsHistory& h, const ViewLayout& layout) {
    if (!layout.strip.empty()) drawStrip(c, r, h, layout.strip);
    if (!layout.panel.empty()) drawPanels(c, r, h, layout.panel);
}

} // namespace canopy::viewer
