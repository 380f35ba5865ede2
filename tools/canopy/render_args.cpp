#include "render_args.h"
#include <charconv>

namespace canopy::cli {

static std::string number(float x) {
    char buf[32];
    auto r = std::to_chars(buf, buf + sizeof(buf), x); // shortest round-trip form
    return std::string(buf, r.ptr);
}

static std::string vec3(glm::vec3 v) { return number(v.x) + "," + number(v.y) + "," + number(v.z); }

std::string cameraArguments(const CameraPose& pose) {
    return "--eye " + vec3(pose.eye) + " --target " + vec3(pose.target) + " --up " + vec3(pose.up) + " --fov " +
           number(pose.fovDegrees);
}

std::string tunableArguments(const FrameSettings& s, const FrameOptions& o) {
    const FrameSettings d;
    const FrameOptions defaults;
    std::string a;
    auto add = [&](const std::string& name, const std::string& value) { a += (a.empty() ? "--" : " --") + name + " " + value; };
    auto onOff = [](bool on) { return std::string(on ? "on" : "off"); };
    if (s.traversal != kDefaultTraversal) add("traversal", traversalName(s.traversal));
    if (s.driverFastBuild != d.driverFastBuild) add("driver-build", s.driverFastBuild ? "fast-build" : "fast-trace");
    if (s.treelet.depth != d.treelet.depth) add("treelet-depth", std::to_string(s.treelet.depth));
    if (s.treelet.minNodes != d.treelet.minNodes) add("treelet-min", std::to_string(s.treelet.minNodes));
    if (s.treelet.batch != d.treelet.batch) add("batch", std::to_string(s.treelet.batch));
    if (s.treelet.rayHash != d.treelet.rayHash) add("ray-hash", onOff(s.treelet.rayHash));
    if (s.zorder != d.zorder) add("zorder", onOff(s.zorder));
    if (s.depth != d.depth) add("depth", std::to_string(s.depth));
    if (s.ambient != d.ambient) add("ambient", number(s.ambient));
    if (s.minWeight != d.minWeight) add("min-weight", number(s.minWeight));
    if (o.lbvh.mortonBits != defaults.lbvh.mortonBits) add("morton-bits", std::to_string(o.lbvh.mortonBits));
    if (o.lbvh.leafBits != o.lbvh.mortonBits) add("leaf-bits", std::to_string(o.lbvh.leafBits));
    if (o.lbvh.maxLeafSize != defaults.lbvh.maxLeafSize) add("max-leaf-size", std::to_string(o.lbvh.maxLeafSize));
    return a;
}

} // namespace canopy::cli
