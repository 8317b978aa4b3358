#include "vitrum/metrics.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <thread>
#include <vector>

namespace vitrum {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string sizeText(int width, int height) {
    return std::to_string(width) + "x" + std::to_string(height);
}

Status checkSizes(const Image8& a, const Image8& b, const Image8* mask, const ImageNames& names) {
    const ImageSize maskSize = mask ? ImageSize{mask->width, mask->height} : ImageSize{};
    return checkImageSizes({a.width, a.height}, {b.width, b.height}, mask ? &maskSize : nullptr,
                           names);
}

bool inMask(const Image8* mask, int x, int y) { return !mask || mask->pixel(x, y)[0] >= 128; }

// Rec. 709 luma of the sRGB-encoded codes, in [0, 1].
double luma(const std::uint8_t* rgb) {
    return (0.2126 * rgb[0] + 0.7152 * rgb[1] + 0.0722 * rgb[2]) / 255.0;
}

constexpr int kSsimRadius = 5; // the 11 x 11 window
constexpr int kSsimSide = 2 * kSsimRadius + 1;

// Whether each window centre's whole window lies in the mask (and the image): a summed-area
// table of mask pixels, so that each test is four look-ups.
std::vector<bool> windowsInside(const Image8* mask, int width, int height) {
    std::vector<bool> inside(static_cast<size_t>(width) * height, false);
    const size_t stride = static_cast<size_t>(width) + 1;
    std::vector<int> sums(stride * (height + 1), 0);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x)
            sums[(y + 1) * stride + x + 1] = (inMask(mask, x, y) ? 1 : 0) +
                                             sums[y * stride + x + 1] + sums[(y + 1) * stride + x] -
                                             sums[y * stride + x];
    for (int y = kSsimRadius; y < height - kSsimRadius; ++y)
        for (int x = kSsimRadius; x < width - kSsimRadius; ++x) {
            const size_t top = y - kSsimRadius, bottom = y + kSsimRadius + 1;
            const size_t left = x - kSsimRadius, right = x + kSsimRadius + 1;
            const int count = sums[bottom * stride + right] - sums[top * stride + right] -
                              sums[bottom * stride + left] + sums[top * stride + left];
            inside[static_cast<size_t>(y) * width + x] = count == kSsimSide * kSsimSide;
        }
    return inside;
}

// The mean SSIM over the window centres marked in `centres`, and how many there were.
std::pair<double, size_t> meanSsim(const Image8& a, const Image8& b,
                                   const std::vector<bool>& centres) {
    const int width = a.width, height = a.height;
    if (width < kSsimSide || height < kSsimSide)
        return {kNaN, 0};

    // The separable Gaussian window, sigma 1.5 px, weights summing to 1.
    std::array<double, kSsimSide> weights{};
    double total = 0;
    for (int i = 0; i < kSsimSide; ++i) {
        const double d = i - kSsimRadius;
        weights[i] = std::exp(-d * d / (2 * 1.5 * 1.5));
        total += weights[i];
    }
    for (double& w : weights)
        w /= total;

    // Five planes: x, y, x^2, y^2, xy, filtered along rows for the columns whose window fits.
    const size_t pixels = static_cast<size_t>(width) * height;
    std::vector<double> x(pixels), y(pixels);
    for (int py = 0; py < height; ++py)
        for (int px = 0; px < width; ++px) {
            x[static_cast<size_t>(py) * width + px] = luma(a.pixel(px, py));
            y[static_cast<size_t>(py) * width + px] = luma(b.pixel(px, py));
        }
    enum { kX, kY, kXX, kYY, kXY, kPlanes };
    std::vector<std::array<double, kPlanes>> rows(pixels, std::array<double, kPlanes>{});
    for (int py = 0; py < height; ++py)
        for (int px = kSsimRadius; px < width - kSsimRadius; ++px) {
            std::array<double, kPlanes>& sum = rows[static_cast<size_t>(py) * width + px];
            for (int i = 0; i < kSsimSide; ++i) {
                const size_t at = static_cast<size_t>(py) * width + px - kSsimRadius + i;
                const double w = weights[i];
                sum[kX] += w * x[at];
                sum[kY] += w * y[at];
                sum[kXX] += w * x[at] * x[at];
                sum[kYY] += w * y[at] * y[at];
                sum[kXY] += w * x[at] * y[at];
            }
        }

    constexpr double c1 = (0.01 * 1.0) * (0.01 * 1.0), c2 = (0.03 * 1.0) * (0.03 * 1.0);
    double ssimSum = 0;
    size_t count = 0;
    for (int py = kSsimRadius; py < height - kSsimRadius; ++py)
        for (int px = kSsimRadius; px < width - kSsimRadius; ++px) {
            if (!centres[static_cast<size_t>(py) * width + px])
                continue;
            std::array<double, kPlanes> m{};
            for (int i = 0; i < kSsimSide; ++i) {
                const auto& row = rows[static_cast<size_t>(py - kSsimRadius + i) * width + px];
                for (int p = 0; p < kPlanes; ++p)
                    m[p] += weights[i] * row[p];
            }
            const double varX = m[kXX] - m[kX] * m[kX], varY = m[kYY] - m[kY] * m[kY];
            const double covariance = m[kXY] - m[kX] * m[kY];
            ssimSum += ((2 * m[kX] * m[kY] + c1) * (2 * covariance + c2)) /
                       ((m[kX] * m[kX] + m[kY] * m[kY] + c1) * (varX + varY + c2));
            ++count;
        }
    return {count ? ssimSum / count : kNaN, count};
}

// A perceptually ordered map from black to pale yellow (matplotlib's inferno at ninths, its
// first entry made pure black so that "no difference" reads as black).
constexpr std::array<std::array<std::uint8_t, 3>, 9> kHeatColours{{{0, 0, 0},
                                                                   {31, 12, 72},
                                                                   {85, 15, 109},
                                                                   {136, 34, 106},
                                                                   {186, 54, 85},
                                                                   {227, 89, 51},
                                                                   {249, 140, 10},
                                                                   {249, 201, 50},
                                                                   {252, 255, 164}}};

std::array<std::uint8_t, 3> heatColour(int difference) {
    const double t = std::min(difference, kHeatMapFullScale) / double(kHeatMapFullScale) *
                     (kHeatColours.size() - 1);
    const size_t lower = std::min(static_cast<size_t>(t), kHeatColours.size() - 2);
    const double f = t - lower;
    std::array<std::uint8_t, 3> colour{};
    for (int c = 0; c < 3; ++c)
        colour[c] = static_cast<std::uint8_t>(
            std::lround((1 - f) * kHeatColours[lower][c] + f * kHeatColours[lower + 1][c]));
    return colour;
}

// Points as doubles, for the geometric error.
struct Point {
    double x = 0, y = 0, z = 0;

    Point operator-(const Point& o) const { return {x - o.x, y - o.y, z - o.z}; }
    Point operator+(const Point& o) const { return {x + o.x, y + o.y, z + o.z}; }
    Point operator*(double s) const { return {x * s, y * s, z * s}; }
    double dot(const Point& o) const { return x * o.x + y * o.y + z * o.z; }
    double length() const { return std::sqrt(dot(*this)); }
};

// The pixel's point, or false where it has none (NaN or infinite).
bool pointAt(const PointImage& image, int x, int y, Point& point) {
    if (x < 0 || y < 0 || x >= image.width || y >= image.height)
        return false;
    const float* p = image.pixel(x, y);
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
        return false;
    point = {p[0], p[1], p[2]};
    return true;
}

// The finite difference of `truth` at q along (dx, dy), metres a pixel: central where both
// neighbours have points, one-sided where only one has; false where neither has.
bool derivative(const PointImage& truth, int qx, int qy, const Point& atQ, int dx, int dy,
                Point& d) {
    Point ahead, behind;
    const bool hasAhead = pointAt(truth, qx + dx, qy + dy, ahead);
    const bool hasBehind = pointAt(truth, qx - dx, qy - dy, behind);
    if (hasAhead && hasBehind)
        d = (ahead - behind) * 0.5;
    else if (hasAhead)
        d = ahead - atQ;
    else if (hasBehind)
        d = atQ - behind;
    return hasAhead || hasBehind;
}

struct PixelOutcome {
    enum class State : std::uint8_t { Skipped, Unmatched, Measured };
    State state = State::Skipped;
    double error = 0; // pixels, when measured
};

PixelOutcome measurePixel(const PointImage& drawn, const PointImage& truth, int px, int py,
                          int radius) {
    using State = PixelOutcome::State;
    Point target;
    if (!pointAt(drawn, px, py, target))
        return {};

    // The truth pixel whose point is nearest the drawn one, by brute force. Pixels without a
    // point give a NaN or infinite distance, which never compares below `best`.
    int qx = -1, qy = -1;
    double best = std::numeric_limits<double>::infinity();
    const int x0 = std::max(0, px - radius), x1 = std::min(truth.width - 1, px + radius);
    for (int y = std::max(0, py - radius); y <= std::min(truth.height - 1, py + radius); ++y) {
        const float* candidate = truth.pixel(x0, y);
        for (int x = x0; x <= x1; ++x, candidate += 3) {
            const double dx = candidate[0] - target.x, dy = candidate[1] - target.y,
                         dz = candidate[2] - target.z;
            if (const double distance = dx * dx + dy * dy + dz * dz; distance < best) {
                best = distance;
                qx = x;
                qy = y;
            }
        }
    }
    if (qx < 0)
        return {State::Unmatched};

    // One least-squares step on the Jacobian [du dv] of truth at q: minimise
    // |truth(q) + du * s + dv * t - X| over the sub-pixel step (s, t).
    Point atQ, du, dv;
    pointAt(truth, qx, qy, atQ);
    if (!derivative(truth, qx, qy, atQ, 1, 0, du) || !derivative(truth, qx, qy, atQ, 0, 1, dv))
        return {State::Unmatched};
    const double a = du.dot(du), b = du.dot(dv), c = dv.dot(dv);
    const double det = a * c - b * b;
    // det / (a c) is sin^2 of the angle between the columns: near 0, no surface to solve on.
    if (!(det > 1e-6 * a * c))
        return {State::Unmatched};
    const Point residual = target - atQ;
    const double ru = du.dot(residual), rv = dv.dot(residual);
    const double s = std::clamp((c * ru - b * rv) / det, -1.0, 1.0);
    const double t = std::clamp((a * rv - b * ru) / det, -1.0, 1.0);

    const double footprint = std::sqrt(std::max(a, c));
    const double left = (residual - du * s - dv * t).length();
    if (std::sqrt(best) > 2 * footprint || left > 0.5 * footprint)
        return {State::Unmatched};
    return {State::Measured, std::hypot(qx + s - px, qy + t - py)};
}

} // namespace

Status checkImageSizes(ImageSize a, ImageSize b, const ImageSize* mask, const ImageNames& names) {
    if (b.width != a.width || b.height != a.height)
        return Error{names.b + " is " + sizeText(b.width, b.height) + " but " + names.a + " is " +
                     sizeText(a.width, a.height) + ": the images must be the same size"};
    if (mask && (mask->width != a.width || mask->height != a.height))
        return Error{names.mask + ": the mask is " + sizeText(mask->width, mask->height) +
                     " but the images are " + sizeText(a.width, a.height)};
    return {};
}

Result<ImageMetrics> compareImages(const Image8& a, const Image8& b, const Image8* mask,
                                   const ImageNames& names) {
    if (Status sizes = checkSizes(a, b, mask, names); !sizes)
        return sizes.error();
    ImageMetrics metrics;
    double squares = 0, absolutes = 0;
    int largest = 0;
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x) {
            if (!inMask(mask, x, y))
                continue;
            ++metrics.pixels;
            for (int c = 0; c < 3; ++c) {
                const int d = std::abs(int(a.pixel(x, y)[c]) - int(b.pixel(x, y)[c]));
                squares += double(d) * d;
                absolutes += d;
                largest = std::max(largest, d);
            }
        }
    if (metrics.pixels == 0) {
        metrics.psnr = metrics.mse = metrics.meanAbsError = metrics.maxAbsError = kNaN;
    } else {
        const double samples = 3.0 * metrics.pixels;
        metrics.mse = squares / (255.0 * 255.0) / samples;
        metrics.psnr = metrics.mse == 0 ? std::numeric_limits<double>::infinity()
                                        : 10 * std::log10(1 / metrics.mse);
        metrics.meanAbsError = absolutes / samples;
        metrics.maxAbsError = largest;
    }
    const auto [ssim, centres] = meanSsim(a, b, windowsInside(mask, a.width, a.height));
    metrics.ssim = ssim;
    metrics.ssimPixels = centres;
    return metrics;
}

Result<Image8> diffHeatMap(const Image8& a, const Image8& b, const Image8* mask,
                           const ImageNames& names) {
    if (Status sizes = checkSizes(a, b, mask, names); !sizes)
        return sizes.error();
    Image8 heat{a.width, a.height, std::vector<std::uint8_t>(a.rgba.size())};
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x) {
            std::uint8_t* out = heat.pixel(x, y);
            out[3] = 255;
            if (!inMask(mask, x, y)) {
                const auto grey =
                    static_cast<std::uint8_t>(std::lround(0.25 * 255 * luma(a.pixel(x, y))));
                out[0] = out[1] = out[2] = grey;
                continue;
            }
            int largest = 0;
            for (int c = 0; c < 3; ++c)
                largest =
                    std::max(largest, std::abs(int(a.pixel(x, y)[c]) - int(b.pixel(x, y)[c])));
            const std::array<std::uint8_t, 3> colour = heatColour(largest);
            std::copy(colour.begin(), colour.end(), out);
        }
    return heat;
}

std::optional<SettingProblem> findSearchRadiusProblem(int searchRadius) {
    if (searchRadius < 1 || searchRadius > kMaxSearchRadius)
        return SettingProblem{"searchRadius", "search radius", std::to_string(searchRadius),
                              "must be 1 to " + std::to_string(kMaxSearchRadius)};
    return std::nullopt;
}

Result<GeometricError> geometricError(const PointImage& drawn, const PointImage& truth,
                                      const Image8* mask, int searchRadius,
                                      const PointImageNames& names) {
    if (truth.width != drawn.width || truth.height != drawn.height)
        return Error{names.truth + " is " + sizeText(truth.width, truth.height) + " but " +
                     names.drawn + " is " + sizeText(drawn.width, drawn.height) +
                     ": the point images must be the same size"};
    if (mask && (mask->width != drawn.width || mask->height != drawn.height))
        return Error{names.mask + ": the mask is " + sizeText(mask->width, mask->height) +
                     " but the point images are " + sizeText(drawn.width, drawn.height)};
    if (const std::optional<SettingProblem> problem = findSearchRadiusProblem(searchRadius))
        return Error{describe(*problem)};

    // Rows handed out one at a time to every hardware thread.
    std::vector<PixelOutcome> outcomes(static_cast<size_t>(drawn.width) * drawn.height);
    std::atomic<int> nextRow{0};
    auto work = [&] {
        for (int y = nextRow++; y < drawn.height; y = nextRow++)
            for (int x = 0; x < drawn.width; ++x)
                if (inMask(mask, x, y))
                    outcomes[static_cast<size_t>(y) * drawn.width + x] =
                        measurePixel(drawn, truth, x, y, searchRadius);
    };
    const int threads =
        std::max(1, std::min(static_cast<int>(std::thread::hardware_concurrency()), drawn.height));
    std::vector<std::thread> workers;
    for (int i = 1; i < threads; ++i)
        workers.emplace_back(work);
    work();
    for (std::thread& worker : workers)
        worker.join();

    GeometricError result;
    for (int y = 0; y < drawn.height; ++y)
        for (int x = 0; x < drawn.width; ++x)
            result.missing += inMask(mask, x, y) && std::isnan(drawn.pixel(x, y)[0]) &&
                              !std::isnan(truth.pixel(x, y)[0]);
    std::vector<double> errors;
    for (const PixelOutcome& outcome : outcomes) {
        if (outcome.state == PixelOutcome::State::Unmatched)
            ++result.unmatched;
        else if (outcome.state == PixelOutcome::State::Measured)
            errors.push_back(outcome.error);
    }
    result.measured = errors.size();
    if (errors.empty()) {
        result.mean = result.p95 = result.max = kNaN;
        return result;
    }
    std::sort(errors.begin(), errors.end());
    double sum = 0;
    for (double e : errors)
        sum += e;
    result.mean = sum / errors.size();
    const size_t rank = static_cast<size_t>(std::ceil(0.95 * errors.size()));
    result.p95 = errors[std::max<size_t>(rank, 1) - 1];
    result.max = errors.back();
    return result;
}

} // namespace vitrum
