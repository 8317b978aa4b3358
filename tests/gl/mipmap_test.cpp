// The tracer's mipmaps against the rasterizer's: its pyramid against what glGenerateMipmap
// leaves in the rasterizer's textures, and a textured floor receding to the horizon (no
// portals) traced and rasterized, where minification is everywhere.
#include "gl/gl_environment.h"
#include "render/gpu_scene.h"
#include "support/test_scenes.h"
#include "trace/texture_filter.h"
#include "vitrum/image.h"
#include "vitrum/metrics.h"
#include "vitrum/renderer.h"
#include "vitrum/tracer.h"

#include <algorithm>
#include <cstdlib>

namespace vitrum {
namespace {

using test::place;

// sRGB codes from a fixed hash: detail at every scale, so that filtering differences show.
TextureImage noise(const std::string& name, int width, int height) {
    TextureImage image{name, width, height,
                       std::vector<std::uint8_t>(static_cast<size_t>(width) * height * 4)};
    std::uint32_t state = 12345u;
    for (std::uint8_t& code : image.rgba) {
        state = state * 1664525u + 1013904223u;
        code = static_cast<std::uint8_t>(state >> 24);
    }
    return image;
}

// Pool tiles: 16-texel tiles, two blues, 2-texel white grout (as scenes/make_examples.py's).
TextureImage tiles() {
    TextureImage image{"tiles", 64, 64, std::vector<std::uint8_t>(64 * 64 * 4, 255)};
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x) {
            std::uint8_t* p = &image.rgba[(y * 64 + x) * 4];
            const bool grout = x % 16 < 2 || y % 16 < 2;
            const bool dark = (x / 16 * 7 + y / 16 * 3) % 5 == 0;
            p[0] = grout ? 235 : dark ? 40 : 90;
            p[1] = grout ? 240 : dark ? 120 : 170;
            p[2] = grout ? 240 : dark ? 170 : 205;
        }
    return image;
}

TEST(Mipmaps, TracerPyramidIsGlGenerateMipmaps) {
    Scene scene;
    scene.source = "pyramids";
    scene.images = {noise("square", 64, 64), noise("odd", 37, 21), tiles()};
    for (int i = 0; i < 3; ++i)
        scene.textures.push_back({i, {}});
    Result<GpuScene> gpu = uploadScene(scene);
    ASSERT_TRUE(gpu) << gpu.error().message;
    for (size_t i = 0; i < scene.textures.size(); ++i) {
        const MipTexture mine = buildMipTexture(scene.images[i], {});
        for (size_t level = 0; level < mine.levels.size(); ++level) {
            const MipLevel& l = mine.levels[level];
            std::vector<std::uint8_t> theirs(static_cast<size_t>(l.width) * l.height * 4);
            glGetTextureImage(gpu->textures[i].texture.id(), static_cast<GLint>(level), GL_RGBA,
                              GL_UNSIGNED_BYTE, static_cast<GLsizei>(theirs.size()), theirs.data());
            EXPECT_NO_GL_ERROR();
            int worst = 0;
            for (size_t k = 0; k < l.texels.size(); ++k)
                for (int c = 0; c < 4; ++c) {
                    const float v = l.texels[k][c];
                    const int code = c < 3 ? encodeSrgb8(v) : static_cast<int>(v * 255.0f + 0.5f);
                    worst = std::max(worst, std::abs(code - theirs[4 * k + c]));
                }
            // Level 0 is the upload itself (read back as stored, sRGB codes). Further levels
            // differ by one code at most (measured: up to 15 % of codes on the noise, up to 92 %
            // on deep levels of the tiles): rounding. The odd sizes agree as well, where the
            // blit samples between texels rather than boxing 2 × 2 of them.
            if (level == 0)
                EXPECT_EQ(worst, 0) << scene.images[i].name;
            else
                EXPECT_LE(worst, 1) << scene.images[i].name << " level " << level;
        }
    }
}

// An unlit tiled floor (a 16-texel tile 12.5 cm, 128 texels a metre) from 1.6 m up, looking
// towards the horizon 120 m away: every distance from magnified to far minified.
TEST(Mipmaps, RecedingTexturedFloorAgreesWithTheRasterizer) {
    Scene scene;
    scene.source = "receding floor";
    scene.settings.background = glm::vec3(0.5f, 0.6f, 0.7f);
    scene.images.push_back(tiles());
    scene.textures.push_back({0, {}});
    Material floor = test::unlitMaterial(glm::vec3(1.0f));
    floor.baseColorTexture = 0;
    place(scene, "floor", makeQuad(40.0f, 124.0f, 0, 0.5f), floor,
          glm::rotate(test::translation({0.0f, 0.0f, -58.0f}), glm::radians(-90.0f),
                      glm::vec3(1, 0, 0)));
    ASSERT_TRUE(finalizeScene(scene).ok());
    const Camera camera = test::lookingAt({0.0f, 1.6f, 2.0f}, {0.0f, 0.9f, -10.0f}, 50.0f);
    const RenderSettings settings = test::sized(320, 180);
    Result<std::unique_ptr<Renderer>> renderer = Renderer::create(scene);
    ASSERT_TRUE(renderer) << renderer.error().message;
    ASSERT_TRUE((*renderer)->renderFrame(camera, settings));
    EXPECT_NO_GL_ERROR();
    const Image8 raster = toSrgb8((*renderer)->readFrame());
    TraceSettings trace;
    trace.width = settings.width;
    trace.height = settings.height;
    Result<TraceResult> traced = traceFrame(scene, camera, trace);
    ASSERT_TRUE(traced) << traced.error().message;
    const Image8 reference = toSrgb8(traced->colour);
    Result<ImageMetrics> m = compareImages(reference, raster);
    ASSERT_TRUE(m) << m.error().message;
    // Measured on llvmpipe: 48.9 dB with the ray cone's trilinear mipmapping (45.8 dB with a
    // primary spread of γ cos φ instead of γ cos^1.5 φ), 18.2 dB before it, with level 0 only.
    // What remains is the isotropic cone against GL's per-axis derivatives over 2 × 2 pixels.
    EXPECT_GE(m->psnr, 48.5);
}

} // namespace
} // namespace vitrum
