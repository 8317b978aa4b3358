// The rasterizer against the reference tracer on the same scenes: where no approximation is
// involved (no portals, or mirrors, which are exact) the two must agree, so that what the
// accuracy report measures on glass is the refraction method and nothing else.
#include "gl/gl_environment.h"
#include "support/test_scenes.h"
#include "vitrum/metrics.h"
#include "vitrum/renderer.h"
#include "vitrum/scene_io.h"
#include "vitrum/shapes.h"
#include "vitrum/tracer.h"

#include <cstdio>

namespace vitrum {
namespace {

using test::lookingAt;
using test::place;
using test::translation;

struct Pair {
    Image8 raster, reference, mask;
};

Pair renderBoth(const Scene& scene, const Camera& camera, RenderSettings settings) {
    Pair out;
    Result<std::unique_ptr<Renderer>> renderer = Renderer::create(scene);
    EXPECT_TRUE(renderer) << renderer.error().message;
    if (!renderer)
        return out;
    EXPECT_TRUE((*renderer)->renderFrame(camera, settings));
    EXPECT_NO_GL_ERROR();
    out.raster = toSrgb8((*renderer)->readFrame());
    TraceSettings trace;
    trace.width = settings.width;
    trace.height = settings.height;
    trace.maxDepth = settings.maxDepth; // paths end where the rasterizer's do
    Result<TraceResult> traced = traceFrame(scene, camera, trace);
    EXPECT_TRUE(traced) << traced.error().message;
    if (traced) {
        out.reference = toSrgb8(traced->colour);
        out.mask = traced->mask;
    }
    return out;
}

// The rasterizer's geometric error against the tracer's points (compare --points, search 16
// pixels) from one camera at one size, frame after frame with different settings.
class GeometricErrors {
public:
    GeometricErrors(const Scene& scene, const Camera& camera, int width, int height)
        : camera_(camera), width_(width), height_(height) {
        TraceSettings trace;
        trace.width = width;
        trace.height = height;
        trace.maxDepth = 6;
        Result<TraceResult> truth = traceFrame(scene, camera, trace);
        EXPECT_TRUE(truth) << truth.error().message;
        if (truth)
            truth_ = std::move(*truth);
        Result<std::unique_ptr<Renderer>> renderer = Renderer::create(scene);
        EXPECT_TRUE(renderer) << renderer.error().message;
        if (renderer)
            renderer_ = std::move(*renderer);
    }

    RenderSettings settings() const { return test::sized(width_, height_); }

    GeometricError of(RenderSettings settings) {
        settings.writePoints = true;
        if (!renderer_ || !renderer_->renderFrame(camera_, settings)) {
            ADD_FAILURE() << "no frame";
            return {};
        }
        Result<FramePoints> drawn = renderer_->readPoints();
        EXPECT_TRUE(drawn);
        Result<GeometricError> e = geometricError(drawn->points, truth_.points, &truth_.mask, 16);
        EXPECT_TRUE(e) << e.error().message;
        return e ? *e : GeometricError{};
    }

private:
    Camera camera_;
    int width_, height_;
    TraceResult truth_;
    std::unique_ptr<Renderer> renderer_;
};

TEST(Reference, UnlitPanelsAreIdenticalInBoth) {
    Result<Scene> scene = loadScene(std::string(VITRUM_SOURCE_DIR) + "/scenes/unlit_panels.gltf");
    ASSERT_TRUE(scene) << scene.error().message;
    const Pair pair = renderBoth(*scene, scene->cameras.front(), test::sized(96, 64));
    Result<ImageMetrics> m = compareImages(pair.reference, pair.raster);
    ASSERT_TRUE(m) << m.error().message;
    EXPECT_EQ(m->maxAbsError, 0.0);
}

// A magnified texture (each texel about 6 pixels) on an unlit quad, and a lit sphere: the
// texture filtering, sRGB decoding, normals and lights of both renderers agree.
TEST(Reference, TexturedAndLitSurfacesWithoutPortalsAgreeAbove40dB) {
    Scene scene;
    scene.source = "textured and lit";
    TextureImage texels{"texels", 16, 16, std::vector<std::uint8_t>(16 * 16 * 4, 255)};
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 16; ++x) {
            std::uint8_t* p = &texels.rgba[(y * 16 + x) * 4];
            p[0] = static_cast<std::uint8_t>(x * 16);
            p[1] = static_cast<std::uint8_t>(y * 16);
            p[2] = static_cast<std::uint8_t>((x + y) % 2 ? 200 : 40);
        }
    scene.images.push_back(std::move(texels));
    scene.textures.push_back({0, {}});
    Material textured = test::unlitMaterial(glm::vec3(1.0f));
    textured.baseColorTexture = 0;
    place(scene, "quad", makeQuad(3.0f, 3.0f, 0), textured, translation({-0.4f, 0.0f, -3.0f}));
    Material lit;
    lit.name = "lit";
    lit.kind = MaterialKind::Lit;
    lit.baseColorFactor = glm::vec4(0.8f, 0.6f, 0.3f, 1.0f);
    place(scene, "ball", makeSphere(0.6f, 48, 24, 0), lit, translation({1.0f, 0.0f, -2.5f}));
    Light light;
    light.type = LightType::Point;
    light.position = glm::vec3(2.0f, 2.0f, 0.0f);
    light.intensity = 8.0f;
    scene.lights.push_back(light);
    (void)finalizeScene(scene);
    const Pair pair =
        renderBoth(scene, lookingAt({0, 0, 0}, {0, 0, -1}, 60.0f), test::sized(128, 96));
    Result<ImageMetrics> m = compareImages(pair.reference, pair.raster);
    ASSERT_TRUE(m) << m.error().message;
    EXPECT_GE(m->psnr, 40.0);
}

// A mirror at 30° filling most of the view, reflecting a lit room (its walls, the light's
// highlight on the ceiling, a box seen only in the mirror): inside the mirror the raster's
// portal image, resampled, matches the tracer's exact reflected rays.
// A lit room with a box seen only in `mirror`, a 2.4 m × 1.8 m quad at 30° before the camera
// (view), which turns the view towards +X and +Z.
Scene mirrorRoom(const Material& mirror, Camera& view) {
    Scene scene;
    scene.source = "mirror in a room";
    Material wall;
    wall.name = "wall";
    wall.kind = MaterialKind::Lit;
    wall.baseColorFactor = glm::vec4(0.7f, 0.65f, 0.6f, 1.0f);
    place(scene, "room", makeBox({6.0f, 4.0f, 6.0f}, 0, true), wall, glm::mat4(1.0f));
    place(scene, "mirror", makeQuad(2.4f, 1.8f, 0), mirror,
          glm::rotate(translation({0.0f, 0.0f, -2.9f}), glm::radians(30.0f), glm::vec3(0, 1, 0)));
    place(scene, "box", makeBox(glm::vec3(0.8f), 0), test::unlitMaterial({0.2f, 0.5f, 0.9f}),
          translation({2.0f, -0.6f, -1.2f}));
    Light light;
    light.type = LightType::Point;
    light.position = glm::vec3(0.5f, 1.5f, 0.5f);
    light.intensity = 6.0f;
    scene.lights.push_back(light);
    view = lookingAt({0.2f, 0.1f, -1.4f}, {0, 0, -2.9f}, 60.0f);
    return scene;
}

RenderSettings fineMirror() {
    RenderSettings settings = test::sized(128, 96);
    settings.portalResolution = 1024; // finer than the mirror on screen: resampling barely blurs
    return settings;
}

// Renders the mirror room's scene both ways and expects them to agree above 40 dB where the
// view sees the portal, which fills a good part of it; returns the pair.
Pair expectAgreementInTheMask(Scene& scene, const Camera& view) {
    (void)finalizeScene(scene);
    const Pair pair = renderBoth(scene, view, fineMirror());
    Result<ImageMetrics> m = compareImages(pair.reference, pair.raster, &pair.mask);
    EXPECT_TRUE(m) << m.error().message;
    if (m) {
        EXPECT_GT(m->pixels, 4000u);
        EXPECT_GE(m->psnr, 40.0);
    }
    return pair;
}

TEST(Reference, MirrorsAgreeAbove40dBInTheMask) {
    Camera view;
    Scene scene = mirrorRoom(test::mirrorMaterial(0.9f), view);
    const Pair pair = expectAgreementInTheMask(scene, view);
    // The box is in the reflection (and, by the PSNR, where the tracer puts it).
    int blue = 0;
    for (size_t i = 0; i < pair.raster.rgba.size(); i += 4)
        blue +=
            pair.mask.rgba[i] == 255 && pair.raster.rgba[i + 2] > 200 && pair.raster.rgba[i] < 150;
    EXPECT_GT(blue, 100);
}

// The same mirror shaded by a layer expression: tinted, a texture mixed over it by the
// texture's alpha (a smooth stain, strongest at one side), and a little lighting; the tracer
// evaluates the same expression with its traced reflection.
TEST(Reference, ALayeredMirrorAgreesAbove40dBInTheMask) {
    Material mirror = test::mirrorMaterial(1.0f);
    mirror.layers = "lerp(rgb(0.9, 0.8, 0.6) * reflection, texture(0), alpha(texture(0))) + "
                    "0.05 * lighting";
    Camera view;
    Scene scene = mirrorRoom(mirror, view);
    TextureImage stain{"stain", 16, 16, std::vector<std::uint8_t>(16 * 16 * 4, 0)};
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 16; ++x) {
            std::uint8_t* p = &stain.rgba[(y * 16 + x) * 4];
            p[0] = 140;
            p[1] = static_cast<std::uint8_t>(100 + 4 * y);
            p[2] = 60;
            p[3] = static_cast<std::uint8_t>(12 * x);
        }
    scene.images.push_back(std::move(stain));
    scene.textures.push_back({0, {}});
    const Pair pair = expectAgreementInTheMask(scene, view);
    // And the expression shows: the plain mirror's picture is far from it.
    Camera same;
    Scene plain = mirrorRoom(test::mirrorMaterial(1.0f), same);
    (void)finalizeScene(plain);
    const Pair unlayered = renderBoth(plain, view, fineMirror());
    Result<ImageMetrics> apart = compareImages(pair.raster, unlayered.raster, &pair.mask);
    ASSERT_TRUE(apart);
    EXPECT_LT(apart->psnr, 25.0);
}

// A thin glass pane in the mirror's place, its layers a Fresnel mix of its reflection and a
// tinted refraction plus a little lighting: the rasterizer's per-pixel F, portal images and
// lighting against the tracer's F and rays.
TEST(Reference, ALayeredFresnelPaneAgreesAbove40dBInTheMask) {
    Material pane = makeGlassMaterial("pane", glm::vec3(1.0f), 1.5f, 0.0f);
    pane.layers = "fresnel(reflection, rgb(0.6, 0.8, 1.0) * refraction) + 0.1 * lighting";
    Camera view;
    Scene scene = mirrorRoom(pane, view);
    expectAgreementInTheMask(scene, view);
}

// The pool's floor and boxes seen through its surface from 40° off the vertical, the walls out
// of view: with the `vertex` mode each point is drawn within a pixel of where the tracer's
// exact refraction shows it, on average; the paper's rotation misses by several pixels.
TEST(Reference, VertexModeDrawsThePoolFloorWithinAPixelOfTheTruth) {
    Result<Scene> scene = loadScene(std::string(VITRUM_SOURCE_DIR) + "/scenes/water_pool.glb");
    ASSERT_TRUE(scene) << scene.error().message;
    const Camera camera = lookingAt({0.0f, 1.8f, 2.1f}, {0.0f, -1.2f, 0.0f}, 22.0f);
    GeometricErrors errors(*scene, camera, 160, 120);
    auto errorOf = [&](RefractionMode mode) {
        RenderSettings settings = errors.settings();
        settings.refraction = mode;
        return errors.of(settings);
    };
    const GeometricError vertex = errorOf(RefractionMode::Vertex);
    EXPECT_GT(vertex.measured, 10000u); // the surface fills most of the view
    EXPECT_LT(vertex.mean, 1.0);
    EXPECT_GT(errorOf(RefractionMode::Paper).mean, 2.0);
}

// A portal's pixels at its edge show what the portal shows. They are filtered from its image,
// and the texels just beside its outline there show what lies beyond the portal's plane outside
// it: for a glass cube's side faces seen from inside through its top, the background, as
// dotted lines along the cube's inner edges (insidePortal in surface.frag keeps the lookups
// inside). A pixel shows the background where its colour follows the background's: drawn and
// traced once with a red and once with a green one. Next to no glass pixel does where no traced
// pixel within one of it does (an area that shows it in both may end a pixel apart).
TEST(Reference, APortalsEdgePixelsShowWhatThePortalShowsNotWhatLiesBesideIt) {
    Result<Scene> loaded = loadScene(std::string(VITRUM_SOURCE_DIR) + "/scenes/glass_cube.glb");
    ASSERT_TRUE(loaded) << loaded.error().message;
    Scene red = std::move(loaded).value();
    Scene green = red;
    red.settings.background = glm::vec3(1.0f, 0.0f, 0.0f);
    green.settings.background = glm::vec3(0.0f, 1.0f, 0.0f);
    // From above at 45 degrees: every side face seen through the top (bench/accuracy.py's
    // cube-above).
    const Camera above = lookingAt({0.0f, 2.651f, 1.5f}, {0.0f, 1.151f, 0.0f}, 40.0f);
    const auto showsBackground = [](const Image8& a, const Image8& b, int x, int y) {
        const std::uint8_t *p = a.pixel(x, y), *q = b.pixel(x, y);
        return std::abs(static_cast<int>(p[0]) - q[0]) > 16 ||
               std::abs(static_cast<int>(p[1]) - q[1]) > 16;
    };
    // As the default draws it (the back face's reflection exact, its fallback sampled where
    // the exact image has none), and with exact reflections from 3 % of the frame (it is
    // `axis`).
    RenderSettings exactFromThreePercent = test::sized(320, 180);
    exactFromThreePercent.exactReflectionMinWorth = 0.03f;
    for (const RenderSettings& settings : {test::sized(320, 180), exactFromThreePercent}) {
        const Pair onRed = renderBoth(red, above, settings);
        const Pair onGreen = renderBoth(green, above, settings);
        ASSERT_FALSE(onRed.raster.rgba.empty() || onGreen.raster.rgba.empty() ||
                     onRed.reference.rgba.empty() || onGreen.reference.rgba.empty());
        const Image8& mask = onRed.mask;
        int masked = 0, stray = 0;
        for (int y = 0; y < mask.height; ++y)
            for (int x = 0; x < mask.width; ++x) {
                if (mask.pixel(x, y)[0] < 128)
                    continue;
                ++masked;
                if (!showsBackground(onRed.raster, onGreen.raster, x, y))
                    continue;
                bool traced = false;
                for (int dy = -1; dy <= 1; ++dy)
                    for (int dx = -1; dx <= 1; ++dx) {
                        const int u = std::clamp(x + dx, 0, mask.width - 1);
                        const int v = std::clamp(y + dy, 0, mask.height - 1);
                        traced =
                            traced || showsBackground(onRed.reference, onGreen.reference, u, v);
                    }
                stray += traced ? 0 : 1;
            }
        std::printf("  exact reflections from %.0f %%: %d of %d glass pixels show the background\n",
                    100.0f * settings.exactReflectionMinWorth, stray, masked);
        EXPECT_GT(masked, 5000); // the cube fills a good part of the frame
        // The dotted lines were 101 pixels (1.9 %). A few remain (5 with the back face's
        // reflection `axis`, 2 with it exact), which moved elsewhere when the margin grew by a
        // texel; not explained yet. Exact with its fallback's lookups not kept inside the
        // outline: 25.
        EXPECT_LE(stray, masked / 500)
            << stray << " of " << masked << " glass pixels show the background";
    }
}

// RenderSettings::warpReflections: the glass cube's total internal reflections drawn exactly,
// each beside its `axis` fallback. Through the front face, head-on, a side face's reflection is
// a sliver whose chain has a path to little of what it shows; before the fallback that sliver
// showed the background (masked PSNR 26.7 dB fell to 16.8), now no masked pixel does where the
// truth does not. Seen across its corner, the exact chains take the cube's mean geometric error
// well below `axis`'s (at 480x270 from 4.0 to 1.0 px, docs/ACCURACY.md; here, at 240x135,
// from 3.1 to 1.75 px).
TEST(Reference, AnExactReflectionsFallbackFillsWhatItsChainHasNoPathTo) {
    Result<Scene> scene = loadScene(std::string(VITRUM_SOURCE_DIR) + "/scenes/glass_cube.glb");
    ASSERT_TRUE(scene) << scene.error().message;
    const Camera* front = scene->findCamera("front");
    const Camera* corner = scene->findCamera("corner");
    ASSERT_TRUE(front && corner);
    // Every reflection worth vertex mode made exactly (the default makes only those worth 1 %
    // of the frame exact).
    RenderSettings exactSettings = test::sized(240, 135);
    exactSettings.exactReflectionMinWorth = kDefaultVertexMinWorth;
    const Pair pair = renderBoth(*scene, *front, exactSettings);
    ASSERT_FALSE(pair.reference.rgba.empty());
    const glm::vec3 background = scene->settings.background;
    const int code[3] = {encodeSrgb8(background.r), encodeSrgb8(background.g),
                         encodeSrgb8(background.b)};
    auto near = [&](const std::uint8_t* p, int within) {
        for (int c = 0; c < 3; ++c)
            if (std::abs(static_cast<int>(p[c]) - code[c]) > within)
                return false;
        return true;
    };
    int masked = 0, background_shown = 0;
    for (int y = 0; y < pair.raster.height; ++y)
        for (int x = 0; x < pair.raster.width; ++x) {
            if (pair.mask.pixel(x, y)[0] == 0)
                continue;
            ++masked;
            if (near(pair.raster.pixel(x, y), 6) && !near(pair.reference.pixel(x, y), 24))
                ++background_shown;
        }
    EXPECT_GT(masked, 1000);
    EXPECT_EQ(background_shown, 0);

    GeometricErrors errors(*scene, *corner, 240, 135);
    auto meanError = [&](bool warpReflections) {
        RenderSettings settings = errors.settings();
        settings.warpReflections = warpReflections;
        settings.exactReflectionMinWorth = kDefaultVertexMinWorth;
        const GeometricError e = errors.of(settings);
        std::printf("  warp reflections %s: mean geometric error %.2f px over %zu points\n",
                    warpReflections ? "on" : "off", e.mean, e.measured);
        return e.mean;
    };
    const double exact = meanError(true), approximate = meanError(false);
    EXPECT_LT(exact, 0.7 * approximate);
}

} // namespace
} // namespace vitrum
