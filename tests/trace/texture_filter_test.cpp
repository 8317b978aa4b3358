// The tracer's texture filtering: the mip pyramid (glGenerateMipmap's, in linear values), GL's
// minification filters and level choice, the ray cone's level of detail, and, traced, a checker
// of one-texel squares that far away is its average and close up a checker.
#include "trace/texture_filter.h"
#include "vitrum/image.h"
#include "vitrum/tracer.h"

#include "support/test_scenes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace vitrum {
namespace {

constexpr float kNoFootprint = -std::numeric_limits<float>::infinity();

// A `size` × `size` checker of one-texel squares, sRGB codes 0 and 255: linear 0 and 1,
// average 0.5 (sRGB code 188), where averaging the codes would give 128 (linear 0.22).
TextureImage checker(int size) {
    TextureImage image{"checker", size, size,
                       std::vector<std::uint8_t>(static_cast<size_t>(size) * size * 4, 255)};
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x)
            for (int c = 0; c < 3; ++c)
                image.rgba[(static_cast<size_t>(y) * size + x) * 4 + c] = (x + y) % 2 ? 255 : 0;
    return image;
}

Sampler withMin(int minFilter, int wrap = 10497) {
    Sampler s;
    s.minFilter = minFilter;
    s.wrapS = s.wrapT = wrap;
    return s;
}

TEST(TextureFilter, PyramidHalvesDownToOneTexelWithFloorSizes) {
    TextureImage odd{"odd", 5, 3, std::vector<std::uint8_t>(5 * 3 * 4, 128)};
    const MipTexture t = buildMipTexture(odd, {});
    ASSERT_EQ(t.levels.size(), 3u); // 1 + floor(log2 5), as gpu_scene.cpp allocates
    EXPECT_EQ(t.levels[1].width, 2);
    EXPECT_EQ(t.levels[1].height, 1);
    EXPECT_EQ(t.levels[2].width, 1);
    EXPECT_EQ(t.levels[2].height, 1);
    // A uniform image stays uniform at every level.
    for (const MipLevel& level : t.levels)
        for (const glm::vec4& texel : level.texels)
            EXPECT_NEAR(texel.r, decodeSrgb8(128), 1e-6f);
    EXPECT_EQ(buildMipTexture(checker(64), {}).levels.size(), 7u);
}

TEST(TextureFilter, PyramidAveragesLinearValuesNotCodes) {
    const MipTexture t = buildMipTexture(checker(8), {});
    for (size_t k = 1; k < t.levels.size(); ++k)
        for (const glm::vec4& texel : t.levels[k].texels) {
            EXPECT_EQ(encodeSrgb8(texel.r), 188); // linear 0.5, stored as sRGB8
            EXPECT_FLOAT_EQ(texel.a, 1.0f);
        }
    // A 2 × 2 box: level 1 of a 4 × 2 ramp averages its pairs.
    TextureImage ramp{"ramp", 4, 2, std::vector<std::uint8_t>(4 * 2 * 4, 255)};
    const std::uint8_t codes[4] = {0, 100, 200, 255};
    for (int y = 0; y < 2; ++y)
        for (int x = 0; x < 4; ++x)
            ramp.rgba[(y * 4 + x) * 4] = codes[x];
    const MipTexture r = buildMipTexture(ramp, {});
    EXPECT_FLOAT_EQ(r.levels[1].texels[0].r,
                    decodeSrgb8(encodeSrgb8(0.5f * (decodeSrgb8(0) + decodeSrgb8(100)))));
    EXPECT_FLOAT_EQ(r.levels[1].texels[1].r,
                    decodeSrgb8(encodeSrgb8(0.5f * (decodeSrgb8(200) + decodeSrgb8(255)))));
}

TEST(TextureFilter, MinFiltersChooseLevelsAsGlDoes) {
    const TextureImage image = checker(8); // levels 8, 4, 2, 1: level 0 black and white, others 0.5
    const glm::vec2 black(0.5f / 8.0f), white(1.5f / 8.0f, 0.5f / 8.0f); // texel centres
    const float grey = decodeSrgb8(188);
    const MipTexture trilinear = buildMipTexture(image, withMin(9987));
    EXPECT_FLOAT_EQ(sampleTexture(trilinear, black, kNoFootprint).r, 0.0f);
    EXPECT_FLOAT_EQ(sampleTexture(trilinear, white, -1.0f).r, 1.0f);
    EXPECT_FLOAT_EQ(sampleTexture(trilinear, white, 0.0f).r, 1.0f);
    EXPECT_NEAR(sampleTexture(trilinear, white, 0.25f).r, 0.75f + 0.25f * grey, 1e-6f);
    EXPECT_NEAR(sampleTexture(trilinear, black, 0.5f).r, 0.5f * grey, 1e-6f);
    EXPECT_NEAR(sampleTexture(trilinear, black, 2.0f).r, grey, 1e-6f);
    EXPECT_NEAR(sampleTexture(trilinear, black, 40.0f).r, grey, 1e-6f); // beyond the last level
    // No mipmaps: level 0 however small the footprint, bilinear or nearest.
    EXPECT_FLOAT_EQ(sampleTexture(buildMipTexture(image, withMin(9729)), white, 5.0f).r, 1.0f);
    EXPECT_FLOAT_EQ(sampleTexture(buildMipTexture(image, withMin(9728)), black, 5.0f).r, 0.0f);
    // *_MIPMAP_NEAREST: level 0 up to λ = ½ (for NEAREST_MIPMAP_NEAREST with a LINEAR magFilter
    // that is magnification, c = ½), then level ⌈λ + ½⌉ − 1.
    for (int min : {9984, 9985}) {
        const MipTexture t = buildMipTexture(image, withMin(min));
        EXPECT_FLOAT_EQ(sampleTexture(t, white, 0.4f).r, 1.0f) << min;
        EXPECT_FLOAT_EQ(sampleTexture(t, white, 0.5f).r, 1.0f) << min;
        EXPECT_NEAR(sampleTexture(t, white, 0.6f).r, grey, 1e-6f) << min;
    }
    // NEAREST_MIPMAP_LINEAR: nearest texels of two levels, blended.
    const MipTexture nml = buildMipTexture(image, withMin(9986));
    EXPECT_NEAR(sampleTexture(nml, glm::vec2(0.2f / 8.0f), 0.75f).r, 0.75f * grey, 1e-6f);
}

TEST(TextureFilter, WrapModesApplyInEveryLevel) {
    // 4 × 4, left half white, right half black: level 1 is 2 × 2 with the same halves.
    TextureImage halves{"halves", 4, 4, std::vector<std::uint8_t>(4 * 4 * 4, 255)};
    for (int y = 0; y < 4; ++y)
        for (int x = 2; x < 4; ++x)
            for (int c = 0; c < 3; ++c)
                halves.rgba[(y * 4 + x) * 4 + c] = 0;
    // Just left of u = 0, in level 1 (λ = 1, LINEAR_MIPMAP_NEAREST's level 1 at λ ≤ 1.5).
    const glm::vec2 left(-0.01f, 0.5f);
    auto at = [&](int wrap) {
        return sampleTexture(buildMipTexture(halves, withMin(9985, wrap)), left, 1.0f).r;
    };
    EXPECT_NEAR(at(33071), 1.0f, 1e-6f); // clamped to the white edge
    EXPECT_NEAR(at(33648), 1.0f, 1e-6f); // mirrored back onto white
    EXPECT_LT(at(10497), 0.5f);          // repeated from the black right edge
}

TEST(TextureFilter, ConeLodGrowsWithDistanceAndObliquity) {
    const float density = 6.0f; // 64 texels a metre
    EXPECT_FLOAT_EQ(coneLod(density, 1.0f / 64.0f, 1.0f), 0.0f);
    EXPECT_FLOAT_EQ(coneLod(density, 2.0f / 64.0f, 1.0f), 1.0f); // twice as far: one level up
    EXPECT_FLOAT_EQ(coneLod(density, 8.0f / 64.0f, -1.0f), 3.0f);
    EXPECT_FLOAT_EQ(coneLod(density, 1.0f / 64.0f, 0.5f), 1.0f); // 60° off the normal
    EXPECT_NEAR(coneLod(density, 1.0f / 64.0f, 0.125f), 3.0f, 1e-5f);
    EXPECT_LT(coneLod(density, 1.0f / 64.0f, 0.9f), coneLod(density, 1.0f / 64.0f, 0.8f));
    EXPECT_EQ(coneLod(density, 0.0f, 1.0f), kNoFootprint);
    EXPECT_EQ(coneLod(kNoFootprint, 1.0f, 1.0f), kNoFootprint); // no UV area
}

// An unlit 64 × 64 checker of one-texel squares (magFilter NEAREST, so that magnified it stays
// crisp; minFilter LINEAR_MIPMAP_LINEAR) on a 40 m quad, a texel 1/64 m, turned by `tilt`
// degrees about +Y, seen from `distance` on its axis: 64 × 64 pixels,
// 60° field of view, a pixel γ = 0.018 rad.
TraceResult checkerAt(float distance, float tilt = 0.0f) {
    Scene scene;
    scene.source = "checker";
    scene.images.push_back(checker(64));
    Sampler sampler;
    sampler.magFilter = 9728;
    scene.textures.push_back({0, sampler});
    Material m = test::unlitMaterial(glm::vec3(1.0f));
    m.baseColorTexture = 0;
    test::place(scene, "quad", makeQuad(40.0f, 40.0f, 0, 1.0f), m,
                glm::rotate(glm::mat4(1.0f), glm::radians(tilt), glm::vec3(0, 1, 0)));
    EXPECT_TRUE(finalizeScene(scene).ok());
    TraceSettings settings;
    settings.width = settings.height = 64;
    settings.threads = 2;
    Result<TraceResult> r = traceFrame(
        scene, test::lookingAt({0.013f, 0.007f, distance}, {0.013f, 0.007f, 0.0f}, 60.0f),
        settings);
    EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
    return r.ok() ? std::move(r).value() : TraceResult{};
}

// The mean |red − 0.5| (linear) over the central 8 × 8 pixels: 0.5 for a crisp checker, 0 for
// its average.
float contrast(const TraceResult& r) {
    double sum = 0.0;
    for (int y = 28; y < 36; ++y)
        for (int x = 28; x < 36; ++x)
            sum += std::abs(r.colour.pixel(x, y)[0] - 0.5);
    return static_cast<float>(sum / 64.0);
}

TEST(TracerTextures, FarCheckerIsItsAverageAndNearCheckerIsACheckerboard) {
    // Far: 14 m away a pixel's footprint is 16 texels (λ ≈ 4): every pixel the linear average,
    // 0.5 (sRGB 188), where level 0 alone gave black and white at random.
    const Image8 far = toSrgb8(checkerAt(14.0f).colour);
    ASSERT_EQ(far.width, 64);
    int worst = 0;
    for (size_t i = 0; i < far.rgba.size(); i += 4)
        worst = std::max(worst, std::abs(static_cast<int>(far.rgba[i]) - 188));
    EXPECT_LE(worst, 2);
    // Near: 0.2165 m away a texel covers 4 × 4 pixels (λ ≈ −2, magnified): black and white.
    const Image8 near = toSrgb8(checkerAt(0.2165f).colour);
    int dark = 0, light = 0;
    for (size_t i = 0; i < near.rgba.size(); i += 4) {
        dark += near.rgba[i] == 0;
        light += near.rgba[i] == 255;
    }
    EXPECT_EQ(dark + light, 64 * 64);
    EXPECT_GT(dark, 64 * 64 / 3);
    EXPECT_GT(light, 64 * 64 / 3);
}

TEST(TracerTextures, LevelOfDetailGrowsWithDistanceAndObliquity) {
    // Facing the camera the footprint γ d is 0.69 texels at 0.6 m (λ ≈ −0.5: magnified, crisp),
    // 1.15 at 1 m (λ ≈ 0.2: 80 % level 0 bilinear, about 0.1) and 4.6 at 4 m (λ ≈ 2.2: grey).
    const float at06 = contrast(checkerAt(0.6f)), at1 = contrast(checkerAt(1.0f)),
                at4 = contrast(checkerAt(4.0f));
    EXPECT_GT(at06, 0.49f);
    EXPECT_LT(at1, 0.2f);
    EXPECT_GT(at1, 0.04f);
    EXPECT_LT(at4, 0.01f);
    // At 1 m turned 75° (1 / cos θ from 3 to 5 over the central pixels: λ > 1.4): the average;
    // turned 20° (1 / cos θ = 1.06) much as facing.
    EXPECT_LT(contrast(checkerAt(1.0f, 75.0f)), 0.01f);
    EXPECT_GT(contrast(checkerAt(1.0f, 20.0f)), 0.04f);
}

} // namespace
} // namespace vitrum
