// The image cache against fresh images: a kept image stands in only within its promised error,
// and what it shows stays within that error of what a fresh image shows.
#include "gl/gl_environment.h"
#include "support/test_scenes.h"
#include "vitrum/frame_plan.h"
#include "vitrum/metrics.h"
#include "vitrum/renderer.h"
#include "vitrum/scene_io.h"

namespace vitrum {
namespace {

using test::lookingAt;
using test::place;
using test::translation;

constexpr int kSize = 128;

// A 1 m mirror on z = -2 facing the camera; a textured-looking backdrop of stripes behind the
// camera (z = +1) that the mirror shows, so that a shifted reflection moves visible edges.
Scene mirrorAndBackdrop() {
    Scene scene;
    scene.source = "mirror and backdrop";
    place(scene, "mirror", makeQuad(1.0f, 1.0f, 0), test::mirrorMaterial(),
          translation({0, 0, -2}));
    for (int i = 0; i < 8; ++i)
        place(scene, "stripe" + std::to_string(i), makeQuad(0.25f, 4.0f, 0),
              test::unlitMaterial(i % 2 ? glm::vec3(1, 0, 0) : glm::vec3(0, 0, 1)),
              glm::rotate(translation({-1.0f + 0.25f * i, 0, 1 + 0.01f * (i % 3)}),
                          glm::radians(180.0f), glm::vec3(0, 1, 0)));
    (void)finalizeScene(scene);
    return scene;
}

RenderSettings cached(bool cache) {
    RenderSettings s = test::sized(kSize, kSize);
    s.writePoints = true;
    s.portalResolution = 512; // 8 texels a pixel: points read texel by texel are exact enough
    s.cache = cache;
    s.cacheMaxErrorPixels = 0.5f;
    return s;
}

TEST(ImageCache, AKeptImageShowsPointsWithinItsPromisedErrorOfAFreshOne) {
    const Scene scene = mirrorAndBackdrop();
    Result<std::unique_ptr<Renderer>> withCache = Renderer::create(scene);
    Result<std::unique_ptr<Renderer>> fresh = Renderer::create(scene);
    ASSERT_TRUE(withCache && fresh);
    // A 90° view at 128 pixels: 64 pixels per unit of tangent; the mirror 2 m away. An eye
    // moved by 12 mm moves what the reflection shows by at most 64 * 0.012 / 2 = 0.38 px.
    const Camera first = lookingAt({0, 0, 0}, {0, 0, -1}, 90.0f);
    const Camera near = lookingAt({0.012f, 0, 0}, {0.012f, 0, -1}, 90.0f);
    const Camera far = lookingAt({0.05f, 0, 0}, {0.05f, 0, -1}, 90.0f);
    Result<FrameStats> made = (*withCache)->renderFrame(first, cached(true));
    ASSERT_TRUE(made) << made.error().message;
    EXPECT_EQ(made->cacheHits, 0u);
    EXPECT_EQ(made->cacheMisses, 1u);
    EXPECT_EQ(made->cacheImages, 1u);

    Result<FrameStats> reused = (*withCache)->renderFrame(near, cached(true));
    ASSERT_TRUE(reused);
    EXPECT_EQ(reused->cacheHits, 1u);
    Result<FramePoints> keptPoints = (*withCache)->readPoints();
    ASSERT_TRUE((*fresh)->renderFrame(near, cached(false)));
    Result<FramePoints> freshPoints = (*fresh)->readPoints();
    ASSERT_TRUE(keptPoints && freshPoints);
    EXPECT_NO_GL_ERROR();
    Result<GeometricError> error =
        geometricError(keptPoints->points, freshPoints->points, &freshPoints->mask, 8);
    ASSERT_TRUE(error) << error.error().message;
    ASSERT_GT(error->measured, 700u);  // of the mirror's 32 x 32 pixels
    EXPECT_LE(error->max, 0.38 + 0.1); // the bound, and a sixteenth of a pixel of texel
    EXPECT_GT(error->mean, 0.05);      // it did stand in: the fresh image differs

    // 50 mm: 1.6 px over the bound: drawn fresh, and kept beside the first.
    Result<FrameStats> redrawn = (*withCache)->renderFrame(far, cached(true));
    ASSERT_TRUE(redrawn);
    EXPECT_EQ(redrawn->cacheHits, 0u);
    EXPECT_EQ(redrawn->cacheMisses, 1u);
    EXPECT_EQ(redrawn->cacheImages, 2u);
}

TEST(ImageCache, AKeptImageGivingWayToAFreshOneFadesOutOverTheFadeTime) {
    const Scene scene = mirrorAndBackdrop();
    Result<std::unique_ptr<Renderer>> renderer = Renderer::create(scene);
    ASSERT_TRUE(renderer);
    RenderSettings s = test::sized(kSize, kSize);
    s.cache = true;
    s.fadeSeconds = 1.0f;
    const Camera a = lookingAt({0, 0, 0}, {0, 0, -1}, 90.0f);
    const Camera b = lookingAt({0.2f, 0, 0}, {0.2f, 0, -1}, 90.0f); // far past the bound
    auto frameAt = [&](const Camera& camera, double time) {
        s.time = time;
        EXPECT_TRUE((*renderer)->renderFrame(camera, s));
        return (*renderer)->readFrame();
    };
    (void)frameAt(a, 0.0);                     // drawn and kept
    (void)frameAt(a, 0.1);                     // the kept image stands in
    const LinearImage start = frameAt(b, 0.2); // drawn fresh: the kept one still at weight 1
    const LinearImage half = frameAt(b, 0.7);  // half a fade later
    const LinearImage end = frameAt(b, 1.3);   // the fade is over
    EXPECT_NO_GL_ERROR();
    // Over the mirror (the middle 32 x 32 pixels) the half-way frame is the mean of the two.
    double largest = 0.0, moved = 0.0;
    for (int y = kSize / 2 - 12; y < kSize / 2 + 12; ++y)
        for (int x = kSize / 2 - 12; x < kSize / 2 + 12; ++x)
            for (int c = 0; c < 3; ++c) {
                const size_t i = (static_cast<size_t>(y) * kSize + x) * 4 + c;
                largest =
                    std::max(largest, static_cast<double>(std::abs(
                                          half.rgba[i] - 0.5f * (start.rgba[i] + end.rgba[i]))));
                moved = std::max(moved, static_cast<double>(std::abs(start.rgba[i] - end.rgba[i])));
            }
    EXPECT_GT(moved, 0.5); // stripes moved: there was something to fade
    EXPECT_LT(largest, 2e-3);
}

TEST(ImageCache, APortalOutOfRangeShowsItsLatestImage) {
    const Scene scene = mirrorAndBackdrop();
    Result<std::unique_ptr<Renderer>> renderer = Renderer::create(scene);
    ASSERT_TRUE(renderer);
    const Camera camera = lookingAt({0, 0, 0}, {0, 0, -1}, 90.0f);
    RenderSettings s = test::sized(kSize, kSize);
    s.portalRange = 10.0f; // the mirror, 2 m away, in range: drawn and kept
    Result<FrameStats> inRange = (*renderer)->renderFrame(camera, s);
    ASSERT_TRUE(inRange);
    EXPECT_EQ(inRange->views, 2u);
    const LinearImage drawn = (*renderer)->readFrame();
    s.portalRange = 1.0f; // out of range: no view, the kept image instead
    Result<FrameStats> outOfRange = (*renderer)->renderFrame(camera, s);
    ASSERT_TRUE(outOfRange);
    EXPECT_EQ(outOfRange->views, 1u);
    EXPECT_EQ(outOfRange->cacheFallbacks, 1u);
    const LinearImage shown = (*renderer)->readFrame();
    EXPECT_EQ(shown.rgba, drawn.rgba); // the same camera: the same picture
    // With the transparent fallback a mirror has nothing to show: black.
    s.rangeFallback = RenderSettings::RangeFallback::Transparent;
    ASSERT_TRUE((*renderer)->renderFrame(camera, s));
    const LinearImage black = (*renderer)->readFrame();
    const float* centre = &black.rgba[(kSize / 2 * kSize + kSize / 2) * 4];
    EXPECT_EQ(centre[0] + centre[1] + centre[2], 0.0f);
    EXPECT_GT(drawn.rgba[(kSize / 2 * kSize + kSize / 2) * 4] +
                  drawn.rgba[(kSize / 2 * kSize + kSize / 2) * 4 + 2],
              0.5f); // the mirror showed a stripe
    EXPECT_NO_GL_ERROR();
}

// A glass box 2-3 m in front of the camera; stripes behind it at z = -4 that it bends.
Scene glassBoxAndStripes() {
    Scene scene;
    scene.source = "glass box and stripes";
    place(scene, "box", makeBox({1.0f, 1.0f, 1.0f}, 0), test::glassVolume(),
          translation({0, 0, -2.5f}));
    for (int i = 0; i < 16; ++i)
        place(scene, "stripe" + std::to_string(i), makeQuad(0.25f, 4.0f, 0),
              test::unlitMaterial(i % 2 ? glm::vec3(1, 0, 0) : glm::vec3(0, 0, 1)),
              translation({-2.0f + 0.25f * i, 0, -4.0f}));
    (void)finalizeScene(scene);
    return scene;
}

// The largest difference, over the whole frame, between `frame` and `weight` of `drawn` plus
// the rest of `hidden`.
double offMix(const LinearImage& frame, const LinearImage& drawn, const LinearImage& hidden,
              float weight) {
    double largest = 0.0;
    for (size_t i = 0; i < frame.rgba.size(); ++i)
        largest = std::max(largest, static_cast<double>(std::abs(
                                        frame.rgba[i] - (weight * drawn.rgba[i] +
                                                         (1.0f - weight) * hidden.rgba[i]))));
    return largest;
}

TEST(ImageCache, GlassLeavingAndEnteringItsRangeCrossFadesWithTransparency) {
    const Scene scene = glassBoxAndStripes();
    const Camera camera = lookingAt({0.3f, 0.2f, 0}, {0, 0, -3}, 90.0f);
    RenderSettings s = test::sized(kSize, kSize);
    s.rangeFallback = RenderSettings::RangeFallback::Transparent;
    s.fadeSeconds = 1.0f;
    auto frameOf = [&](Renderer& renderer, float range, double time) {
        s.portalRange = range;
        s.time = time;
        EXPECT_TRUE(renderer.renderFrame(camera, s));
        return renderer.readFrame();
    };
    // Each end on its own, from renderers that see the box for the first time: no fade.
    Result<std::unique_ptr<Renderer>> inRange = Renderer::create(scene);
    Result<std::unique_ptr<Renderer>> outOfRange = Renderer::create(scene);
    Result<std::unique_ptr<Renderer>> moving = Renderer::create(scene);
    ASSERT_TRUE(inRange && outOfRange && moving);
    const LinearImage drawn = frameOf(**inRange, 10.0f, 0.0);
    const LinearImage hidden = frameOf(**outOfRange, 1.0f, 0.0);
    EXPECT_GT(offMix(drawn, drawn, hidden, 0.0f), 0.3); // the glass bends: something to fade

    Renderer& r = **moving;
    EXPECT_LT(offMix(frameOf(r, 10.0f, 0.0), drawn, hidden, 1.0f), 1e-6);
    EXPECT_LT(offMix(frameOf(r, 10.0f, 0.1), drawn, hidden, 1.0f), 1e-6);
    // Out of range at 0.2 s: its latest image, fading out over one second.
    EXPECT_LT(offMix(frameOf(r, 1.0f, 0.2), drawn, hidden, 1.0f), 2e-3);
    EXPECT_LT(offMix(frameOf(r, 1.0f, 0.7), drawn, hidden, 0.5f), 2e-3);
    EXPECT_LT(offMix(frameOf(r, 1.0f, 1.3), drawn, hidden, 0.0f), 1e-6);
    // Back in range at 1.4 s: fading in.
    EXPECT_LT(offMix(frameOf(r, 10.0f, 1.4), drawn, hidden, 0.0f), 1e-6);
    EXPECT_LT(offMix(frameOf(r, 10.0f, 1.9), drawn, hidden, 0.5f), 2e-3);
    // Out of range again at 2.15 s: the fade turns back from where the last frame left it
    // (half, at 1.9 s), not from where it would be now.
    EXPECT_LT(offMix(frameOf(r, 1.0f, 2.15), drawn, hidden, 0.5f), 2e-3);
    EXPECT_LT(offMix(frameOf(r, 1.0f, 2.4), drawn, hidden, 0.25f), 2e-3);
    EXPECT_LT(offMix(frameOf(r, 1.0f, 3.0), drawn, hidden, 0.0f), 1e-6);
    EXPECT_NO_GL_ERROR();
}

// SCENES.md gives black to a path past the depth limit alone: glass seen from air whose views
// a budget cuts shows what lies behind it, unbent, as glass out of range does under the
// transparent fallback.
TEST(CutFallback, GlassCutByTheViewBudgetIsSeenThroughUnbent) {
    const Scene scene = glassBoxAndStripes();
    const Camera camera = lookingAt({0.3f, 0.2f, 0}, {0, 0, -3}, 90.0f);
    Result<std::unique_ptr<Renderer>> renderer = Renderer::create(scene);
    ASSERT_TRUE(renderer);
    RenderSettings s = test::sized(kSize, kSize);
    s.maxViews = 0;
    Result<FrameStats> cut = (*renderer)->renderFrame(camera, s);
    ASSERT_TRUE(cut);
    EXPECT_EQ(cut->views, 1u);
    const LinearImage seenThrough = (*renderer)->readFrame();
    s.maxViews = RenderSettings{}.maxViews;
    s.portalRange = 1.0f;
    s.rangeFallback = RenderSettings::RangeFallback::Transparent;
    ASSERT_TRUE((*renderer)->renderFrame(camera, s));
    EXPECT_EQ(seenThrough.rgba, (*renderer)->readFrame().rgba);
    // Through the box's middle: a stripe, red or blue, not black.
    const float* centre = &seenThrough.rgba[(kSize / 2 * kSize + kSize / 2) * 4];
    EXPECT_GT(std::max(centre[0], centre[2]), 0.5f);
    EXPECT_NO_GL_ERROR();
}

// Under CutFallback::Nearest a face inside a glass volume whose view a budget cuts shows
// another view of the same face and kind drawn that frame, where Black leaves it black: from
// under the pool's water, where the view budget cuts many paths inside the water, it only
// fills pixels black under Black, and leaves fewer black.
TEST(CutFallback, NearestGivesAFaceInsideGlassCutByABudgetAViewOfTheSameFace) {
    Result<Scene> scene = loadScene(std::string(VITRUM_SOURCE_DIR) + "/scenes/water_pool.glb");
    ASSERT_TRUE(scene);
    const Camera* camera = scene->findCamera("under_water");
    ASSERT_NE(camera, nullptr);
    Result<std::unique_ptr<Renderer>> renderer = Renderer::create(*scene);
    ASSERT_TRUE(renderer);
    RenderSettings s = test::sized(320, 180);
    s.maxViews = 64;
    ASSERT_NE(planFrame(*scene, *camera, s).description.find("view budget"), std::string::npos);
    const auto frameWith = [&](RenderSettings::CutFallback fallback) {
        s.cutFallback = fallback;
        EXPECT_TRUE((*renderer)->renderFrame(*camera, s));
        return (*renderer)->readFrame();
    };
    const LinearImage black = frameWith(RenderSettings::CutFallback::Black);
    const LinearImage nearest = frameWith(RenderSettings::CutFallback::Nearest);
    const auto isBlack = [](const LinearImage& image, size_t pixel) {
        const float* c = &image.rgba[pixel * 4];
        return std::max({c[0], c[1], c[2]}) < 1e-3f;
    };
    size_t blackUnderBlack = 0, blackUnderNearest = 0, blackOnlyUnderNearest = 0;
    for (size_t p = 0; p < static_cast<size_t>(320 * 180); ++p) {
        blackUnderBlack += isBlack(black, p);
        blackUnderNearest += isBlack(nearest, p);
        blackOnlyUnderNearest += isBlack(nearest, p) && !isBlack(black, p);
    }
    EXPECT_EQ(blackOnlyUnderNearest, 0u);
    EXPECT_LT(blackUnderNearest, blackUnderBlack * 9 / 10);
    EXPECT_GT(blackUnderNearest, 0u); // the depth limit's black stays (SCENES.md)
    EXPECT_NO_GL_ERROR();
}

} // namespace
} // namespace vitrum
