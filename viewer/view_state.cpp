#include "view_state.h"
#include "engine/frame/tunables.h"
#include <numeric>

namespace canopy::viewer {

static void append(std::vector<float>& v, float x) {
    if (v.size() == StatsHistory::kLength) v.erase(v.begin());
    v.push_back(x);
}

void StatsHistory::push(const FrameStats& stats, double wallMs) {
    size_t before = gpu_.size();
    append(gpu_, float(stats.gpuMs));
    append(wall_, float(wallMs));
    for (auto& s : passes_) {
        double ms = 0.0;
        s.live = false;
        for (auto& p : stats.passes)
            if (p.name == s.name) ms = p.ms, s.live = true;
        append(s.ms, float(ms)); // 0 where a pass did not run this frame
    }
    for (auto& p : stats.passes) {
        bool known = false;
        for (auto& s : passes_) known |= s.name == p.name;
        if (known) continue;
        Series s{p.name, std::vector<float>(before < kLength ? before : kLength - 1, 0.0f)};
        s.ms.push_back(float(p.ms));
        s.live = true;
        passes_.push_back(std::move(s));
    }
}

double StatsHistory::meanWallMs() const {
    return wall_.empty() ? 0.0 : std::accumulate(wall_.begin(), wall_.end(), 0.0) / double(wall_.size());
}

bool sameSettings(const FrameSettings& a, const FrameSettings& b) {
    const Tunables x{a, {}}, y{b, {}};
    for (const Tunable& t : tunableTable())
        if (t.live && t.get(x) != t.get(y)) return false;
    return a.stats == b.stats;
}

} // namespace canopy::viewer
