#include "trace/texture_filter.h"

#include "vitrum/image.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vitrum {
namespace {

// glTF sampler codes (GL enums).
constexpr int kNearest = 9728;
constexpr int kLinear = 9729;
constexpr int kNearestMipmapNearest = 9984;
constexpr int kLinearMipmapNearest = 9985;
constexpr int kNearestMipmapLinear = 9986;
constexpr int kLinearMipmapLinear = 9987;
constexpr int kClampToEdge = 33071;
constexpr int kMirroredRepeat = 33648;

int wrap(int i, int n, int mode) {
    if (mode == kClampToEdge)
        return std::clamp(i, 0, n - 1);
    if (mode == kMirroredRepeat) {
        const int m = ((i % (2 * n)) + 2 * n) % (2 * n);
        return m < n ? m : 2 * n - 1 - m;
    }
    return ((i % n) + n) % n;
}

// Texel coordinates beyond ±2^30 would overflow the integer wrap; far beyond any real UV.
int toIndex(float f) { return static_cast<int>(std::clamp(f, -1073741824.0f, 1073741824.0f)); }

const glm::vec4& texel(const MipLevel& level, int x, int y, int wrapS, int wrapT) {
    return level.texels[static_cast<size_t>(wrap(y, level.height, wrapT)) * level.width +
                        wrap(x, level.width, wrapS)];
}

glm::vec4 nearest(const MipLevel& level, glm::vec2 uv, int wrapS, int wrapT) {
    return texel(level, toIndex(std::floor(uv.x * level.width)),
                 toIndex(std::floor(uv.y * level.height)), wrapS, wrapT);
}

// GL's bilinear filter at continuous texel coordinates (x, y) (texel i's centre at i + 0.5).
glm::vec4 bilinearAt(const MipLevel& level, float x, float y, int wrapS, int wrapT) {
    const float fx0 = std::floor(x - 0.5f), fy0 = std::floor(y - 0.5f);
    const float fx = x - 0.5f - fx0, fy = y - 0.5f - fy0;
    const int x0 = toIndex(fx0), y0 = toIndex(fy0);
    return glm::mix(
        glm::mix(texel(level, x0, y0, wrapS, wrapT), texel(level, x0 + 1, y0, wrapS, wrapT), fx),
        glm::mix(texel(level, x0, y0 + 1, wrapS, wrapT), texel(level, x0 + 1, y0 + 1, wrapS, wrapT),
                 fx),
        fy);
}

glm::vec4 filtered(const MipLevel& level, glm::vec2 uv, bool linear, const Sampler& s) {
    return linear ? bilinearAt(level, uv.x * level.width, uv.y * level.height, s.wrapS, s.wrapT)
                  : nearest(level, uv, s.wrapS, s.wrapT);
}

float quantized(float linear) { return decodeSrgb8(encodeSrgb8(linear)); }

} // namespace

MipTexture buildMipTexture(const TextureImage& image, const Sampler& sampler) {
    MipTexture texture;
    texture.sampler = sampler;
    MipLevel& base = texture.levels.emplace_back();
    base.width = image.width;
    base.height = image.height;
    base.texels.resize(static_cast<size_t>(image.width) * image.height);
    for (size_t k = 0; k < base.texels.size(); ++k)
        base.texels[k] =
            glm::vec4(decodeSrgb8(image.rgba[4 * k]), decodeSrgb8(image.rgba[4 * k + 1]),
                      decodeSrgb8(image.rgba[4 * k + 2]), image.rgba[4 * k + 3] / 255.0f);
    // As many levels as gpu_scene.cpp allocates: 1 + floor(log2(max(w, h))).
    while (texture.levels.back().width > 1 || texture.levels.back().height > 1) {
        const MipLevel& above = texture.levels.back();
        MipLevel next;
        next.width = std::max(1, above.width / 2);
        next.height = std::max(1, above.height / 2);
        next.texels.resize(static_cast<size_t>(next.width) * next.height);
        const float sx = static_cast<float>(above.width) / next.width;
        const float sy = static_cast<float>(above.height) / next.height;
        for (int y = 0; y < next.height; ++y)
            for (int x = 0; x < next.width; ++x) {
                const glm::vec4 v =
                    bilinearAt(above, (x + 0.5f) * sx, (y + 0.5f) * sy, kClampToEdge, kClampToEdge);
                next.texels[static_cast<size_t>(y) * next.width + x] =
                    glm::vec4(quantized(v.r), quantized(v.g), quantized(v.b),
                              std::round(std::clamp(v.a, 0.0f, 1.0f) * 255.0f) / 255.0f);
            }
        texture.levels.push_back(std::move(next));
    }
    return texture;
}

float coneLod(float texelDensityLog2, float coneWidth, float cosTheta) {
    if (!(coneWidth > 0.0f) || !std::isfinite(texelDensityLog2))
        return -std::numeric_limits<float>::infinity();
    return texelDensityLog2 + std::log2(coneWidth) - std::log2(std::max(std::abs(cosTheta), 1e-6f));
}

glm::vec4 sampleTexture(const MipTexture& texture, glm::vec2 uv, float lod) {
    const Sampler& s = texture.sampler;
    const int min = s.minFilter;
    const bool nearestMipmaps = min == kNearestMipmapNearest || min == kNearestMipmapLinear;
    const float c = s.magFilter == kLinear && nearestMipmaps ? 0.5f : 0.0f;
    const MipLevel& base = texture.levels.front();
    if (!(lod > c)) // magnification (and NaN, which no footprint gives)
        return filtered(base, uv, s.magFilter != kNearest, s);
    if (min == kNearest || min == kLinear)
        return filtered(base, uv, min == kLinear, s);
    const bool linearTexels = min == kLinearMipmapNearest || min == kLinearMipmapLinear;
    const int q = static_cast<int>(texture.levels.size()) - 1;
    if (min == kNearestMipmapNearest || min == kLinearMipmapNearest) {
        // GL: d = base for λ ≤ ½, else ⌈λ + ½⌉ − 1, at most q.
        const int d =
            lod <= 0.5f
                ? 0
                : static_cast<int>(std::min(std::ceil(lod + 0.5f) - 1.0f, static_cast<float>(q)));
        return filtered(texture.levels[d], uv, linearTexels, s);
    }
    // NEAREST_MIPMAP_LINEAR and LINEAR_MIPMAP_LINEAR (glTF's default).
    if (lod >= static_cast<float>(q))
        return filtered(texture.levels[q], uv, linearTexels, s);
    const int d = static_cast<int>(std::floor(lod));
    const float f = lod - static_cast<float>(d);
    return glm::mix(filtered(texture.levels[d], uv, linearTexels, s),
                    filtered(texture.levels[d + 1], uv, linearTexels, s), f);
}

} // namespace vitrum
