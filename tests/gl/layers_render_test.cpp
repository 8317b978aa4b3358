// Layer expressions (vitrum/layers.h) as the renderer draws them: split into passes by the
// texture units a pass may bind, the same picture however they are split, refused where a
// split cannot form them (the paper's Eq. 4), and the built-in shading unchanged.
#include "gl/gl_environment.h"
#include "support/test_scenes.h"
#include "vitrum/layers.h"
#include "vitrum/metrics.h"
#include "vitrum/renderer.h"
#include "vitrum/scene_io.h"

namespace vitrum {
namespace {

const std::string kScenes = std::string(VITRUM_SOURCE_DIR) + "/scenes/";

Scene loaded(const std::string& file) {
    Result<Scene> scene = loadScene(kScenes + file);
    EXPECT_TRUE(scene) << scene.error().message;
    return scene ? std::move(scene).value() : Scene{};
}

struct Frame {
    LinearImage image;
    FrameStats stats;
};

Frame render(const Scene& scene, const std::string& camera, RenderSettings settings) {
    Result<std::unique_ptr<Renderer>> renderer = Renderer::create(scene);
    EXPECT_TRUE(renderer) << renderer.error().message;
    const Camera* found = scene.findCamera(camera);
    EXPECT_NE(found, nullptr) << camera;
    Result<FrameStats> stats = (*renderer)->renderFrame(*found, settings);
    EXPECT_TRUE(stats) << stats.error().message;
    EXPECT_NO_GL_ERROR();
    return {(*renderer)->readFrame(), stats ? *stats : FrameStats{}};
}

RenderSettings units(int k) {
    RenderSettings s = test::sized(192, 108);
    s.textureUnits = k;
    s.time = 0.0;
    return s;
}

int material(const Scene& scene, const std::string& name) {
    for (size_t i = 0; i < scene.materials.size(); ++i)
        if (scene.materials[i].name == name)
            return static_cast<int>(i);
    ADD_FAILURE() << "no material " << name;
    return 0;
}

TEST(LayerRender, AnExpressionSplitIntoPassesDrawsThePictureOfOnePass) {
    const Scene scene = loaded("layer_gallery.glb");
    // The panel's expression binds five units: one pass at k = 8, three at k = 2 (the base
    // and detail map, then times lighting and the light map, then plus glow through mask);
    // the window and the mirror two each: one pass at 2.
    const Frame one = render(scene, "gallery", units(8));
    const Frame split = render(scene, "gallery", units(2));
    EXPECT_EQ(split.stats.drawCalls, one.stats.drawCalls + 2);
    const Result<ImageMetrics> m = compareImages(toSrgb8(one.image), toSrgb8(split.image));
    ASSERT_TRUE(m);
    EXPECT_GE(m->psnr, 45.0);
    // At one unit a pass the window and the mirror split too, two passes each wherever a view
    // draws them.
    Scene plain = scene;
    plain.materials[material(plain, "Panel")].layers.clear();
    const Frame plainOne = render(plain, "gallery", units(8));
    const Frame plainSplit = render(plain, "gallery", units(1));
    EXPECT_GT(plainSplit.stats.drawCalls, plainOne.stats.drawCalls);
    const Result<ImageMetrics> p =
        compareImages(toSrgb8(plainOne.image), toSrgb8(plainSplit.image));
    ASSERT_TRUE(p);
    EXPECT_GE(p->psnr, 45.0);
}

TEST(LayerRender, ASplitThatBlendingCannotFormIsRefusedNamingTheMaterialAndOperator) {
    // (a b c) + (d e) at one unit a pass: both sides are chains of products, and the
    // framebuffer cannot add a product formed after it (Eq. 4).
    const Scene scene = loaded("layer_gallery.glb");
    Result<std::unique_ptr<Renderer>> renderer = Renderer::create(scene);
    ASSERT_TRUE(renderer);
    const Result<FrameStats> refused =
        (*renderer)->renderFrame(*scene.findCamera("gallery"), units(1));
    ASSERT_FALSE(refused);
    EXPECT_EQ(refused.error().message,
              kScenes +
                  "layer_gallery.glb: material 'Panel': extras.vitrum.layers, column 50: '+' joins "
                  "terms that each "
                  "need passes of their own (3 and 2 texture units, 1 a pass), which framebuffer "
                  "blending cannot combine (the paper's Eq. 4); group the expression so that one "
                  "side fits a pass, or allow more units");
    // The same renderer draws again at units that suffice.
    EXPECT_TRUE((*renderer)->renderFrame(*scene.findCamera("gallery"), units(2)));
    EXPECT_NO_GL_ERROR();
}

TEST(LayerRender, BuiltInExpressionsWrittenOutShadeAsTheMaterialsKindDoes) {
    // SCENES.md's mirror, clear glass and lit rules as expressions through the C++ API: the
    // same picture to the bit as the materials without one.
    const Scene scene = loaded("glass_prism.glb");
    Scene written = scene;
    for (Material& m : written.materials)
        m.layers = builtinLayers(m);
    for (const char* camera : {"front", "in_mirror"}) {
        const Frame a = render(scene, camera, units(0));
        const Frame b = render(written, camera, units(0));
        ASSERT_EQ(a.image.rgba.size(), b.image.rgba.size());
        EXPECT_TRUE(a.image.rgba == b.image.rgba) << camera;
    }
}

TEST(LayerRender, TheMirrorsTintAndDirtMapAreWhatTheExpressionSays) {
    // lerp(rgb(0.95, 0.85, 0.7) × reflection, base, alpha(base)) against the mirror's plain
    // reflection: where the dirt map is clear (its top third), the tint times it, to the
    // frame's half-float precision (11 significant bits).
    const Scene scene = loaded("layer_gallery.glb");
    Scene plain = scene;
    plain.materials[material(plain, "DirtyMirror")].layers = "reflection";
    const Frame dirty = render(scene, "gallery", units(0));
    const Frame clean = render(plain, "gallery", units(0));
    int tinted = 0;
    for (int y = 0; y < dirty.image.height; ++y)
        for (int x = 0; x < dirty.image.width; ++x) {
            const float* dp = dirty.image.pixel(x, y);
            const float* cp = clean.image.pixel(x, y);
            const glm::vec3 d(dp[0], dp[1], dp[2]), c(cp[0], cp[1], cp[2]);
            if (d == c || c.r < 0.05f || c.g < 0.05f || c.b < 0.05f)
                continue;
            const glm::vec3 ratio = d / c;
            if (glm::all(glm::lessThan(glm::abs(ratio - glm::vec3(0.95f, 0.85f, 0.7f)),
                                       glm::vec3(2e-3f))))
                ++tinted;
        }
    EXPECT_GT(tinted, 100) << "pixels showing exactly the tint times the reflection";
}

TEST(LayerRender, ScrollingTexturesMoveWithTheFramesTime) {
    const Scene scene = loaded("rippled_pool.glb");
    RenderSettings s = units(0);
    const Frame first = render(scene, "above", s);
    const Frame again = render(scene, "above", s);
    EXPECT_TRUE(first.image.rgba == again.image.rgba);
    s.time = 1.5;
    const Frame later = render(scene, "above", s);
    EXPECT_FALSE(first.image.rgba == later.image.rgba);
}

TEST(LayerRender, BlurByRoughnessRunsFromTheSharpImageToItsAverage) {
    Scene scene = loaded("brushed_metal.glb");
    Material& floor = scene.materials[material(scene, "BrushedMetal")];
    const auto floorWith = [&](const std::string& layers) {
        floor.layers = layers;
        return render(scene, "floor", units(0)).image;
    };
    // Roughness 0 is the image's own level: the plain lookup to the bit.
    EXPECT_TRUE(floorWith("blur(reflection, 0.0)").rgba == floorWith("reflection").rgba);
    // Roughness 1 is its last level, one texel: the same colour over the whole floor.
    const LinearImage marked = floorWith("rgb(1.0, 0.0, 1.0)");
    const LinearImage average = floorWith("blur(reflection, 1.0)");
    int floorPixels = 0;
    glm::vec3 first(-1.0f);
    for (int y = 0; y < marked.height; ++y)
        for (int x = 0; x < marked.width; ++x) {
            const float* m = marked.pixel(x, y);
            if (m[0] != 1.0f || m[1] != 0.0f || m[2] != 1.0f)
                continue;
            ++floorPixels;
            const float* a = average.pixel(x, y);
            if (first.x < 0.0f)
                first = glm::vec3(a[0], a[1], a[2]);
            EXPECT_EQ(glm::vec3(a[0], a[1], a[2]), first) << x << ", " << y;
        }
    EXPECT_GT(floorPixels, 3000);
    EXPECT_GT(first.x, 0.0f); // an average of what the floor reflects, not black
}

TEST(LayerRender, AnExpressionGivenThroughTheApiIsCheckedBeforeItReachesGl) {
    Scene scene = loaded("glass_cube.glb");
    scene.materials[material(scene, "Glass")].layers = "fresnel(reflection, refraction * 2";
    Result<std::unique_ptr<Renderer>> renderer = Renderer::create(scene);
    ASSERT_TRUE(renderer);
    const Result<FrameStats> refused =
        (*renderer)->renderFrame(*scene.findCamera("front"), units(0));
    ASSERT_FALSE(refused);
    EXPECT_EQ(refused.error().message,
              kScenes + "glass_cube.glb: material 'Glass': extras.vitrum.layers, column 35: "
                        "expected ',' or ')' in fresnel's "
                        "arguments, found the end");
    EXPECT_NO_GL_ERROR();
}

} // namespace
} // namespace vitrum
