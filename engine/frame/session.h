// The engine's frame session: what every user of the engine (the CLI's commands, bench, the
// viewer) holds for one scene: the Vulkan context, the frame's programs, the scene on the GPU,
// its LBVH builder, the frame's buffers, the animation and the tracer the settings ask for, made
// in order and released in reverse (also when a step throws). A frame is
// animate -> build -> raygen -> (trace -> shade -> shadow)* -> resolve (engine/frame/frame.h).
#pragma once
#include <deque>
#include <memory>
#include <optional>
#include <nlohmann/json.hpp>
#include "animator.h"
#include "bvh_builder.h"
#include "frame.h"
#include "reference/cpu_lbvh.h"
#include "tracers.h"

namespace canopy {

/// What a session is made with. `context` carries the device and validation, and what a window
/// needs (extensions, a present-capable queue).
struct SessionOptions {
    ContextOptions context;
    uint32_t width = 512, height = 512;
    reference::LbvhOptions lbvh;          ///< the GPU build's Morton bits, leaf bits, leaf size
    Traversal traversal = Traversal::Stack; ///< the first frame's: driver makes the context with ray tracing
    int animation = -1;                   ///< which of the scene's animations plays (-1: rest pose)
    double time = 0.0;                    ///< animation time of the first frame, seconds
    /// Re-centre the scene about the camera when it moves far from the scene's current origin
    /// (engine/scene/scene_recentre.h; the rule: scene_pose.h). Off: the import's origin throughout.
    bool recentre = true;
};

class FrameSession {
public:
    /// Keeps a reference to `scene`'s animation: the scene outlives the session.
    FrameSession(const SessionOptions& options, const Scene& scene);
    ~FrameSession();
    FrameSession(const FrameSession&) = delete;
    FrameSession& operator=(const FrameSession&) = delete;

    /// Records the per-frame rebuild of the structure the settings trace (the LBVH, or with
    /// --traversal driver the driver's acceleration structure), after the animate pass of an
    /// animated scene at `time` (bench times it alone).
    void recordBuild(VkCommandBuffer cmd, const FrameSettings& settings);
    /// Cameras given to render and submit are relative to `origin` (Scene::origin: cameraToGpu(pose,
    /// w, h, scene.origin)). A scene that can re-centre (canRecentre) whose camera's nearest scene
    /// point is farther than the threshold from the session's current centre is re-expressed
    /// about a new centre near the camera first: triangles, lights and emissive table uploaded
    /// again and the tracer's structure dropped, so that the frame builds its tree anew (once per
    /// re-centring for a static scene). FrameStats::recentres counts them.
    /// One frame. The structure is built in the first frame (after the LBVH builder changes) and
    /// in every frame of an animated scene (DESIGN.md: no animation, no rebuild); with the treelet
    /// traversal, the treelets are cut from the new tree before it is traced.
    FrameStats render(const gpu::CameraGpu& camera, const FrameSettings& settings);
    /// Frames in flight (settings.framesInFlight slots): records the frame and submits it without
    /// waiting, as render would run it. When every slot is busy, waits for the oldest and keeps
    /// its stats for finished(). The frames share `targets`: read the image after drain(), or
    /// pass keepImage, and the frame's stats carry its image (FrameStats::image, copied in its slot).
    void submit(const gpu::CameraGpu& camera, const FrameSettings& settings, bool keepImage = false);
    /// The stats of the frames collected so far, oldest first (one or two frames late); then
    /// forgotten. Error flags of a frame throw from the call that collects it.
    std::vector<FrameStats> finished();
    /// Waits for every frame in flight (their stats go to finished()).
    void drain();
    /// Traces rays (bench ray sets, closest hit) through the structure the settings ask for, built
    /// as render builds it; the rays are uploaded once per set. Returns the trace's pass times alone.
    FrameStats trace(const std::vector<gpu::Ray>& rays, const FrameSettings& settings);
    /// trace, then the hits read back (bench's diffuse ray set starts from the eye rays' hits).
    std::vector<gpu::Hit> traceHits(const std::vector<gpu::Ray>& rays, const FrameSettings& settings);
    /// New frame buffers of another size (the viewer's window was resized); the tree stays.
    void resize(uint32_t width, uint32_t height);
    /// A new LBVH builder (other --morton-bits, --leaf-bits, --max-leaf-size): the tree is built again.
    void replaceBuilder(const reference::LbvhOptions& options);
    /// The stats' "bvh" object of the structure the settings trace: the LBVH's (read back), or the
    /// driver's structure sizes.
    nlohmann::json treeJson(const FrameSettings& settings, uint32_t treelets);
    /// The session's context can run --traversal driver, else an error naming the device.
    void requireDriver() const;
    /// The tracer of the last frame or trace (nullptr before the first).
    const Tracer* tracer() const { return tracer_.get(); }
    /// The origin the scene's coordinates on the GPU are relative to now (`origin` until the
    /// first re-centring).
    const glm::dvec3& centre() const { return centre_; }
    /// Re-centrings so far.
    uint32_t recentres() const { return recentres_; }

    VulkanContext ctx;
    Renderer renderer;
    GpuScene scene;
    LbvhState lbvh;                           ///< the GPU-built LBVH (the stack and treelet tracers trace it)
    FrameTargets targets;
    bool animated = false;
    bool animatedLights = false;              ///< lights move with their nodes: the light buffer is written every frame
    glm::dvec3 origin{0.0};                   ///< the scene's (Scene::origin): cameras are given relative to it
    bool moving = false;                      ///< anything moves with the animation (triangles, lights, cameras): time matters
    GpuAnimation animation;                   ///< the dynamic instances on the GPU (animated scenes)
    const SceneAnimation* sceneAnimation = nullptr;
    int animationIndex = -1;                  ///< which of the scene's animations plays (-1: rest pose)
    double time = 0.0;                        ///< animation time of the next frame, seconds
    /// Accumulation (the viewer, record): a frame whose camera, settings, size, animation and time
    /// equal the frame before adds its samples to the image's running sum, with the sample
    /// sequence going on from there; any change restarts the sum (FrameStats::samples counts it).
    bool accumulate = false;
    /// The most samples a pixel's sum takes (the viewer's and record's kMaxAccumulatedSamples, so
    /// that one frame of --spp N renders any accumulated image again); bench's converging
    /// reference raises it to --reference-max-spp.
    uint32_t accumulationCap = kMaxAccumulatedSamples;

private:
    void release();
    /// The tracer for the settings' traversal (a new one when the traversal changes), fitted.
    Tracer& tracerFor(const FrameSettings& settings);
    void recordAnimateAndBuild(VkCommandBuffer cmd, Tracer& tracer);
    FrameStats buildAlone(Tracer& tracer);
    void collectOldest();
    /// The frame into `slot` (free): its tracer fitted, a build the frame cannot hold run first
    /// (slot.prefix), recorded, submitted; the host time in slot.prefix.recordMs.
    void record(const gpu::CameraGpu& camera, const FrameSettings& settings, FrameSlot& slot);
    /// Nothing that shows in the image changed since the last frame recorded (accumulation).
    bool sameAsLastFrame(const gpu::CameraGpu& camera, const FrameSettings& settings) const;
    std::unique_ptr<Tracer> tracer_;
    std::vector<FrameSlot> slots_;
    std::deque<size_t> inFlight_;             ///< slots with a frame in flight, oldest first
    std::vector<FrameStats> finished_;
    AnimationPose pose_;                      ///< the frame's pose, its storage kept between frames
    const Scene* source_ = nullptr;           ///< the scene's lights and origin (animated lights)
    std::vector<gpu::Light> posedLights_;     ///< the frame's lights (animated lights)
    glm::dvec3 centre_{0.0};                  ///< what the GPU's coordinates are relative to (centre())
    uint32_t recentres_ = 0;
    bool recentreOn_ = true;                  ///< SessionOptions::recentre
    std::vector<gpu::Light> centredLights_;   ///< the scene's rest lights about centre_ (posed from, animated lights)
    /// `camera` (relative to `origin`) about centre_, re-centring the scene first where its rule says.
    gpu::CameraGpu centredCamera(const gpu::CameraGpu& camera);
    /// Re-expresses the scene about `centre` on the GPU; the tree is built again by the next frame.
    void recentreAt(const glm::dvec3& centre);
    /// Poses the frame (when animated or with moving lights) and records the light buffer's update.
    void recordLights(VkCommandBuffer cmd);
    RayQuery query;
    const std::vector<gpu::Ray>* queryRays = nullptr;
    struct LastFrame {                        ///< what the last frame recorded was made of
        gpu::CameraGpu camera{};
        FrameSettings settings;
        int animationIndex = -1;
        double time = 0.0;
    };
    std::optional<LastFrame> last_;           ///< none: the next frame restarts the sum
};

} // namespace canopy
