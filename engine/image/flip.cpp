// LDR-FLIP (Andersson et al., HPG 2020; see flip.h), written from the paper's description.
//
// Colour pipeline: sRGB -> linear RGB -> XYZ -> YyCxCz (the opponent space of linearised L*a*b*,
// without its cube root), each channel convolved with the spatial form of its contrast
// sensitivity function (a sum of Gaussians, normalised to sum 1, radius from the widest one),
// back to linear RGB clamped to [0, 1], then to L*a*b* with the Hunt adjustment (a*, b* scaled by
// 0.01 L*), the HyAB distance |dL| + ||(da, db)|| raised to qc, and re-mapped to [0, 1]: errors
// below pc * cmax linearly to [0, pt], the rest linearly to (pt, 1].
// Feature pipeline: the achromatic channel Y / Yn of the unfiltered images, edge (first
// derivative of a Gaussian) and point (second derivative) detectors in x and y, sigma half the
// edge width of 0.082 degrees, positive weights normalised to sum 1 and negative ones to -1;
// dE_f = (max(| |edges_t| - |edges_r| |, | |points_t| - |points_r| |) / sqrt 2)^qf.
// Every filter here is separable, so each 2D convolution is a row pass and a column pass; the
// image border is clamped (the edge pixel repeats). Rows are shared among the host's cores
// (every row is computed alone, so the result does not depend on how many there are).
#include "flip.h"
#include <algorithm>
#include <array>
#include <cmath>
#include <thread>
#include "engine/core/error.h"

namespace canopy {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// f(first, last) over row ranges [first, last) of 0..rows, on up to one thread per core (at
/// least 32 rows each, so that small images stay on the calling thread).
template <class F>
void forRows(uint32_t rows, const F& f) {
    unsigned cores = std::max(1u, std::thread::hardware_concurrency());
    unsigned n = std::min(cores, std::max(1u, rows / 32u));
    if (n <= 1) {
        f(0u, rows);
        return;
    }
    std::vector<std::thread> threads;
    for (unsigned t = 0; t < n; ++t)
        threads.emplace_back([&f, first = uint32_t(uint64_t(rows) * t / n), last = uint32_t(uint64_t(rows) * (t + 1) / n)] {
            f(first, last);
        });
    for (std::thread& t : threads) t.join();
}

using Vec3 = std::array<double, 3>;
using Mat3 = std::array<Vec3, 3>;

// Linear sRGB (D65) to CIE XYZ, IEC 61966-2-1.
constexpr Mat3 kRgbToXyz = {{{0.4124564, 0.3575761, 0.1804375},
                             {0.2126729, 0.7151522, 0.0721750},
                             {0.0193339, 0.1191920, 0.9503041}}};

Vec3 mul(const Mat3& m, const Vec3& v) {
    return {m[0][0] * v[0] + m[0][1] * v[1] + m[0][2] * v[2], m[1][0] * v[0] + m[1][1] * v[1] + m[1][2] * v[2],
            m[2][0] * v[0] + m[2][1] * v[1] + m[2][2] * v[2]};
}

Mat3 inverse(const Mat3& m) {
    double det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                 m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    Mat3 r;
    r[0] = {(m[1][1] * m[2][2] - m[1][2] * m[2][1]) / det, (m[0][2] * m[2][1] - m[0][1] * m[2][2]) / det,
            (m[0][1] * m[1][2] - m[0][2] * m[1][1]) / det};
    r[1] = {(m[1][2] * m[2][0] - m[1][0] * m[2][2]) / det, (m[0][0] * m[2][2] - m[0][2] * m[2][0]) / det,
            (m[0][2] * m[1][0] - m[0][0] * m[1][2]) / det};
    r[2] = {(m[1][0] * m[2][1] - m[1][1] * m[2][0]) / det, (m[0][1] * m[2][0] - m[0][0] * m[2][1]) / det,
            (m[0][0] * m[1][1] - m[0][1] * m[1][0]) / det};
    return r;
}

const Mat3& xyzToRgb() {
    static const Mat3 m = inverse(kRgbToXyz);
    return m;
}

/// The reference white: XYZ of linear RGB (1, 1, 1).
const Vec3& white() {
    static const Vec3 w = mul(kRgbToXyz, {1.0, 1.0, 1.0});
    return w;
}

double srgbToLinear(double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); }

Vec3 xyzToYyCxCz(const Vec3& xyz) {
    const Vec3& w = white();
    double x = xyz[0] / w[0], y = xyz[1] / w[1], z = xyz[2] / w[2];
    return {116.0 * y - 16.0, 500.0 * (x - y), 200.0 * (y - z)};
}

Vec3 yyCxCzToXyz(const Vec3& v) {
    const Vec3& w = white();
    double y = (v[0] + 16.0) / 116.0;
    return {(v[1] / 500.0 + y) * w[0], y * w[1], (y - v[2] / 200.0) * w[2]};
}

double labF(double t) {
    constexpr double delta = 6.0 / 29.0;
    return t > delta * delta * delta ? std::cbrt(t) : t / (3.0 * delta * delta) + 4.0 / 29.0;
}

/// CIE L*a*b* of linear RGB, with the Hunt adjustment (a*, b* scaled by 0.01 L*).
Vec3 huntLab(const Vec3& rgb) {
    Vec3 xyz = mul(kRgbToXyz, rgb);
    const Vec3& w = white();
    double fx = labF(xyz[0] / w[0]), fy = labF(xyz[1] / w[1]), fz = labF(xyz[2] / w[2]);
    double l = 116.0 * fy - 16.0;
    return {l, 0.01 * l * 500.0 * (fx - fy), 0.01 * l * 200.0 * (fy - fz)};
}

double hyab(const Vec3& a, const Vec3& b) {
    return std::abs(a[0] - b[0]) + std::hypot(a[1] - b[1], a[2] - b[2]);
}

// ---- Separable convolution, border clamped ----------------------------------------------------

/// A 1D kernel of taps -radius..radius.
struct Kernel {
    int radius = 0;
    std::vector<float> taps; // 2 * radius + 1
};

struct Plane {
    uint32_t w = 0, h = 0;
    std::vector<float> v;
    Plane(uint32_t width, uint32_t height) : w(width), h(height), v(size_t(width) * height, 0.0f) {}
    float* row(uint32_t y) { return v.data() + size_t(y) * w; }
    const float* row(uint32_t y) const { return v.data() + size_t(y) * w; }
};

Plane convolveRows(const Plane& in, const Kernel& k) {
    Plane out(in.w, in.h);
    const int w = int(in.w), r = k.radius;
    forRows(in.h, [&](uint32_t first, uint32_t last) {
        std::vector<float> padded(size_t(w + 2 * r));
        for (uint32_t y = first; y < last; ++y) {
            const float* src = in.row(y);
            for (int x = 0; x < w + 2 * r; ++x) padded[size_t(x)] = src[std::clamp(x - r, 0, w - 1)];
            float* dst = out.row(y); // zero; tap by tap over the row, so that the compiler vectorises it
            for (int t = 0; t <= 2 * r; ++t) {
                const float weight = k.taps[size_t(t)];
                const float* p = padded.data() + t;
                for (int x = 0; x < w; ++x) dst[x] += weight * p[x];
            }
        }
    });
    return out;
}

Plane convolveColumns(const Plane& in, const Kernel& k) {
    Plane out(in.w, in.h);
    const int h = int(in.h), r = k.radius;
    forRows(in.h, [&](uint32_t first, uint32_t last) {
        for (int y = int(first); y < int(last); ++y) {
            float* dst = out.row(uint32_t(y));
            for (int t = -r; t <= r; ++t) {
                const float weight = k.taps[size_t(t + r)];
                const float* src = in.row(uint32_t(std::clamp(y + t, 0, h - 1)));
                for (uint32_t x = 0; x < in.w; ++x) dst[x] += weight * src[x];
            }
        }
    });
    return out;
}

Plane separable(const Plane& in, const Kernel& rows, const Kernel& columns) {
    return convolveColumns(convolveRows(in, rows), columns);
}

// ---- The contrast sensitivity filters ----------------------------------------------------------

/// The paper's CSF of one channel in the frequency domain, a1 exp(-b1 f^2) + a2 exp(-b2 f^2)
/// (f in cycles per degree); in the spatial domain each term is a1 sqrt(pi / b1) exp(-pi^2 x^2 / b1)
/// (x in degrees).
struct Csf {
    double a1, b1, a2, b2;
};
constexpr Csf kCsfAchromatic = {1.0, 0.0047, 0.0, 1e-5};
constexpr Csf kCsfRedGreen = {1.0, 0.0053, 0.0, 1e-5};
constexpr Csf kCsfBlueYellow = {34.1, 0.04, 13.5, 0.025};

/// The filter radius of every channel, from the widest Gaussian of the three: 3 standard
/// deviations, sigma = sqrt(b / (2 pi^2)) degrees.
int csfRadius(double ppd) {
    double bMax = std::max({kCsfAchromatic.b1, kCsfAchromatic.b2, kCsfRedGreen.b1, kCsfRedGreen.b2,
                            kCsfBlueYellow.b1, kCsfBlueYellow.b2});
    return int(std::ceil(3.0 * std::sqrt(bMax / (2.0 * kPi * kPi)) * ppd));
}

/// One channel filtered by its CSF: the sum of the separable Gaussian terms, the whole 2D filter
/// normalised to sum 1.
Plane filterCsf(const Plane& in, const Csf& csf, double ppd) {
    const int r = csfRadius(ppd);
    const double dx = 1.0 / ppd;
    struct Term {
        double weight;
        Kernel kernel;
    };
    std::vector<Term> terms;
    double total = 0.0;
    for (auto [a, b] : {std::pair{csf.a1, csf.b1}, std::pair{csf.a2, csf.b2}}) {
        if (a == 0.0) continue;
        Term t{a * std::sqrt(kPi / b), {r, {}}};
        double sum1d = 0.0;
        for (int x = -r; x <= r; ++x) {
            double e = std::exp(-kPi * kPi * (x * dx) * (x * dx) / b);
            t.kernel.taps.push_back(float(e));
            sum1d += e;
        }
        total += t.weight * sum1d * sum1d; // the term's 2D sum
        terms.push_back(std::move(t));
    }
    Plane out(in.w, in.h);
    for (const Term& t : terms) {
        Plane part = separable(in, t.kernel, t.kernel);
        const float scale = float(t.weight / total);
        for (size_t i = 0; i < out.v.size(); ++i) out.v[i] += scale * part.v[i];
    }
    return out;
}

// ---- The feature detectors ---------------------------------------------------------------------

struct FeatureKernels {
    Kernel gauss;  ///< exp(-x^2 / 2 sigma^2), normalised to sum 1 (the detectors' other axis)
    Kernel edge;   ///< -x exp(...), positive taps summing to 1, negative ones to -1
    Kernel point;  ///< (x^2 / sigma^2 - 1) exp(...), likewise
};

/// Positive taps scaled to sum 1, negative ones to sum -1 (the paper's normalisation; the 2D
/// filter is this times the normalised Gaussian of the other axis, so its taps sum the same way).
void normaliseSigned(std::vector<double>& taps) {
    double pos = 0.0, neg = 0.0;
    for (double t : taps) (t > 0.0 ? pos : neg) += t;
    for (double& t : taps) t = t > 0.0 ? t / pos : (t < 0.0 ? t / -neg : 0.0);
}

FeatureKernels featureKernels(double ppd) {
    const double sigma = 0.5 * FlipConstants::edgeWidth * ppd;
    const int r = int(std::ceil(3.0 * sigma));
    std::vector<double> g, e, p;
    double gSum = 0.0;
    for (int x = -r; x <= r; ++x) {
        double gx = std::exp(-double(x * x) / (2.0 * sigma * sigma));
        g.push_back(gx);
        gSum += gx;
        e.push_back(-double(x) * gx);
        p.push_back((double(x * x) / (sigma * sigma) - 1.0) * gx);
    }
    normaliseSigned(e);
    normaliseSigned(p);
    FeatureKernels k;
    for (Kernel* kk : {&k.gauss, &k.edge, &k.point}) kk->radius = r;
    for (size_t i = 0; i < g.size(); ++i) {
        k.gauss.taps.push_back(float(g[i] / gSum));
        k.edge.taps.push_back(float(e[i]));
        k.point.taps.push_back(float(p[i]));
    }
    return k;
}

/// |edge| and |point| responses (each the length of its x and y responses) of an achromatic plane.
std::pair<Plane, Plane> features(const Plane& y, const FeatureKernels& k) {
    Plane rowsGauss = convolveRows(y, k.gauss), rowsEdge = convolveRows(y, k.edge), rowsPoint = convolveRows(y, k.point);
    Plane edgeX = convolveColumns(rowsEdge, k.gauss), edgeY = convolveColumns(rowsGauss, k.edge);
    Plane pointX = convolveColumns(rowsPoint, k.gauss), pointY = convolveColumns(rowsGauss, k.point);
    Plane edges(y.w, y.h), points(y.w, y.h);
    for (size_t i = 0; i < y.v.size(); ++i) {
        edges.v[i] = std::hypot(edgeX.v[i], edgeY.v[i]);
        points.v[i] = std::hypot(pointX.v[i], pointY.v[i]);
    }
    return {std::move(edges), std::move(points)};
}

/// The three YyCxCz planes and the achromatic plane Y / Yn of an 8-bit sRGB image.
struct Opponent {
    std::array<Plane, 3> yycxcz;
    Plane luminance;
};

Opponent toOpponent(const Image8& image) {
    Opponent o{{Plane(image.width, image.height), Plane(image.width, image.height), Plane(image.width, image.height)},
               Plane(image.width, image.height)};
    std::array<double, 256> linear;
    for (int i = 0; i < 256; ++i) linear[size_t(i)] = srgbToLinear(double(i) / 255.0);
    forRows(image.height, [&](uint32_t first, uint32_t last) {
        for (size_t p = size_t(first) * image.width; p < size_t(last) * image.width; ++p) {
            Vec3 rgb = {linear[image.rgba[p * 4]], linear[image.rgba[p * 4 + 1]], linear[image.rgba[p * 4 + 2]]};
            Vec3 v = xyzToYyCxCz(mul(kRgbToXyz, rgb));
            for (int c = 0; c < 3; ++c) o.yycxcz[size_t(c)].v[p] = float(v[size_t(c)]);
            o.luminance.v[p] = float((v[0] + 16.0) / 116.0);
        }
    });
    return o;
}

/// The Hunt-adjusted L*a*b* of every pixel after the CSFs (filtered YyCxCz back to linear RGB,
/// clamped to [0, 1]).
std::vector<Vec3> filteredLab(const Opponent& o, double ppd) {
    Plane yy = filterCsf(o.yycxcz[0], kCsfAchromatic, ppd);
    Plane cx = filterCsf(o.yycxcz[1], kCsfRedGreen, ppd);
    Plane cz = filterCsf(o.yycxcz[2], kCsfBlueYellow, ppd);
    std::vector<Vec3> lab(yy.v.size());
    const Mat3& toRgb = xyzToRgb();
    forRows(yy.h, [&](uint32_t first, uint32_t last) {
        for (size_t p = size_t(first) * yy.w; p < size_t(last) * yy.w; ++p) {
            Vec3 rgb = mul(toRgb, yyCxCzToXyz({yy.v[p], cx.v[p], cz.v[p]}));
            for (double& c : rgb) c = std::clamp(c, 0.0, 1.0);
            lab[p] = huntLab(rgb);
        }
    });
    return lab;
}

} // namespace

double flipMaxColourError() {
    return std::pow(hyab(huntLab({0.0, 1.0, 0.0}), huntLab({0.0, 0.0, 1.0})), FlipConstants::qc);
}

FlipMaps flipMaps(const Image8& reference, const Image8& test, double ppd) {
    if (reference.width != test.width || reference.height != test.height)
        throw Error("FLIP: image sizes differ: " + std::to_string(reference.width) + "x" +
                    std::to_string(reference.height) + " vs " + std::to_string(test.width) + "x" +
                    std::to_string(test.height));
    const size_t pixels = size_t(reference.width) * reference.height;
    if (pixels == 0) throw Error("FLIP: empty image");
    if (!(ppd > 0.0)) throw Error("FLIP: pixels per degree must be > 0");
    Opponent ref = toOpponent(reference), tst = toOpponent(test);

    FlipMaps m;
    m.width = reference.width;
    m.height = reference.height;
    m.colour.resize(pixels);
    m.feature.resize(pixels);
    m.error.resize(pixels);

    std::vector<Vec3> labRef = filteredLab(ref, ppd), labTest = filteredLab(tst, ppd);
    const double cmax = flipMaxColourError(), pccmax = FlipConstants::pc * cmax, pt = FlipConstants::pt;
    FeatureKernels k = featureKernels(ppd);
    // Named references, not structured bindings: clang 14 cannot capture those in a lambda.
    const std::pair<Plane, Plane> featuresRef = features(ref.luminance, k), featuresTest = features(tst.luminance, k);
    const Plane &edgesRef = featuresRef.first, &pointsRef = featuresRef.second;
    const Plane &edgesTest = featuresTest.first, &pointsTest = featuresTest.second;
    const uint32_t w = m.width;
    forRows(m.height, [&](uint32_t first, uint32_t last) {
        for (size_t p = size_t(first) * w; p < size_t(last) * w; ++p) {
            double d = std::pow(hyab(labRef[p], labTest[p]), FlipConstants::qc);
            m.colour[p] = float(d < pccmax ? pt / pccmax * d : pt + (d - pccmax) / (cmax - pccmax) * (1.0 - pt));
            double de = std::abs(double(edgesTest.v[p]) - double(edgesRef.v[p]));
            double dp = std::abs(double(pointsTest.v[p]) - double(pointsRef.v[p]));
            double f = std::pow(std::max(de, dp) / std::sqrt(2.0), FlipConstants::qf);
            m.feature[p] = float(f);
            m.error[p] = float(std::pow(double(m.colour[p]), 1.0 - f));
        }
    });
    double sum = 0.0;
    for (float e : m.error) sum += double(e);
    m.mean = sum / double(pixels);
    return m;
}

double flip(const Image8& reference, const Image8& test, double ppd) { return flipMaps(reference, test, ppd).mean; }

Image8 flipErrorImage(const FlipMaps& maps) {
    Image8 out{maps.width, maps.height, std::vector<uint8_t>(maps.error.size() * 4)};
    for (size_t p = 0; p < maps.error.size(); ++p) {
        double e = std::clamp(double(maps.error[p]), 0.0, 1.0);
        // black -> red -> yellow -> white in thirds
        double r = std::clamp(3.0 * e, 0.0, 1.0), g = std::clamp(3.0 * e - 1.0, 0.0, 1.0),
               b = std::clamp(3.0 * e - 2.0, 0.0, 1.0);
        out.rgba[p * 4 + 0] = uint8_t(std::lround(r * 255.0));
        out.rgba[p * 4 + 1] = uint8_t(std::lround(g * 255.0));
        out.rgba[p * 4 + 2] = uint8_t(std::lround(b * 255.0));
        out.rgba[p * 4 + 3] = 255;
    }
    return out;
}

} // namespace canopy
