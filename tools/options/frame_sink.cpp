#include "frame_sink.h"
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <sys/wait.h>
#include <unistd.h>
#include "engine/core/error.h"

namespace canopy::cli {
namespace fs = std::filesystem;

static const char* kVideoExtensions[] = {".mp4", ".mkv", ".webm", ".mov", ".avi", ".gif"};

bool isVideoPath(const std::string& out) {
    if (out.empty() || out.back() == '/') return false;
    std::string ext = fs::path(out).extension().string();
    for (const char* v : kVideoExtensions)
        if (ext == v) return true;
    return false;
}

std::string frameFileName(uint32_t k) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "frame_%05u.png", k);
    return buf;
}

std::string findFfmpeg() {
    if (const char* env = std::getenv("CANOPY_FFMPEG"); env && *env)
        return access(env, X_OK) == 0 ? env : "";
    const char* path = std::getenv("PATH");
    std::string dirs = path ? path : "/usr/bin:/bin";
    size_t start = 0;
    while (start <= dirs.size()) {
        size_t end = dirs.find(':', start);
        if (end == std::string::npos) end = dirs.size();
        std::string dir = dirs.substr(start, end - start);
        std::string candidate = (dir.empty() ? "." : dir) + "/ffmpeg";
        if (access(candidate.c_str(), X_OK) == 0) return candidate;
        start = end + 1;
    }
    return "";
}

static std::string shellQuote(const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

FrameSink openFrameSink(const std::string& out, uint32_t width, uint32_t height, double fps) {
    FrameSink sink;
    sink.width = width;
    sink.height = height;
    if (out.empty()) throw Error("option -o: empty path");
    if (!isVideoPath(out)) {
        std::string ext = fs::path(out).extension().string();
        if (out.back() != '/' && !ext.empty() && !fs::is_directory(out))
            throw Error("-o " + out + ": neither a folder (DIR/) nor a video (.mp4, .mkv, .webm, .mov, .avi, .gif)");
        std::error_code ec;
        fs::create_directories(out, ec);
        if (ec || !fs::is_directory(out)) throw Error("-o " + out + ": cannot make the folder (" + ec.message() + ")");
        sink.path = out.back() == '/' ? out : out + "/";
        return sink;
    }
    std::string ffmpeg = findFfmpeg();
    if (ffmpeg.empty())
        throw Error("-o " + out + ": ffmpeg is not installed (apt-get install ffmpeg), or write PNG frames with -o DIR/");
    fs::path parent = fs::path(out).parent_path();
    if (!parent.empty() && !fs::is_directory(parent)) throw Error("-o " + out + ": no folder " + parent.string());
    char size[64], rate[64];
    std::snprintf(size, sizeof size, "%ux%u", width, height);
    std::snprintf(rate, sizeof rate, "%.17g", fps);
    // yuv420p (what players expect) needs even sizes: pad by a pixel where odd.
    std::string cmd = shellQuote(ffmpeg) + " -hide_banner -loglevel error -y -f rawvideo -pix_fmt rgba -s " + size +
                      " -r " + rate + " -i - -vf 'pad=ceil(iw/2)*2:ceil(ih/2)*2' -pix_fmt yuv420p " + shellQuote(out);
    std::signal(SIGPIPE, SIG_IGN); // an ffmpeg that quits makes fwrite fail, not the process die
    sink.pipe = popen(cmd.c_str(), "w");
    if (!sink.pipe) throw Error("-o " + out + ": cannot start " + ffmpeg);
    sink.video = true;
    sink.path = out;
    return sink;
}

void writeFrame(FrameSink& sink, const Image8& image) {
    if (sink.video) {
        if (image.width != sink.width || image.height != sink.height)
            throw Error(sink.path + ": frame " + std::to_string(sink.written) + " is " + std::to_string(image.width) + "x" +
                        std::to_string(image.height) + ", the video " + std::to_string(sink.width) + "x" +
                        std::to_string(sink.height));
        if (std::fwrite(image.rgba.data(), 1, image.rgba.size(), sink.pipe) != image.rgba.size())
            throw Error(sink.path + ": ffmpeg stopped reading frames (its message is above)");
    } else {
        writePng(sink.path + frameFileName(sink.written), image);
    }
    sink.written++;
}

void closeFrameSink(FrameSink& sink) {
    if (!sink.pipe) return;
    int status = pclose(sink.pipe);
    sink.pipe = nullptr;
    if (status == -1 || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
        throw Error(sink.path + ": ffmpeg failed (exit status " +
                    std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ")");
}

void abandonFrameSink(FrameSink& sink) {
    if (sink.pipe) pclose(sink.pipe);
    sink.pipe = nullptr;
}

} // namespace canopy::cli
