// The reference tracer on analytic scenes with known answers: a marker in a mirror lands on
// the mirrored pixel, a glass slab shifts a marker by t·sin(θ1−θ2)/cos θ2, total internal
// reflection starts at the critical angle; exact unlit colours, the background, the depth limit.
#include "vitrum/tracer.h"

#include "support/test_scenes.h"

#include <gtest/gtest.h>

#include <glm/gtc/constants.hpp>

#include <cmath>

namespace vitrum {
namespace {

using test::lookingAt;
using test::place;
using test::translation;
using test::unlitMaterial;

TraceSettings sized(int width, int height, int spp = 1) {
    TraceSettings s;
    s.width = width;
    s.height = height;
    s.samplesPerPixel = spp;
    s.threads = 2;
    return s;
}

TraceResult trace(const Scene& scene, const Camera& camera, const TraceSettings& settings) {
    Result<TraceResult> result = traceFrame(scene, camera, settings);
    EXPECT_TRUE(result.ok()) << (result.ok() ? "" : result.error().message);
    return result.ok() ? std::move(result).value() : TraceResult{};
}

glm::vec3 colourAt(const TraceResult& r, int x, int y) {
    const float* p = r.colour.pixel(x, y);
    return {p[0], p[1], p[2]};
}

// Where `p` lands in the image, in continuous pixel coordinates (pixel i spans [i, i + 1)).
glm::vec2 projectToPixel(const Camera& camera, const glm::vec3& p, int width, int height) {
    const glm::vec3 e(glm::inverse(camera.world) * glm::vec4(p, 1.0f));
    const float t = std::tan(0.5f * camera.yfov);
    const float aspect = static_cast<float>(width) / height;
    const float x = e.x / -e.z / (t * aspect), y = e.y / -e.z / t;
    return {0.5f * (x + 1.0f) * width, 0.5f * (1.0f - y) * height};
}

// The centroid of channel `c` over the image, in continuous pixel coordinates.
glm::vec2 centroid(const LinearImage& image, int c) {
    double sum = 0.0, sx = 0.0, sy = 0.0;
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) {
            const double w = image.pixel(x, y)[c];
            sum += w;
            sx += w * (x + 0.5);
            sy += w * (y + 0.5);
        }
    return sum > 0.0 ? glm::vec2(sx / sum, sy / sum) : glm::vec2(-1.0f);
}

// A 4 m mirror in z = 0 facing +Z, the camera at (0, 0, 2) looking at it; behind the camera a
// blue unlit backdrop in z = 3 and, between camera and mirror, a red marker turned towards the
// mirror (the camera sees its culled back: only its reflection shows).
Scene mirrorScene(glm::vec3 marker) {
    Scene scene;
    scene.source = "mirror";
    place(scene, "mirror", makeQuad(4.0f, 4.0f, 0), test::mirrorMaterial(), glm::mat4(1.0f));
    const glm::mat4 turned = glm::rotate(glm::mat4(1.0f), glm::pi<float>(), {0, 1, 0});
    place(scene, "backdrop", makeQuad(8.0f, 8.0f, 0), unlitMaterial({0, 0, 1}),
          translation({0, 0, 3}) * turned);
    place(scene, "marker", makeQuad(0.2f, 0.2f, 0), unlitMaterial({1, 0, 0}),
          translation(marker) * turned);
    EXPECT_TRUE(finalizeScene(scene).ok());
    return scene;
}

TEST(Tracer, UnlitQuadFillingTheViewIsExact) {
    Scene scene;
    const glm::vec3 colour(0.2f, 0.55f, 0.8f);
    place(scene, "wall", makeQuad(10.0f, 10.0f, 0), unlitMaterial(colour), glm::mat4(1.0f));
    ASSERT_TRUE(finalizeScene(scene).ok());
    const Camera camera = lookingAt({0, 0, 1}, {0, 0, 0});
    for (int spp : {1, 4, 3}) {
        const TraceResult r = trace(scene, camera, sized(64, 48, spp));
        ASSERT_EQ(r.colour.width, 64);
        for (int y = 0; y < 48; ++y)
            for (int x = 0; x < 64; ++x) {
                ASSERT_EQ(colourAt(r, x, y), colour) << x << "," << y << " spp " << spp;
                ASSERT_EQ(r.colour.pixel(x, y)[3], 1.0f);
                ASSERT_EQ(r.mask.pixel(x, y)[0], 0);
                ASSERT_EQ(r.mask.pixel(x, y)[3], 255);
                ASSERT_NEAR(r.points.pixel(x, y)[2], 0.0f, 1e-5f);
            }
    }
}

TEST(Tracer, EmptySceneShowsTheBackground) {
    Scene scene;
    scene.settings.background = {0.1f, 0.2f, 0.3f};
    ASSERT_TRUE(finalizeScene(scene).ok());
    const TraceResult r = trace(scene, lookingAt({0, 0, 1}, {0, 0, 0}), sized(8, 8));
    EXPECT_EQ(colourAt(r, 3, 5), scene.settings.background);
    EXPECT_TRUE(std::isnan(r.points.pixel(3, 5)[0]));
    EXPECT_EQ(r.mask.pixel(3, 5)[0], 0);
}

TEST(Tracer, BackFacesOfSingleSidedSurfacesAreInvisible) {
    Scene scene;
    scene.settings.background = {0, 1, 0};
    place(scene, "wall", makeQuad(10.0f, 10.0f, 0), unlitMaterial({1, 0, 0}), glm::mat4(1.0f));
    ASSERT_TRUE(finalizeScene(scene).ok());
    const Camera behind = lookingAt({0, 0, -1}, {0, 0, 0});
    EXPECT_EQ(colourAt(trace(scene, behind, sized(8, 8)), 4, 4), glm::vec3(0, 1, 0));
    scene.materials[0].doubleSided = true;
    EXPECT_EQ(colourAt(trace(scene, behind, sized(8, 8)), 4, 4), glm::vec3(1, 0, 0));
}

TEST(Tracer, NearPlaneClipsAsTheRasterizerDoes) {
    Scene scene;
    place(scene, "wall", makeQuad(10.0f, 10.0f, 0), unlitMaterial({1, 0, 0}), glm::mat4(1.0f));
    ASSERT_TRUE(finalizeScene(scene).ok());
    Camera camera = lookingAt({0, 0, 1}, {0, 0, 0});
    camera.znear = 1.01f; // eye-space depth: clips the whole wall, corners too
    EXPECT_EQ(colourAt(trace(scene, camera, sized(8, 8)), 0, 0), glm::vec3(0.0f));
    camera.znear = 0.99f;
    camera.zfar = 1.005f; // the corners lie at depth 1 as well: still drawn
    EXPECT_EQ(colourAt(trace(scene, camera, sized(8, 8)), 0, 0), glm::vec3(1, 0, 0));
}

TEST(Tracer, LitSurfaceFollowsTheShaderLightModel) {
    Scene scene;
    Material lit;
    lit.kind = MaterialKind::Lit;
    lit.baseColorFactor = glm::vec4(0.5f, 0.25f, 1.0f, 1.0f);
    place(scene, "wall", makeQuad(10.0f, 10.0f, 0), lit, glm::mat4(1.0f));
    Light sun;
    sun.type = LightType::Directional;
    sun.direction = glm::normalize(glm::vec3(0.0f, -1.0f, -1.0f)); // 45° to the wall
    sun.intensity = 2.0f;
    Light lamp;
    lamp.type = LightType::Point;
    lamp.position = {0.0f, 0.0f, 2.0f}; // straight in front of the centre, 2 m away
    lamp.intensity = 8.0f;
    Light farLamp = lamp;
    farLamp.range = 1.5f; // out of range
    scene.lights = {sun, lamp, farLamp};
    ASSERT_TRUE(finalizeScene(scene).ok());
    // The centre of a 9×9 image is the point (0, 0, 0).
    const glm::vec3 c = colourAt(trace(scene, lookingAt({0, 0, 1}, {0, 0, 0}), sized(9, 9)), 4, 4);
    const glm::vec3 expected =
        glm::vec3(lit.baseColorFactor) * (glm::vec3(0.1f) + 2.0f * std::sqrt(0.5f) + 8.0f / 4.0f);
    EXPECT_NEAR(c.r, expected.r, 1e-5f);
    EXPECT_NEAR(c.g, expected.g, 1e-5f);
    EXPECT_NEAR(c.b, expected.b, 1e-5f);
}

TEST(Tracer, MarkerInAMirrorLandsOnTheMirroredPixel) {
    const glm::vec3 marker(0.3f, 0.2f, 1.0f);
    const Scene scene = mirrorScene(marker);
    const Camera camera = lookingAt({0, 0, 2}, {0, 0, 0});
    const TraceResult r = trace(scene, camera, sized(101, 101, 16));
    // The mirror image of the marker lies at z = -1, 3 m from the eye.
    const glm::vec2 expected = projectToPixel(camera, {marker.x, marker.y, -marker.z}, 101, 101);
    const glm::vec2 found = centroid(r.colour, 0);
    EXPECT_NEAR(found.x, expected.x, 0.5f);
    EXPECT_NEAR(found.y, expected.y, 0.5f);
    // Where the marker itself would be seen directly there is only the reflected backdrop.
    const glm::vec2 direct = projectToPixel(camera, marker, 101, 101);
    EXPECT_EQ(colourAt(r, static_cast<int>(direct.x), static_cast<int>(direct.y)),
              glm::vec3(0, 0, 1));
}

TEST(Tracer, MaskAndPointsOfAMirror) {
    const Scene scene = mirrorScene({0.3f, 0.2f, 1.0f});
    const Camera camera = lookingAt({0, 0, 2}, {0, 0, 0});
    const TraceResult r = trace(scene, camera, sized(41, 41));
    const float t = std::tan(0.5f * camera.yfov);
    for (int y = 0; y < 41; ++y)
        for (int x = 0; x < 41; ++x) {
            // The view of the mirror (its edges at ±2 m lie outside the view).
            EXPECT_EQ(r.mask.pixel(x, y)[0], 255);
            EXPECT_EQ(r.mask.pixel(x, y)[3], 255);
            // The ray (a, b, -1) from (0, 0, 2) meets the mirror at (2a, 2b, 0) and the backdrop
            // at (5a, 5b, 3), unless the marker at z = 1 is in its way.
            const float a = ((x + 0.5f) / 41.0f * 2.0f - 1.0f) * t;
            const float b = (1.0f - (y + 0.5f) / 41.0f * 2.0f) * t;
            const float* p = r.points.pixel(x, y);
            if (std::abs(3.0f * a - 0.3f) < 0.09f && std::abs(3.0f * b - 0.2f) < 0.09f) {
                EXPECT_NEAR(p[2], 1.0f, 1e-3f) << x << "," << y;
                EXPECT_NEAR(p[0], 3.0f * a, 1e-3f);
                continue;
            }
            if (std::abs(3.0f * a - 0.3f) < 0.11f && std::abs(3.0f * b - 0.2f) < 0.11f)
                continue; // the marker's edge
            // Within the secondary rays' start offset (1e-5 of the scene's extent).
            EXPECT_NEAR(p[0], 5.0f * a, 1e-3f) << x << "," << y;
            EXPECT_NEAR(p[1], 5.0f * b, 1e-3f) << x << "," << y;
            EXPECT_NEAR(p[2], 3.0f, 1e-3f) << x << "," << y;
        }
}

TEST(Tracer, DepthLimitSeesBlack) {
    Scene mirror = mirrorScene({0.3f, 0.2f, 1.0f});
    TraceSettings settings = sized(16, 16);
    settings.maxDepth = 0;
    const TraceResult r = trace(mirror, lookingAt({0, 0, 2}, {0, 0, 0}), settings);
    EXPECT_EQ(colourAt(r, 8, 8), glm::vec3(0.0f));
    EXPECT_TRUE(std::isnan(r.points.pixel(8, 8)[0]));
    EXPECT_EQ(r.mask.pixel(8, 8)[0], 255);

    // Two facing mirrors and a narrow view along their axis: no ray escapes within 4 bounces.
    Scene corridor;
    corridor.settings.background = {1, 0, 0};
    place(corridor, "a", makeQuad(2.0f, 2.0f, 0), test::mirrorMaterial(),
          translation({0, 0, -1.5f}));
    place(corridor, "b", makeQuad(2.0f, 2.0f, 0), test::mirrorMaterial(),
          translation({0, 0, 1.5f}) * glm::rotate(glm::mat4(1.0f), glm::pi<float>(), {0, 1, 0}));
    ASSERT_TRUE(finalizeScene(corridor).ok());
    settings.maxDepth = 4;
    const TraceResult deep = trace(corridor, lookingAt({0, 0, 0}, {0, 0, -1}, 5.0f), settings);
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 16; ++x)
            ASSERT_EQ(colourAt(deep, x, y), glm::vec3(0.0f)) << x << "," << y;
    // The back of a mirror is black too.
    const TraceResult back = trace(corridor, lookingAt({0, 0, -3}, {0, 0, 0}, 5.0f), settings);
    EXPECT_EQ(colourAt(back, 8, 8), glm::vec3(0.0f));
}

TEST(Tracer, GlassSlabShiftsAMarkerLaterally) {
    // A slab of n = 1.5, thickness t, in |z| <= t/2; a red marker in z = -0.5 behind it, seen at
    // about 40° from the slab's normal. Fresnel none: all light passes.
    const float t = 0.3f, n = 1.5f;
    Scene scene;
    place(scene, "slab", makeBox({8.0f, 8.0f, t}, 0), test::glassVolume(n), glm::mat4(1.0f));
    const glm::vec3 marker(0.0f, 0.0f, -0.5f);
    place(scene, "marker", makeQuad(0.06f, 0.06f, 0), unlitMaterial({1, 0, 0}),
          translation(marker));
    ASSERT_TRUE(finalizeScene(scene).ok());
    const float theta = glm::radians(40.0f);
    const glm::vec3 eye = marker + 2.5f * glm::vec3(-std::sin(theta), 0.0f, std::cos(theta));
    const Camera camera = lookingAt(eye, marker, 12.0f);
    TraceSettings settings = sized(101, 101, 16);
    settings.fresnel = FresnelMode::None;
    const TraceResult r = trace(scene, camera, settings);

    // The ray leaves the slab parallel to where it came from, moved sideways by
    // d = t·sin(θ1−θ2)/cos θ2 (towards the slab's normal): the marker appears at the point
    // d / cos θ1 further along x in its own plane, θ1 being the angle of the ray to that point.
    glm::vec3 apparent = marker;
    float d = 0.0f;
    for (int i = 0; i < 20; ++i) {
        const glm::vec3 ray = glm::normalize(apparent - eye);
        const float theta1 = std::acos(-ray.z);
        const float theta2 = std::asin(std::sin(theta1) / n);
        d = t * std::sin(theta1 - theta2) / std::cos(theta2);
        apparent = marker + glm::vec3(d / std::cos(theta1), 0.0f, 0.0f);
    }
    EXPECT_GT(d, 0.05f); // a shift of many pixels
    const glm::vec2 expected = projectToPixel(camera, apparent, 101, 101);
    const glm::vec2 unshifted = projectToPixel(camera, marker, 101, 101);
    EXPECT_GT(std::abs(expected.x - unshifted.x), 10.0f);
    const glm::vec2 found = centroid(r.colour, 0);
    EXPECT_NEAR(found.x, expected.x, 0.5f);
    EXPECT_NEAR(found.y, expected.y, 0.5f);
    EXPECT_EQ(r.mask.pixel(50, 50)[0], 255);
    // The path of the pixel where the marker shows ends on it (refracted twice).
    const float* end = r.points.pixel(static_cast<int>(found.x), static_cast<int>(found.y));
    EXPECT_NEAR(end[2], marker.z, 1e-3f);
    EXPECT_NEAR(end[0], marker.x, 0.03f);
}

TEST(Tracer, TotalInternalReflectionBeginsAtTheCriticalAngle) {
    // Under water (n = 1.33, the surface y = 0), looking up at 50° from the vertical: rows
    // steeper than the critical angle see the sky through the surface, shallower rows see the
    // green pool floor (y = -1.9) reflected.
    const float n = 1.33f;
    Scene scene;
    scene.settings.background = {0, 0, 1};
    place(scene, "water", makeBox({60.0f, 2.0f, 60.0f}, 0), test::glassVolume(n),
          translation({0.0f, -1.0f, 0.0f}));
    place(scene, "floor", makeQuad(60.0f, 60.0f, 0), unlitMaterial({0, 1, 0}),
          translation({0.0f, -1.9f, 0.0f}) *
              glm::rotate(glm::mat4(1.0f), -glm::half_pi<float>(), {1, 0, 0}));
    ASSERT_TRUE(finalizeScene(scene).ok());
    const float tilt = glm::radians(50.0f);
    const glm::vec3 eye(0.0f, -1.0f, 0.0f);
    const Camera camera =
        lookingAt(eye, eye + glm::vec3(std::sin(tilt), std::cos(tilt), 0.0f), 60.0f);
    TraceSettings settings = sized(21, 101);
    settings.fresnel = FresnelMode::None;
    const TraceResult r = trace(scene, camera, settings);

    // Row j looks at 50° − atan(y_ndc tan 30°) from the vertical; the boundary lies where that
    // is asin(1/n), in continuous rows (pixel centres at j + 0.5).
    const float critical = std::asin(1.0f / n);
    const float yNdc = std::tan(tilt - critical) / std::tan(0.5f * camera.yfov);
    const float boundary = 0.5f * (1.0f - yNdc) * 101.0f;
    int firstFloorRow = -1;
    for (int y = 0; y < 101; ++y) {
        const glm::vec3 c = colourAt(r, 10, y);
        ASSERT_TRUE(c == glm::vec3(0, 0, 1) || c == glm::vec3(0, 1, 0)) << "row " << y;
        if (c == glm::vec3(0, 1, 0) && firstFloorRow < 0)
            firstFloorRow = y;
        if (firstFloorRow >= 0) {
            EXPECT_EQ(c, glm::vec3(0, 1, 0)) << "row " << y; // all shallower rows reflect
        }
    }
    EXPECT_NEAR(static_cast<float>(firstFloorRow), boundary - 0.5f, 1.0f);
    EXPECT_GT(firstFloorRow, 20);
    EXPECT_LT(firstFloorRow, 80);
}

TEST(Tracer, ThinGlassPassesLightStraightWithItsTint) {
    Scene scene;
    place(scene, "wall", makeQuad(10.0f, 10.0f, 0), unlitMaterial({1, 1, 1}), glm::mat4(1.0f));
    place(scene, "pane", makeQuad(10.0f, 10.0f, 0),
          makeGlassMaterial("pane", {0.5f, 1.0f, 0.25f}, 1.5f, 0.0f), translation({0, 0, 0.5f}));
    ASSERT_TRUE(finalizeScene(scene).ok());
    TraceSettings settings = sized(9, 9);
    settings.fresnel = FresnelMode::None;
    const Camera camera = lookingAt({0, 0, 1}, {0, 0, 0});
    const TraceResult r = trace(scene, camera, settings);
    EXPECT_EQ(colourAt(r, 1, 7), glm::vec3(0.5f, 1.0f, 0.25f));
    // Straight through: the path ends where the ray would meet the wall without the pane.
    EXPECT_NEAR(r.points.pixel(4, 4)[2], 0.0f, 1e-5f);
    EXPECT_NEAR(r.points.pixel(4, 4)[0], 0.0f, 1e-5f);
    // Schlick at normal incidence: F = 0.04, the reflected ray escapes to the black background.
    settings.fresnel = FresnelMode::Schlick;
    const glm::vec3 c = colourAt(trace(scene, camera, settings), 4, 4);
    EXPECT_NEAR(c.r, 0.96f * 0.5f, 1e-3f);
}

TEST(Tracer, SamplingIsDeterministicWhateverTheThreads) {
    const Scene scene = mirrorScene({0.3f, 0.2f, 1.0f});
    const Camera camera = lookingAt({0, 0, 2}, {0, 0, 0});
    TraceSettings settings = sized(33, 17, 5);
    settings.threads = 1;
    const TraceResult one = trace(scene, camera, settings);
    settings.threads = 3;
    const TraceResult three = trace(scene, camera, settings);
    EXPECT_EQ(one.colour.rgba, three.colour.rgba);
    EXPECT_GT(one.rays, 33u * 17u * 5u);
}

TEST(Tracer, RefusesSettingsOutOfRange) {
    Scene scene;
    ASSERT_TRUE(finalizeScene(scene).ok());
    const Camera camera = lookingAt({0, 0, 1}, {0, 0, 0});
    struct Case {
        TraceSettings settings;
        const char* message;
    };
    TraceSettings noSamples = sized(8, 8, 0), negativeDepth = sized(8, 8), noSize = sized(0, 8),
                  negativeThreads = sized(8, 8);
    negativeDepth.maxDepth = -1;
    negativeThreads.threads = -2;
    for (const Case& c : {Case{noSamples, "samples per pixel 0: must be 1 to 65536"},
                          Case{negativeDepth, "max depth -1: must be 0 to 64"},
                          Case{noSize, "size 0x8: width and height must be 1 to 16384"},
                          Case{negativeThreads, "threads -2: must be 0 (all cores) to 1024"}}) {
        Result<TraceResult> r = traceFrame(scene, camera, c.settings);
        ASSERT_FALSE(r.ok());
        EXPECT_EQ(r.error().message, c.message);
    }
}

TEST(Tracer, DefaultSceneReportsProgress) {
    const Scene scene = makeDefaultScene();
    int calls = 0, last = 0;
    Result<TraceResult> r =
        traceFrame(scene, scene.cameras.front(), sized(32, 18), [&](int done, int rows) {
            ++calls;
            EXPECT_EQ(rows, 18);
            EXPECT_EQ(done, last + 1);
            last = done;
        });
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_EQ(calls, 18);
}

} // namespace
} // namespace vitrum
