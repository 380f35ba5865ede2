// Progress of a long job on stderr: a bar with the rate and an ETA redrawn in place when stderr
// is a terminal, else one plain line per step (logs, CI).
#pragma once
#include <chrono>
#include <cstdint>
#include <string>

namespace canopy::cli {

class ProgressBar {
public:
    ProgressBar(uint32_t total, std::string label);
    /// `done` of `total` steps are finished.
    void update(uint32_t done);
    /// Ends the bar's line (terminal); idempotent.
    void finish();
    ~ProgressBar() { finish(); }

    /// "1:05" style, or "12.3 s" under a minute.
    static std::string formatSeconds(double seconds);

private:
    uint32_t total_;
    std::string label_;
    bool terminal_;
    bool open_ = false;
    std::chrono::steady_clock::time_point start_;
};

} // namespace canopy::cli
