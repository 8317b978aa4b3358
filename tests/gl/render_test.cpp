// Rendering checked against facts known in advance (SCENES.md "Colour" and "Surfaces").
#include "gl/gl_environment.h"
#include "support/test_scenes.h"
#include "vitrum/frame_plan.h"
#include "vitrum/renderer.h"
#include "vitrum/scene_io.h"
#include "vitrum/shapes.h"

#include <glm/gtc/matrix_transform.hpp>

#include <cmath>

namespace vitrum {
namespace {

constexpr int kSize = 64;

// A camera at the origin looking down -Z with a 90° field of view: on a square image the plane
// z = -1 spans x, y in [-1, 1], so a pixel's centre (i + 0.5) maps to x = (i + 0.5) / 32 - 1.
Camera straightCamera() {
    Camera camera;
    camera.name = "straight";
    camera.yfov = glm::radians(90.0f);
    camera.znear = 0.1f;
    camera.zfar = 10.0f;
    return camera;
}

using test::unlitMaterial;

// One unit quad facing the camera at z = -1, centred on the axis.
Scene quadScene(const Material& material) {
    Scene scene;
    scene.source = "test";
    scene.materials.push_back(material);
    scene.meshes.push_back({"quad", {makeQuad(1.0f, 1.0f, 0)}});
    scene.instances.push_back(
        {"quad", -1, 0, glm::translate(glm::mat4(1.0f), {0.0f, 0.0f, -1.0f}), 0, {}});
    scene.settings.background = glm::vec3(0.0f);
    EXPECT_TRUE(finalizeScene(scene));
    return scene;
}

Image8 render(const Scene& scene, const Camera& camera, int width = kSize, int height = kSize) {
    Result<std::unique_ptr<Renderer>> renderer = Renderer::create(scene);
    EXPECT_TRUE(renderer) << renderer.error().message;
    Result<FrameStats> stats = (*renderer)->renderFrame(camera, test::sized(width, height, 0));
    EXPECT_TRUE(stats) << stats.error().message;
    EXPECT_NO_GL_ERROR();
    return toSrgb8((*renderer)->readFrame());
}

TEST(Render, UnlitQuadCoversExactlyItsPixels) {
    const glm::vec3 colour(0.25f, 0.5f, 0.75f);
    const Image8 image = render(quadScene(unlitMaterial(colour)), straightCamera());
    // The quad spans x, y in [-0.5, 0.5]: pixel centres 16.5 to 47.5 fall inside.
    for (int y = 0; y < kSize; ++y)
        for (int x = 0; x < kSize; ++x) {
            const bool inside = x >= 16 && x < 48 && y >= 16 && y < 48;
            const std::uint8_t* p = image.pixel(x, y);
            if (inside) {
                ASSERT_EQ(p[0], encodeSrgb8(colour.r)) << x << "," << y;
                ASSERT_EQ(p[1], encodeSrgb8(colour.g)) << x << "," << y;
                ASSERT_EQ(p[2], encodeSrgb8(colour.b)) << x << "," << y;
            } else {
                ASSERT_EQ(p[0] + p[1] + p[2], 0) << x << "," << y;
            }
        }
}

TEST(Render, RowZeroIsTheTopOfTheImage) {
    // Move the quad up: it must appear in the upper rows.
    Scene scene = quadScene(unlitMaterial(glm::vec3(1.0f)));
    scene.instances[0].world = glm::translate(glm::mat4(1.0f), {0.0f, 0.5f, -1.0f});
    const Image8 image = render(scene, straightCamera());
    EXPECT_EQ(image.pixel(32, 2)[0], 255); // y from 0 to 1 in world: rows 0 to 31
    EXPECT_EQ(image.pixel(32, 40)[0], 0);
}

TEST(Render, LinearValuesComeOutAsTheirSrgbCodes) {
    for (int code : {1, 10, 50, 128, 188, 200, 254}) {
        const float linear = decodeSrgb8(static_cast<std::uint8_t>(code));
        const Image8 image = render(quadScene(unlitMaterial(glm::vec3(linear))), straightCamera());
        EXPECT_EQ(image.pixel(32, 32)[0], code) << "linear " << linear;
    }
    // And one value worked out by hand: 0.5 linear is 187.52, rounded to 188.
    const Image8 half = render(quadScene(unlitMaterial(glm::vec3(0.5f))), straightCamera());
    EXPECT_EQ(half.pixel(32, 32)[1], 188);
}

TEST(Render, BackgroundFillsWhatNoGeometryCovers) {
    Scene scene = quadScene(unlitMaterial(glm::vec3(1.0f)));
    scene.settings.background = glm::vec3(0.5f, 0.1f, 0.0f);
    const Image8 image = render(scene, straightCamera());
    EXPECT_EQ(image.pixel(0, 0)[0], 188);
    EXPECT_EQ(image.pixel(0, 0)[1], 89);
    EXPECT_EQ(image.pixel(0, 0)[2], 0);
}

TEST(Render, LitFaceUnderDirectionalAndPointLightsHasTheColourScenesMdGives) {
    Material lit;
    lit.kind = MaterialKind::Lit;
    lit.baseColorFactor = glm::vec4(0.6f, 0.4f, 0.2f, 1.0f);
    Scene scene = quadScene(lit);
    scene.settings.ambient = glm::vec3(0.1f);
    Light sun;
    sun.type = LightType::Directional;
    sun.direction = glm::normalize(glm::vec3(0.0f, -1.0f, -1.0f)); // 45° onto the +Z face
    sun.color = glm::vec3(1.0f, 0.8f, 0.6f);
    sun.intensity = 0.5f;
    Light lamp;
    lamp.type = LightType::Point;
    lamp.position = glm::vec3(0.0f, 0.0f, 1.0f); // 2 m in front of the quad's centre
    lamp.color = glm::vec3(1.0f);
    lamp.intensity = 2.0f;
    Light outOfRange = lamp;
    outOfRange.range = 1.5f; // the quad is 2 m or more away: it contributes nothing
    scene.lights = {sun, lamp, outOfRange};
    const Image8 image = render(scene, straightCamera());

    for (const glm::ivec2 pixel : {glm::ivec2(32, 32), glm::ivec2(20, 44), glm::ivec2(45, 18)}) {
        // The world point seen through the pixel's centre, on the plane z = -1.
        const glm::vec3 point((pixel.x + 0.5f) / 32.0f - 1.0f, 1.0f - (pixel.y + 0.5f) / 32.0f,
                              -1.0f);
        const glm::vec3 n(0.0f, 0.0f, 1.0f);
        const glm::vec3 toLamp = lamp.position - point;
        const float d2 = glm::dot(toLamp, toLamp);
        const glm::vec3 e =
            glm::max(glm::dot(n, -sun.direction), 0.0f) * sun.color * sun.intensity +
            glm::max(glm::dot(n, glm::normalize(toLamp)), 0.0f) * lamp.color * lamp.intensity / d2;
        const glm::vec3 expected = glm::vec3(lit.baseColorFactor) * (scene.settings.ambient + e);
        for (int c = 0; c < 3; ++c)
            EXPECT_NEAR(image.pixel(pixel.x, pixel.y)[c], encodeSrgb8(expected[c]), 1)
                << "pixel " << pixel.x << "," << pixel.y << " channel " << c;
    }
}

TEST(Render, SingleSidedFaceSeenFromBehindIsCulledAndDoubleSidedIsLitFromItsSide) {
    Material lit;
    lit.kind = MaterialKind::Lit;
    lit.baseColorFactor = glm::vec4(1.0f);
    Scene scene = quadScene(lit);
    // Turn the quad away from the camera.
    scene.instances[0].world =
        glm::rotate(scene.instances[0].world, glm::radians(180.0f), glm::vec3(0.0f, 1.0f, 0.0f));
    scene.settings.ambient = glm::vec3(0.25f);
    EXPECT_EQ(render(scene, straightCamera()).pixel(32, 32)[0], 0);
    scene.materials[0].doubleSided = true;
    EXPECT_EQ(render(scene, straightCamera()).pixel(32, 32)[0], encodeSrgb8(0.25f));
}

TEST(Render, TexturedQuadSamplesTheSrgbTextureDecodedToLinear) {
    Material textured = unlitMaterial(glm::vec3(1.0f));
    textured.baseColorTexture = 0;
    Scene scene = quadScene(textured);
    // A 2 × 1 texture: left texel code 200, right texel code 60; nearest filtering.
    scene.images.push_back({"two", 2, 1, {200, 200, 200, 255, 60, 60, 60, 255}});
    Sampler nearest;
    nearest.magFilter = 9728; // GL_NEAREST
    nearest.minFilter = 9728;
    scene.textures.push_back({0, nearest});
    const Image8 image = render(scene, straightCamera());
    EXPECT_EQ(image.pixel(20, 32)[0], 200);
    EXPECT_EQ(image.pixel(44, 32)[0], 60);
}

TEST(Render, RefusesSizesBeyondTheGlLimitWithTheValueAndTheLimit) {
    const Scene scene = quadScene(unlitMaterial(glm::vec3(1.0f)));
    Result<std::unique_ptr<Renderer>> renderer = Renderer::create(scene);
    ASSERT_TRUE(renderer);
    Result<FrameStats> stats =
        (*renderer)->renderFrame(straightCamera(), test::sized(99999, 99999, 0));
    ASSERT_FALSE(stats);
    EXPECT_NE(stats.error().message.find("size 99999x99999: width and height must be 1 to "),
              std::string::npos)
        << stats.error().message;
    EXPECT_NO_GL_ERROR();
}

// Triangles a root view without portal views draws: all but the glass faces turned away from
// the eye, which are hidden behind the faces turned towards it.
size_t visibleTriangles(const Scene& scene, const glm::vec3& eye) {
    size_t hidden = 0;
    for (const Portal& portal : scene.portals)
        if (portal.volume && portal.plane.signedDistance(eye) <= 0.0f)
            hidden += portal.triangles.size();
    return scene.triangleCount() - hidden;
}

TEST(Render, RootViewDrawsEveryTriangleInViewButHiddenGlassOnce) {
    const Scene scene = makeDefaultScene();
    Result<std::unique_ptr<Renderer>> renderer = Renderer::create(scene);
    ASSERT_TRUE(renderer);
    RenderSettings settings = test::sized(160, 90, 4);
    settings.maxDepth = 0;
    // The framing camera has the whole scene in view: nothing is culled.
    const Camera outside = framingCamera(scene);
    Result<FrameStats> stats = (*renderer)->renderFrame(outside, settings);
    ASSERT_TRUE(stats) << stats.error().message;
    EXPECT_EQ(stats->views, 1u);
    EXPECT_EQ(stats->trianglesDrawn, visibleTriangles(scene, outside.position()));
    // From inside the room, the walls behind the camera are culled.
    stats = (*renderer)->renderFrame(*scene.findCamera("overview"), settings);
    ASSERT_TRUE(stats);
    EXPECT_LT(stats->trianglesDrawn, visibleTriangles(scene, scene.cameras[0].position()));
    EXPECT_NO_GL_ERROR();
}

TEST(Render, DefaultSceneIsClosedAndLitWithPortalsFilledIn) {
    // Every pixel sees a lit wall, an object, or a portal whose views show them; only paths
    // that reach the depth limit inside the cube may be black.
    const Scene scene = makeDefaultScene();
    Result<std::unique_ptr<Renderer>> renderer = Renderer::create(scene);
    ASSERT_TRUE(renderer);
    Result<FrameStats> stats = (*renderer)->renderFrame(scene.cameras[0], test::sized(160, 90));
    ASSERT_TRUE(stats) << stats.error().message;
    EXPECT_GT(stats->views, 1u);
    const Image8 image = toSrgb8((*renderer)->readFrame());
    int black = 0;
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x)
            black += image.pixel(x, y)[0] + image.pixel(x, y)[1] + image.pixel(x, y)[2] == 0;
    EXPECT_LT(black, image.width * image.height / 200) << black << " black pixels";
    EXPECT_NO_GL_ERROR();
}

} // namespace
} // namespace vitrum

namespace vitrum {
namespace {

// Issue 13's bounded work, on the render side: two mirrors facing each other (every view sees
// the other mirror again) draw exactly the views the planner made, within the budgets.
TEST(Render, FacingMirrorsDrawNoMoreViewsThanTheBudgetsAllow) {
    Result<Scene> scene =
        loadScene(std::filesystem::path(VITRUM_SOURCE_DIR) / "scenes" / "facing_mirrors.glb");
    ASSERT_TRUE(scene) << scene.error().message;
    Result<std::unique_ptr<Renderer>> renderer = Renderer::create(*scene);
    ASSERT_TRUE(renderer) << renderer.error().message;
    RenderSettings settings;
    settings.width = 160;
    settings.height = 90;
    settings.maxDepth = 16;
    settings.maxViews = 8;
    Result<FrameStats> stats = (*renderer)->renderFrame(scene->cameras[0], settings);
    ASSERT_TRUE(stats) << stats.error().message;
    const FramePlan plan = planFrame(*scene, scene->cameras[0], settings);
    EXPECT_EQ(stats->views, plan.views.size());
    EXPECT_EQ(stats->views, static_cast<std::size_t>(settings.maxViews) + 1);
    EXPECT_LE(stats->portalPixels, settings.maxPortalPixels);
    EXPECT_NE(plan.description.find("by the view budget"), std::string::npos) << plan.description;
    EXPECT_NO_GL_ERROR();
}

} // namespace
} // namespace vitrum

namespace vitrum {
namespace {

// A frame that keeps its images (the image cache here) plans its views top-down and draws them
// level by level, each level's small images in an atlas and then copied to the targets they
// are kept in: it shows what a frame drawn by levels alone shows, and the next frame, made from
// the kept images, shows it again.
TEST(Render, AFrameKeepingItsImagesShowsWhatAFrameDrawnByLevelsShowsAndSoDoTheImagesItKept) {
    const Scene scene = makeDefaultScene();
    RenderSettings settings = test::sized(640, 360);
    settings.writePoints = true;
    // Stand-ins for cut faces inside the cube come only to frames that keep no images.
    settings.cutFallback = RenderSettings::CutFallback::Black;
    RenderSettings keeping = settings;
    keeping.cache = true;
    Result<std::unique_ptr<Renderer>> levels = Renderer::create(scene);
    Result<std::unique_ptr<Renderer>> kept = Renderer::create(scene);
    ASSERT_TRUE(levels && kept);
    Result<FrameStats> a = (*levels)->renderFrame(scene.cameras[0], settings);
    ASSERT_TRUE(a);
    ASSERT_GT(a->views, 100u); // the cube's inner reflections, six levels deep
    const Image8 imageA = toSrgb8((*levels)->readFrame());
    Result<FramePoints> pointsA = (*levels)->readPoints();
    ASSERT_TRUE(pointsA);
    for (const bool fromKeptImages : {false, true}) {
        SCOPED_TRACE(fromKeptImages ? "the second frame" : "the first frame");
        Result<FrameStats> b = (*kept)->renderFrame(scene.cameras[0], keeping);
        ASSERT_TRUE(b);
        EXPECT_EQ(a->views, b->views);
        if (fromKeptImages)
            EXPECT_GT(b->cacheHits, 0u);
        else
            EXPECT_EQ(b->cacheHits, 0u);
        const Image8 imageB = toSrgb8((*kept)->readFrame());
        int largest = 0;
        for (size_t i = 0; i < imageA.rgba.size(); ++i)
            largest = std::max(largest, std::abs(imageA.rgba[i] - imageB.rgba[i]));
        EXPECT_LE(largest, 1); // half floats rounded either way
        Result<FramePoints> pointsB = (*kept)->readPoints();
        ASSERT_TRUE(pointsB);
        int different = 0;
        for (size_t i = 0; i < pointsA->points.xyz.size(); ++i) {
            const float p = pointsA->points.xyz[i], q = pointsB->points.xyz[i];
            different +=
                std::isnan(p) != std::isnan(q) || (!std::isnan(p) && std::abs(p - q) > 1e-5f);
        }
        EXPECT_EQ(different, 0) << different << " coordinates differ";
        EXPECT_EQ(pointsA->mask.rgba, pointsB->mask.rgba);
    }
    EXPECT_NO_GL_ERROR();
}

} // namespace
} // namespace vitrum
