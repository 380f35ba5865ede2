// canopy compare A.png B.png [--json] [--diff OUT.png] [--tolerance RMSE] [--threshold T]
// Image error metrics over RGB in [0,1] (alpha ignored). With --tolerance it is a regression
// check: exit 1 when rmse > tolerance. --diff writes |A-B| scaled by kDiffGain. FLIP is LDR-FLIP
// (engine/image/flip.h) of B against A as the reference, at the paper's 67 pixels per degree.
// Linear images (A.hdr B.hdr, or .pfm: `canopy render -o X.hdr`, and the depth and normal AOVs)
// are compared by their relative error (engine/image/linear_image.h): rmse is the relative RMSE,
// the threshold a relative one, and there is no FLIP (it needs a displayed image).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <cstdint>
#include <cstdio>
#include <string>
#include <utility>
#include <nlohmann/json.hpp>
#include "args.h"
#include "commands.h"
#include "engine/core/error.h"
#include "engine/image/flip.h"
#include "engine/image/image.h"
#include "engine/image/linear_image.h"
#include "output_paths.h"

namespace canopy::cli {

// Pixels off by one or two 8-bit code values are normal between devices (float rounding before
// quantisation, sRGB encode order), so by default only larger differences count as "over".
static constexpr double kDefaultThreshold = 2.0 / 255.0;
// Differences worth seeing are often a few code values; x4 makes them visible without a viewer.
static constexpr double kDiffGain = 4.0;

// RGBE keeps about 1/128 of a pixel's largest channel: a file read back differs by up to that.
static constexpr double kDefaultLinearThreshold = 0.01;
// A relative difference of 1/10 shows white.
static constexpr double kLinearDiffGain = 10.0;

// The kind of image `path` is by its extension: linear (.hdr, .pfm) or displayed (.png).
static bool linearByExtension(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    if (ext == ".png") return false;
    if (ext == ".hdr" || ext == ".pfm") return true;
    throw UsageError(path + ": canopy compare reads .png (displayed), .hdr and .pfm (linear) images");
}

static int verdict(bool pass, double rmse, double tolerance) {
    if (pass) return 0;
    std::fflush(stdout);
    std::fprintf(stderr, "canopy compare: rmse %.6f exceeds --tolerance %g\n", rmse, tolerance);
    return 1;
}

static void checkSameSize(const std::string& pathA, uint32_t widthA, uint32_t heightA, const std::string& pathB,
                          uint32_t widthB, uint32_t heightB) {
    if (widthA != widthB || heightA != heightB)
        throw Error(pathA + " (" + std::to_string(widthA) + "x" + std::to_string(heightA) + ") and " + pathB + " (" +
                    std::to_string(widthB) + "x" + std::to_string(heightB) + ") differ in size");
}

// --json: the metrics `j` of either kind, with the --tolerance verdict and the --diff path, on stdout.
static void printJson(nlohmann::json j, const Args& args, bool hasTolerance, double tolerance, bool pass) {
    if (hasTolerance) {
        j["tolerance"] = tolerance;
        j["pass"] = pass;
    }
    if (auto diffPath = args.get("diff")) j["diff"] = *diffPath;
    std::printf("%s\n", j.dump(2).c_str());
}

static int compareLinearFiles(const Args& args, const std::string& pathA, const std::string& pathB, double threshold,
                              bool hasTolerance, double tolerance) {
    ImageF a = readLinearImage(pathA);
    ImageF b = readLinearImage(pathB);
    checkSameSize(pathA, a.width, a.height, pathB, b.width, b.height);
    LinearMetrics m = compareLinear(a, b, threshold);
    bool pass = !hasTolerance || m.relativeRmse <= tolerance;
    if (auto diffPath = args.get("diff")) writePng(*diffPath, linearDifferenceImage(a, b, kLinearDiffGain));
    if (args.has("json")) {
        nlohmann::json j = {
            {"a", pathA},          {"b", pathB},
            {"width", a.width},    {"height", a.height},
            {"linear", true},      {"rmse", m.relativeRmse},
            {"metric", "relative"}, {"relative_floor", kRelativeFloor},
            {"flip", nullptr},     {"max_diff", m.maxRelative},
            {"fraction_over", m.fractionOver}, {"threshold", threshold},
            {"identical", a.data == b.data},
        };
        printJson(std::move(j), args, hasTolerance, tolerance, pass);
    } else {
        std::printf("linear: relative rmse %.6f  max relative %.6f  pixels over %g: %.4f%%%s\n", m.relativeRmse,
                    m.maxRelative, threshold, m.fractionOver * 100.0, a.data == b.data ? "  (identical)" : "");
    }
    return verdict(pass, m.relativeRmse, tolerance);
}

int runCompare(int argc, char** argv) {
    Args args(argc, argv, 2, *toolOptions("compare"));
    if (args.positional().size() != 2)
        throw UsageError("expected two images (canopy compare A B: two .png, or two .hdr/.pfm)");
    const std::string& pathA = args.positional()[0];
    const std::string& pathB = args.positional()[1];
    const bool linear = linearByExtension(pathA);
    if (linear != linearByExtension(pathB))
        throw UsageError(pathA + " and " + pathB + ": one is a linear image (.hdr, .pfm) and one is not; compare two of one kind");
    if (auto diffPath = args.get("diff")) {
        if (imageFormatFor(*diffPath, "--diff") != ImageFormat::Png)
            throw UsageError("--diff " + *diffPath + ": the difference image is a .png");
        checkWritable(*diffPath, "--diff");
    }
    const double threshold = args.has("threshold") ? args.number("threshold") : linear ? kDefaultLinearThreshold : kDefaultThreshold;
    const bool hasTolerance = args.has("tolerance");
    const double tolerance = args.number("tolerance");
    if (linear) return compareLinearFiles(args, pathA, pathB, threshold, hasTolerance, tolerance);

    Image8 a = readPng(pathA);
    Image8 b = readPng(pathB);
    checkSameSize(pathA, a.width, a.height, pathB, b.width, b.height);
    ImageMetrics m = compareImages(a, b, threshold);
    double flipMean = flip(a, b);
    bool pass = !hasTolerance || m.rmse <= tolerance;

    if (auto diffPath = args.get("diff")) writePng(*diffPath, differenceImage(a, b, kDiffGain));

    if (args.has("json")) {
        nlohmann::json j = {
            {"a", pathA},           {"b", pathB},
            {"width", a.width},     {"height", a.height},
            {"rmse", m.rmse},       {"psnr", nullptr},
            {"flip", flipMean},     {"flip_pixels_per_degree", kFlipPixelsPerDegree},
            {"max_diff", m.maxDiff}, {"fraction_over", m.fractionOver},
            {"threshold", threshold}, {"identical", m.rmse == 0.0},
        };
        if (std::isfinite(m.psnr)) j["psnr"] = m.psnr; // JSON has no infinity: identical -> null
        printJson(std::move(j), args, hasTolerance, tolerance, pass);
    } else {
        char psnr[32] = "inf (identical)";
        if (std::isfinite(m.psnr)) std::snprintf(psnr, sizeof psnr, "%.2f dB", m.psnr);
        std::printf("rmse %.6f  psnr %s  flip %.4f  max diff %.4f (%ld/255)  pixels over %.1f/255: %.4f%%\n", m.rmse,
                    psnr, flipMean, m.maxDiff, std::lround(m.maxDiff * 255.0), threshold * 255.0,
                    m.fractionOver * 100.0);
    }
    return verdict(pass, m.rmse, tolerance);
}

} // namespace canopy::cli
