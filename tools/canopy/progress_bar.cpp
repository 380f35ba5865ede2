#include "progress_bar.h"
#include <cmath>
#include <cstdio>
#include <unistd.h>

namespace canopy::cli {

ProgressBar::ProgressBar(uint32_t total, std::string label)
    : total_(total), label_(std::move(label)), terminal_(isatty(fileno(stderr)) != 0),
      start_(std::chrono::steady_clock::now()) {}

std::string ProgressBar::formatSeconds(double s) {
    char buf[32];
    if (!std::isfinite(s) || s < 0.0) return "?";
    if (s < 60.0) std::snprintf(buf, sizeof buf, "%.1f s", s);
    else {
        long t = std::lround(s);
        if (t < 3600) std::snprintf(buf, sizeof buf, "%ld:%02ld", t / 60, t % 60);
        else std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, t / 60 % 60, t % 60);
    }
    return buf;
}

void ProgressBar::update(uint32_t done) {
    double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    double rate = elapsed > 0.0 ? done / elapsed : 0.0;
    double eta = done > 0 ? elapsed * double(total_ - done) / done : NAN;
    double fraction = total_ ? double(done) / total_ : 1.0;
    if (!terminal_) {
        std::fprintf(stderr, "%s: %u/%u (%.0f%%), %.2f/s, ETA %s\n", label_.c_str(), done, total_, fraction * 100.0,
                     rate, formatSeconds(eta).c_str());
        return;
    }
    constexpr int kWidth = 30;
    int filled = int(fraction * kWidth);
    std::string bar(size_t(filled), '#');
    bar.append(size_t(kWidth - filled), '-');
    std::fprintf(stderr, "\r%s [%s] %u/%u %3.0f%% %.2f/s ETA %-8s", label_.c_str(), bar.c_str(), done, total_,
                 fraction * 100.0, rate, done == total_ ? "done" : formatSeconds(eta).c_str());
    std::fflush(stderr);
    open_ = true;
}

void ProgressBar::finish() {
    if (open_) std::fputc('\n', stderr);
    open_ = false;
}

} // namespace canopy::cli
