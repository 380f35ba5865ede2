#include "render_args.h"
#include <charconv>
#include "engine/frame/tunables.h"

namespace canopy::cli {

static std::string number(float x) {
    char buf[32];
    auto r = std::to_chars(buf, buf + sizeof(buf), x); // shortest round-trip form
    return std::string(buf, r.ptr);
}

static std::string number(double x) {
    char buf[32];
    auto r = std::to_chars(buf, buf + sizeof(buf), x); // shortest round-trip form
    return std::string(buf, r.ptr);
}

static std::string vec3(glm::vec3 v) { return number(v.x) + "," + number(v.y) + "," + number(v.z); }
// World positions: as doubles where they are not floats (far from the origin), floats otherwise,
// so that a pose near the origin prints as before.
static std::string position(glm::dvec3 v) {
    auto one = [](double x) { return double(float(x)) == x ? number(float(x)) : number(x); };
    return one(v.x) + "," + one(v.y) + "," + one(v.z);
}

std::string cameraArguments(const CameraPose& pose) {
    return "--eye " + position(pose.eye) + " --target " + position(pose.target) + " --up " + vec3(pose.up) + " --fov " +
           number(pose.fovDegrees);
}

std::string tunableArguments(const FrameSettings& s, const FrameOptions& o) {
    const Tunables values{s, o.lbvh};
    std::string a;
    for (const Tunable& t : tunableTable())
        if (t.get(values) != tunableDefault(t, values))
            a += (a.empty() ? "--" : " --") + std::string(t.name) + " " + tunableText(t, values);
    return a;
}

} // namespace canopy::cli
