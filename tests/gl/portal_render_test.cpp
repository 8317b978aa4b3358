// Portal views rendered and checked against facts known in advance.
#include "gl/gl_environment.h"
#include "support/test_scenes.h"
#include "vitrum/renderer.h"

#include <cmath>

namespace vitrum {
namespace {

using test::lookingAt;
using test::place;
using test::translation;

constexpr int kSize = 128;

Image8 render(const Scene& scene, const Camera& camera, RenderSettings settings,
              FrameStats* stats = nullptr) {
    Result<std::unique_ptr<Renderer>> renderer = Renderer::create(scene);
    EXPECT_TRUE(renderer) << renderer.error().message;
    Result<FrameStats> drawn = (*renderer)->renderFrame(camera, settings);
    EXPECT_TRUE(drawn) << drawn.error().message;
    EXPECT_NO_GL_ERROR();
    if (stats && drawn)
        *stats = drawn.value();
    return toSrgb8((*renderer)->readFrame());
}

RenderSettings square(int portalResolution = 512) {
    RenderSettings s;
    s.width = s.height = kSize;
    s.portalResolution = portalResolution;
    return s;
}

// A 4 m mirror on the plane z = -2 facing the camera at the origin (looking down -Z, 90°).
Scene mirrorWall() {
    Scene scene;
    scene.source = "mirror wall";
    place(scene, "mirror", makeQuad(4.0f, 4.0f, 0), test::mirrorMaterial(),
          translation({0, 0, -2}));
    return scene;
}

// Where a world point lands, in pixels with row 0 at the top, for the camera at the origin.
glm::vec2 pixelOf(glm::vec3 p) {
    return {(0.5f * p.x / -p.z + 0.5f) * kSize, (0.5f - 0.5f * p.y / -p.z) * kSize};
}

TEST(PortalRender, MarkerInFrontOfAMirrorAppearsAtItsMirroredPixel) {
    Scene scene = mirrorWall();
    // A red square behind the camera facing the mirror: seen only in the mirror. Its image is
    // the square mirrored about z = -2, centred on (0.4, 0.2, -4.5).
    place(scene, "marker", makeQuad(0.3f, 0.3f, 0), test::unlitMaterial({1, 0, 0}),
          glm::rotate(translation({0.4f, 0.2f, 0.5f}), glm::radians(180.0f), glm::vec3(0, 1, 0)));
    (void)finalizeScene(scene);
    const Image8 image = render(scene, lookingAt({0, 0, 0}, {0, 0, -1}, 90.0f), square());
    glm::vec2 sum(0.0f);
    int count = 0;
    for (int y = 0; y < kSize; ++y)
        for (int x = 0; x < kSize; ++x)
            if (image.pixel(x, y)[0] > 128 && image.pixel(x, y)[1] < 64) {
                sum += glm::vec2(x + 0.5f, y + 0.5f);
                ++count;
            }
    ASSERT_GT(count, 10);
    const glm::vec2 expected = pixelOf({0.4f, 0.2f, -4.5f});
    EXPECT_NEAR(sum.x / count, expected.x, 1.0f);
    EXPECT_NEAR(sum.y / count, expected.y, 1.0f);
    // The square is 0.3 m at 4.5 m: 0.3 / 4.5 × 64 = 4.3 pixels a side.
    EXPECT_NEAR(std::sqrt(static_cast<float>(count)), 0.3f / 4.5f * 64.0f, 1.0f);
}

TEST(PortalRender, NothingBehindTheMirrorLeaksIntoItsImage) {
    Scene scene = mirrorWall();
    // A green box between the mirrored eye (z = -4) and the mirror: behind the mirror's plane,
    // so the clip plane must remove it from the reflection.
    place(scene, "hidden", makeBox(glm::vec3(0.6f), 0), test::unlitMaterial({0, 1, 0}),
          translation({0.0f, 0.0f, -3.0f}));
    place(scene, "seen", makeBox(glm::vec3(0.4f), 0), test::unlitMaterial({0, 0, 1}),
          translation({0.5f, 0.5f, 1.0f}));
    (void)finalizeScene(scene);
    const Image8 image = render(scene, lookingAt({0, 0, 0}, {0, 0, -1}, 90.0f), square());
    int green = 0, blue = 0;
    for (int y = 0; y < kSize; ++y)
        for (int x = 0; x < kSize; ++x) {
            green += image.pixel(x, y)[1] > 32;
            blue += image.pixel(x, y)[2] > 128;
        }
    EXPECT_EQ(green, 0);
    EXPECT_GT(blue, 0); // what lies in front of the mirror is reflected
}

TEST(PortalRender, FacingMirrorsRenderTheCorridorToTheDepthLimit) {
    const Scene scene = test::facingMirrors(0.9f);
    RenderSettings s = square(256);
    s.maxDepth = 4;
    FrameStats stats;
    const Image8 image =
        render(scene, lookingAt({0.0f, 0.0f, 0.5f}, {0.0f, 0.0f, -1.5f}, 50.0f), s, &stats);
    EXPECT_EQ(stats.views, 5u);
    // The marker at x = 0.3 appears once per reflection: count separate red runs along the
    // middle row (each image of it is a box; the deeper the smaller and the darker).
    int runs = 0;
    bool inRun = false;
    for (int x = 0; x < kSize; ++x) {
        const std::uint8_t* p = image.pixel(x, kSize / 2);
        const bool red = p[0] > 60 && p[1] < 20;
        runs += red && !inRun;
        inRun = red;
    }
    EXPECT_GE(runs, 2);
}

// A glass cube seen at an angle in front of a striped backdrop: refraction through its faces.
Scene cubeBeforeStripes() {
    Scene scene;
    scene.source = "cube and stripes";
    for (int i = 0; i < 16; ++i) {
        const glm::vec3 colour = i % 2 ? glm::vec3(1.0f, 0.8f, 0.1f) : glm::vec3(0.1f, 0.2f, 0.9f);
        place(scene, "stripe" + std::to_string(i), makeQuad(0.25f, 4.0f, 0),
              test::unlitMaterial(colour), translation({-2.0f + 0.25f * i + 0.125f, 0.0f, -3.0f}));
    }
    place(scene, "cube", makeBox(glm::vec3(1.0f), 0), test::glassVolume(1.5f),
          glm::rotate(translation({0.0f, 0.0f, -1.2f}), glm::radians(35.0f), glm::vec3(0, 1, 0)));
    (void)finalizeScene(scene);
    return scene;
}

double meanAbsoluteDifference(const Image8& a, const Image8& b) {
    double sum = 0.0;
    for (size_t i = 0; i < a.rgba.size(); ++i)
        sum += std::abs(static_cast<int>(a.rgba[i]) - static_cast<int>(b.rgba[i]));
    return sum / static_cast<double>(a.rgba.size());
}

TEST(PortalRender, GridMappingApproachesTheProjectiveMappingAsItsGridGrows) {
    // A mirror turned 40° away, reflecting stripes behind the camera: its image is mapped with
    // a strong perspective, which the paper's linear grid only approximates.
    Scene scene;
    scene.source = "oblique mirror";
    place(scene, "mirror", makeQuad(3.0f, 3.0f, 0), test::mirrorMaterial(),
          glm::rotate(translation({0.0f, 0.0f, -2.0f}), glm::radians(40.0f), glm::vec3(0, 1, 0)));
    for (int i = 0; i < 24; ++i) {
        const glm::vec3 colour = i % 2 ? glm::vec3(1.0f, 0.8f, 0.1f) : glm::vec3(0.1f, 0.2f, 0.9f);
        place(scene, "stripe" + std::to_string(i), makeQuad(0.5f, 8.0f, 0),
              test::unlitMaterial(colour),
              glm::rotate(translation({-6.0f + 0.5f * i + 0.25f, 0.0f, 2.0f}), glm::radians(180.0f),
                          glm::vec3(0, 1, 0)));
    }
    (void)finalizeScene(scene);
    const Camera camera = lookingAt({0.0f, 0.3f, 0.0f}, {0.0f, 0.0f, -2.0f}, 70.0f);
    RenderSettings s = square(256);
    s.maxDepth = 1;
    const Image8 projective = render(scene, camera, s);
    double previous = 1e9;
    std::vector<double> errors;
    for (int n : {1, 2, 4, 10}) {
        s.mapping = {Mapping::Kind::Grid, n};
        const double error = meanAbsoluteDifference(render(scene, camera, s), projective);
        EXPECT_LT(error, previous) << "grid:" << n;
        errors.push_back(error);
        previous = error;
    }
    // The grid's error falls roughly with the square of its cell size.
    EXPECT_GT(errors[0], 2.0);
    EXPECT_LT(errors[3], errors[0] / 10.0);
}

TEST(PortalRender, RefractionModesDifferOnlyWhereTheyShouldAndNoneIsStraightThrough) {
    const Scene scene = cubeBeforeStripes();
    const Camera camera = lookingAt({0.6f, 0.7f, 1.2f}, {0.0f, 0.0f, -1.2f}, 60.0f);
    RenderSettings s = square(256);
    s.maxDepth = 2;
    s.fresnel = FresnelMode::None;
    s.refraction = RefractionMode::None;
    const Image8 straight = render(scene, camera, s);
    // With no bending, no Fresnel and a clear tint, the cube is invisible: the stripes show
    // exactly as they do without it.
    Scene empty = scene;
    empty.portals.clear();
    empty.instances.pop_back();
    EXPECT_LT(meanAbsoluteDifference(straight, render(empty, camera, s)), 0.5);
    for (RefractionMode mode : {RefractionMode::Paper, RefractionMode::PaperCenter,
                                RefractionMode::Axis, RefractionMode::ApparentDepth}) {
        s.refraction = mode;
        EXPECT_GT(meanAbsoluteDifference(render(scene, camera, s), straight), 1.0)
            << toString(mode);
    }
}

} // namespace
} // namespace vitrum
