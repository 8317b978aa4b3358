// What a frame gives besides its colour: the world points and portal mask (for the geometric
// error metric), the per-view profile (for `vitrum bench`) and single views drawn alone (the
// cost model). Checked against facts known in advance.
#include "gl/gl_environment.h"
#include "support/test_scenes.h"
#include "vitrum/renderer.h"

#include <cmath>

namespace vitrum {
namespace {

using test::lookingAt;
using test::place;
using test::translation;

constexpr int kSize = 64;

// A 4 m mirror on z = -2 covering the middle of the view, an unlit wall at z = -3 beside it
// (seen directly), and a red backdrop behind the camera at z = +1 (seen only in the mirror).
Scene mirrorAndWall() {
    Scene scene;
    scene.source = "mirror and wall";
    place(scene, "mirror", makeQuad(1.0f, 1.0f, 0), test::mirrorMaterial(),
          translation({0, 0, -2}));
    place(scene, "wall", makeQuad(20.0f, 20.0f, 0), test::unlitMaterial({0, 0, 1}),
          translation({0, 0, -3}));
    place(scene, "backdrop", makeQuad(20.0f, 20.0f, 0), test::unlitMaterial({1, 0, 0}),
          glm::rotate(translation({0, 0, 1}), glm::radians(180.0f), glm::vec3(0, 1, 0)));
    (void)finalizeScene(scene);
    return scene;
}

std::unique_ptr<Renderer> makeRenderer(const Scene& scene) {
    Result<std::unique_ptr<Renderer>> renderer = Renderer::create(scene);
    EXPECT_TRUE(renderer) << renderer.error().message;
    return renderer ? std::move(renderer).value() : nullptr;
}

TEST(FrameOutputs, PointsAndMaskShowWhatEachPixelsPathEndsOn) {
    const Scene scene = mirrorAndWall();
    std::unique_ptr<Renderer> renderer = makeRenderer(scene);
    ASSERT_TRUE(renderer);
    RenderSettings settings = test::sized(kSize, kSize);
    settings.writePoints = true;
    // 256² texels over the mirror's 16² pixels.
    settings.portalResolution = 256;
    const Camera camera = lookingAt({0, 0, 0}, {0, 0, -1}, 90.0f);
    ASSERT_TRUE(renderer->renderFrame(camera, settings));
    Result<FramePoints> frame = renderer->readPoints();
    ASSERT_TRUE(frame) << frame.error().message;
    EXPECT_NO_GL_ERROR();

    // The mirror spans x, y in [-0.5, 0.5] at z = -2: with a 90° view, pixels 24 to 39.
    const float* centre = frame->points.pixel(kSize / 2, kSize / 2);
    EXPECT_EQ(frame->mask.pixel(kSize / 2, kSize / 2)[0], 255);
    // Through the mirror the centre ray comes back to the backdrop at z = +1, near x = y = 0.
    EXPECT_NEAR(centre[2], 1.0f, 1e-3f);
    EXPECT_NEAR(centre[0], 0.0f, 0.1f);
    EXPECT_NEAR(centre[1], 0.0f, 0.1f);
    // Beside the mirror the wall is seen directly, at z = -3, and is not in the mask.
    const float* side = frame->points.pixel(4, kSize / 2);
    EXPECT_EQ(frame->mask.pixel(4, kSize / 2)[0], 0);
    EXPECT_NEAR(side[2], -3.0f, 1e-3f);
    // Pixel 4's centre is at x = (4.5 / 32 - 1) on the image plane z = -1, so x = 3 × that.
    EXPECT_NEAR(side[0], 3.0f * (4.5f / 32.0f - 1.0f), 1e-3f);
    int masked = 0;
    for (int y = 0; y < kSize; ++y)
        for (int x = 0; x < kSize; ++x)
            masked += frame->mask.pixel(x, y)[0] == 255;
    EXPECT_EQ(masked, 16 * 16);
}

// The mirror of mirrorAndWall sees the backdrop (z = +1) and, in front of its right part, a post
// (z = +0.5, x from 0.2 m on), both facing the mirror and parallel to it, in an image of only
// 16² texels over the mirror's 32² pixels. A pixel's point is blended from the image's texels
// as its colour is, so it lies where the pixel's own ray ends, not on the nearest texel's (a
// quarter of a texel, 0.04 m, away here); and where the texels straddle the post's edge it is
// on the post or on the backdrop, never between them.
TEST(FrameOutputs, APointSeenInAMirrorIsBlendedLikeItsColourButNeverAcrossASilhouette) {
    Scene scene = mirrorAndWall();
    place(scene, "post", makeQuad(2.0f, 4.0f, 0), test::unlitMaterial({0, 1, 0}),
          glm::rotate(translation({1.2f, 0, 0.5f}), glm::radians(180.0f), glm::vec3(0, 1, 0)));
    (void)finalizeScene(scene);
    std::unique_ptr<Renderer> renderer = makeRenderer(scene);
    ASSERT_TRUE(renderer);
    constexpr int kWide = 128;
    RenderSettings settings = test::sized(kWide, kWide);
    settings.writePoints = true;
    settings.portalResolution = 16;
    ASSERT_TRUE(renderer->renderFrame(lookingAt({0, 0, 0}, {0, 0, -1}, 90.0f), settings));
    Result<FramePoints> frame = renderer->readPoints();
    ASSERT_TRUE(frame) << frame.error().message;

    // The mirror covers pixels 48 to 79. Its pixels at least 1.5 texels (3 pixels) inside it,
    // where every texel bilinear filtering takes has neighbours: 51 to 76. The ray of pixel
    // (x, y) leaves the eye along (dx, dy, -1), meets the mirror at z = -2 and comes back along
    // (dx, dy, 1): on the post at 4.5 (dx, dy) while 4.5 dx > 0.2 (from pixel 66.8 on), else
    // on the backdrop at 5 (dx, dy).
    const float silhouette = kWide / 2 * (1.0f + 0.2f / 4.5f) - 0.5f;
    int exact = 0, nearSilhouette = 0;
    for (int y = 51; y <= 76; ++y)
        for (int x = 51; x <= 76; ++x) {
            const float* point = frame->points.pixel(x, y);
            // Rows from the top.
            const float dx = (x + 0.5f) / (kWide / 2) - 1.0f, dy = 1.0f - (y + 0.5f) / (kWide / 2);
            const bool onPost = x > silhouette;
            const float reach = onPost ? 4.5f : 5.0f;
            SCOPED_TRACE(testing::Message() << "pixel " << x << ", " << y);
            // On one of the two surfaces, whichever the texels around it show.
            EXPECT_TRUE(std::abs(point[2] - 0.5f) < 1e-3f || std::abs(point[2] - 1.0f) < 1e-3f)
                << "z " << point[2];
            // Two texels and more from the edge: where the pixel's own ray ends.
            if (std::abs(x - silhouette) < 4.0f) {
                ++nearSilhouette;
                continue;
            }
            EXPECT_NEAR(point[2], onPost ? 0.5f : 1.0f, 1e-3f);
            EXPECT_NEAR(point[0], reach * dx, 2e-3f);
            EXPECT_NEAR(point[1], reach * dy, 2e-3f);
            ++exact;
        }
    EXPECT_EQ(exact + nearSilhouette, 26 * 26);
    EXPECT_GE(exact, 18 * 26);
}
TEST(FrameOutputs, PointsOfNothingAreNotANumber) {
    Scene scene;
    scene.source = "empty";
    (void)finalizeScene(scene);
    std::unique_ptr<Renderer> renderer = makeRenderer(scene);
    ASSERT_TRUE(renderer);
    RenderSettings settings = test::sized(8, 8);
    settings.writePoints = true;
    ASSERT_TRUE(renderer->renderFrame(lookingAt({0, 0, 0}, {0, 0, -1}), settings));
    Result<FramePoints> frame = renderer->readPoints();
    ASSERT_TRUE(frame);
    EXPECT_TRUE(std::isnan(frame->points.pixel(3, 3)[0]));
    EXPECT_EQ(frame->mask.pixel(3, 3)[0], 0);
}

TEST(FrameOutputs, PointsNeedAFrameDrawnWithThemAndNoMsaa) {
    const Scene scene = mirrorAndWall();
    std::unique_ptr<Renderer> renderer = makeRenderer(scene);
    ASSERT_TRUE(renderer);
    const Camera camera = lookingAt({0, 0, 0}, {0, 0, -1}, 90.0f);
    ASSERT_TRUE(renderer->renderFrame(camera, test::sized(8, 8)));
    Result<FramePoints> none = renderer->readPoints();
    ASSERT_FALSE(none);
    EXPECT_NE(none.error().message.find("without world points"), std::string::npos);
    RenderSettings settings = test::sized(8, 8, 4);
    settings.writePoints = true;
    Result<FrameStats> refused = renderer->renderFrame(camera, settings);
    ASSERT_FALSE(refused);
    EXPECT_NE(refused.error().message.find("MSAA 4"), std::string::npos);
}

TEST(FrameOutputs, ProfileTimesEveryViewInDrawingOrder) {
    const Scene scene = mirrorAndWall();
    std::unique_ptr<Renderer> renderer = makeRenderer(scene);
    ASSERT_TRUE(renderer);
    RenderSettings settings = test::sized(kSize, kSize);
    settings.profile = true;
    Result<FrameStats> stats =
        renderer->renderFrame(lookingAt({0, 0, 0}, {0, 0, -1}, 90.0f), settings);
    ASSERT_TRUE(stats);
    renderer->finish();
    const FrameProfile profile = renderer->lastProfile();
    EXPECT_NO_GL_ERROR();
    ASSERT_EQ(profile.views.size(), stats->views);
    ASSERT_EQ(profile.views.size(), 2u); // the root and the mirror's view
    // Children are drawn before their parents: the root comes last.
    EXPECT_EQ(profile.views.back().view, 0);
    EXPECT_EQ(profile.views.back().label, "root");
    EXPECT_EQ(profile.views.front().parent, 0);
    double previousEnd = -1e9;
    for (const ViewProfile& v : profile.views) {
        EXPECT_LE(v.cpuBegin, v.cpuEnd);
        EXPECT_LE(v.gpuBegin, v.gpuCleared);
        EXPECT_LE(v.gpuCleared, v.gpuPortalsEnd);
        EXPECT_LE(v.gpuPortalsEnd, v.gpuEnd);
        EXPECT_LE(previousEnd, v.gpuBegin); // one view after another on the GPU
        previousEnd = v.gpuEnd;
    }
    EXPECT_LE(profile.views.back().cpuEnd, profile.submitEnd);
}

TEST(FrameOutputs, AViewDrawnAloneShowsItsGeometryAndRefusesViewsTheFrameHasNot) {
    const Scene scene = mirrorAndWall();
    std::unique_ptr<Renderer> renderer = makeRenderer(scene);
    ASSERT_TRUE(renderer);
    const Camera camera = lookingAt({0, 0, 0}, {0, 0, -1}, 90.0f);
    const RenderSettings settings = test::sized(kSize, kSize);
    // The root alone: the mirror has no image, so it is black; the wall is blue.
    ASSERT_TRUE(renderer->drawViewAlone(camera, settings, 0));
    const Image8 root = toSrgb8(renderer->readFrame());
    EXPECT_EQ(root.pixel(kSize / 2, kSize / 2)[0], 0);
    EXPECT_EQ(root.pixel(kSize / 2, kSize / 2)[2], 0);
    EXPECT_EQ(root.pixel(4, kSize / 2)[2], 255);
    EXPECT_TRUE(renderer->drawViewAlone(camera, settings, 1));
    EXPECT_NO_GL_ERROR();
    Status refused = renderer->drawViewAlone(camera, settings, 2);
    ASSERT_FALSE(refused);
    EXPECT_EQ(refused.error().message, "view 2: the frame has views 0 to 1");
}

// Water (a glass volume of n = 1.333) from y = -1 to 1, a red ceiling above it at y = 3 and a
// blue floor inside it at y = -0.5: seen from under water, rays steeper than the critical angle
// leave through the surface for the ceiling, the rest are totally reflected to the floor.
Scene underWater() {
    Scene scene;
    scene.source = "under water";
    place(scene, "water", makeBox({40.0f, 2.0f, 40.0f}, 0), test::glassVolume(1.333f),
          glm::mat4(1.0f));
    place(scene, "ceiling", makeQuad(400.0f, 400.0f, 0), test::unlitMaterial({1, 0, 0}),
          glm::rotate(translation({0, 3, 0}), glm::radians(90.0f), glm::vec3(1, 0, 0)));
    place(scene, "floor", makeQuad(38.0f, 38.0f, 0), test::unlitMaterial({0, 0, 1}),
          glm::rotate(translation({0, -0.5f, 0}), glm::radians(-90.0f), glm::vec3(1, 0, 0)));
    (void)finalizeScene(scene);
    return scene;
}

// Each pixel of `camera`'s frame of underWater() whose ray meets the surface takes the path
// its own ray calls for, colour and point: the ceiling through Snell's window, the floor under
// total internal reflection (where the reflected ray meets it). Counts of both are returned
// (refracted, reflected).
std::pair<int, int> expectEachPixelFollowsItsRay(const Camera& camera, RefractionMode mode) {
    const Scene scene = underWater();
    std::unique_ptr<Renderer> renderer = makeRenderer(scene);
    EXPECT_TRUE(renderer);
    if (!renderer)
        return {0, 0};
    RenderSettings settings = test::sized(kSize, kSize);
    settings.writePoints = true;
    settings.refraction = mode;
    EXPECT_TRUE(renderer->renderFrame(camera, settings));
    Result<FramePoints> frame = renderer->readPoints();
    EXPECT_TRUE(frame) << frame.error().message;
    if (!frame)
        return {0, 0};
    const LinearImage colour = renderer->readFrame();
    EXPECT_NO_GL_ERROR();

    const float cosCritical = std::sqrt(1.0f - 1.0f / (1.333f * 1.333f));
    const glm::mat3 basis(camera.world);
    const float tanHalf = std::tan(camera.yfov * 0.5f);
    int reflected = 0, refracted = 0;
    for (int y = 0; y < kSize; ++y)
        for (int x = 0; x < kSize; ++x) {
            const glm::vec3 ray = glm::normalize(
                basis * glm::vec3((2.0f * (x + 0.5f) / kSize - 1.0f) * tanHalf,
                                  (1.0f - 2.0f * (y + 0.5f) / kSize) * tanHalf, -1.0f));
            // Only rays that meet the surface, away from the critical angle by more than the
            // turn of a pixel or two.
            if (ray.y <= 0.0f || std::abs(ray.y - cosCritical) < 0.04f)
                continue;
            const bool total = ray.y < cosCritical;
            // A reflected ray meets the floor (its half-size 19 m) where it has come down 1 m to
            // the surface (y = 1) and 1.5 m back to the floor; beyond it, nothing is there.
            const glm::vec3 onFloor =
                glm::vec3(camera.world[3]) + ray * ((1.0f - camera.world[3].y + 1.5f) / ray.y);
            if (total && (std::abs(onFloor.x) > 18.5f || std::abs(onFloor.z) > 18.5f))
                continue;
            const float* point = frame->points.pixel(x, y);
            const float* rgb = &colour.rgba[(static_cast<size_t>(y) * kSize + x) * 4];
            EXPECT_EQ(frame->mask.pixel(x, y)[0], 255) << x << "," << y;
            if (total) {
                ++reflected;
                EXPECT_NEAR(point[1], -0.5f, 1e-2f) << "reflected at " << x << "," << y;
                EXPECT_GT(rgb[2], 0.9f) << x << "," << y; // blue, all of it reflected
                EXPECT_LT(rgb[0], 1e-3f) << x << "," << y;
            } else {
                ++refracted;
                EXPECT_NEAR(point[1], 3.0f, 1e-2f) << "refracted at " << x << "," << y;
                EXPECT_GT(rgb[0], 0.3f) << x << "," << y; // red, with some reflection
            }
        }
    return {refracted, reflected};
}

// Looking up at the surface at 45°: it straddles the critical angle, and each pixel takes the
// path its own ray calls for, colour and point.
TEST(FrameOutputs, AFaceStraddlingTheCriticalAngleRefractsAndReflectsPixelByPixel) {
    const auto [refracted, reflected] = expectEachPixelFollowsItsRay(
        lookingAt({0, 0, 0}, {0, 1, -1}, 60.0f), RefractionMode::Vertex);
    EXPECT_GT(reflected, 200);
    EXPECT_GT(refracted, 200);
}

// 5 m from the surface's centre, looking 72° from its normal with a 70° field of view: the
// view's middle ray and the ray to the centre are totally reflected, the frustum's upper rows
// (37° to the critical 48.6°) refract. The face is not taken as totally reflecting as a whole
// (its corners and middle are): its point nearest the eye decides, in every mode.
TEST(FrameOutputs, AFaceTotallyReflectedAtItsCentreRefractsWhereItsRaysDo) {
    const glm::vec3 eye(5.0f, 0.8f, 0.0f);
    const glm::vec3 target =
        eye + glm::vec3(std::sin(glm::radians(72.0f)), std::cos(glm::radians(72.0f)), 0.0f);
    for (const RefractionMode mode : {RefractionMode::Vertex, RefractionMode::Axis}) {
        SCOPED_TRACE(toString(mode));
        const auto [refracted, reflected] =
            expectEachPixelFollowsItsRay(lookingAt(eye, target, 70.0f), mode);
        EXPECT_GT(reflected, 200);
        EXPECT_GT(refracted, 200);
    }
}

// Straight up from under water, the surface shows the sky only within Snell's window, a disc
// of radius focal · tan(asin(1 / n)) pixels, whatever the frame's shape.
TEST(FrameOutputs, SnellsWindowHasItsRadiusAtEveryAspectRatio) {
    const Scene scene = underWater();
    std::unique_ptr<Renderer> renderer = makeRenderer(scene);
    ASSERT_TRUE(renderer);
    // Off the middle of the surface, so that no corner of the surface and not its middle sees
    // the window: the incidence is least at the eye's foot.
    const glm::vec3 eye(10.0f, 0.0f, 10.0f);
    Camera camera = lookingAt(eye, eye + glm::vec3(0, 0, -1), 90.0f);
    camera.world = glm::inverse(glm::lookAt(eye, eye + glm::vec3(0, 1, 0), glm::vec3(0, 0, -1)));
    const float criticalTangent = std::tan(std::asin(1.0f / 1.333f));
    for (const auto& [width, height] :
         {std::pair{120, 90}, std::pair{160, 90}, std::pair{210, 90}}) {
        RenderSettings settings = test::sized(width, height);
        settings.fresnel = FresnelMode::None; // all or nothing: a sharp edge to measure
        ASSERT_TRUE(renderer->renderFrame(camera, settings));
        const LinearImage frame = renderer->readFrame();
        EXPECT_NO_GL_ERROR();
        // Along the middle row (its pixel centres half a pixel off the axis), red pixels.
        const int row = height / 2;
        int red = 0;
        for (int x = 0; x < width; ++x) {
            const float* rgb = &frame.rgba[(static_cast<size_t>(row) * width + x) * 4];
            red += rgb[0] > rgb[2] ? 1 : 0;
        }
        const float focal = 0.5f * static_cast<float>(height); // 90° vertical field of view
        const float halfRow = 0.5f;
        const float expected =
            2.0f * std::sqrt(focal * criticalTangent * focal * criticalTangent - halfRow * halfRow);
        EXPECT_NEAR(static_cast<float>(red), expected, 2.0f) << width << "x" << height;
    }
}

} // namespace
} // namespace vitrum
