// A host's side of the renderer: the frame handed over as a texture and drawn into the host's
// own framebuffer, checked against the pixels readFrame gives.
#include "gl/gl_environment.h"
#include "gl/handles.h"
#include "vitrum/renderer.h"
#include "vitrum/scene_io.h"

#include <cstdlib>
#include <vector>

namespace vitrum {
namespace {

struct HostTarget {
    gl::Texture colour{GL_TEXTURE_2D};
    gl::Framebuffer framebuffer;
    HostTarget(int width, int height, GLenum format) {
        glTextureStorage2D(colour.id(), 1, format, width, height);
        glNamedFramebufferTexture(framebuffer.id(), GL_COLOR_ATTACHMENT0, colour.id(), 0);
    }
    // Row 0 at the top, as Image8.
    std::vector<std::uint8_t> read(int width, int height) const {
        std::vector<std::uint8_t> rgba(static_cast<size_t>(width) * height * 4);
        glGetTextureImage(colour.id(), 0, GL_RGBA, GL_UNSIGNED_BYTE,
                          static_cast<GLsizei>(rgba.size()), rgba.data());
        std::vector<std::uint8_t> flipped(rgba.size());
        const size_t row = static_cast<size_t>(width) * 4;
        for (int y = 0; y < height; ++y)
            std::copy_n(&rgba[(height - 1 - y) * row], row, &flipped[y * row]);
        return flipped;
    }
};

class HostFrame : public ::testing::Test {
protected:
    Scene scene = makeDefaultScene();
    std::unique_ptr<Renderer> renderer;
    RenderSettings settings;
    void SetUp() override {
        settings.width = 160;
        settings.height = 90;
        Result<std::unique_ptr<Renderer>> made = Renderer::create(scene);
        ASSERT_TRUE(made) << made.error().message;
        renderer = std::move(made).value();
    }
};

TEST_F(HostFrame, NothingToDrawBeforeTheFirstFrame) {
    EXPECT_EQ(renderer->frameTexture(), 0u);
    HostTarget host(16, 16, GL_RGBA8);
    const Status drawn = renderer->drawFrameInto(host.framebuffer.id(), 0, 0, 16, 16);
    ASSERT_FALSE(drawn);
    EXPECT_EQ(drawn.error().message, "drawFrameInto: no frame has been rendered yet");
    EXPECT_NO_GL_ERROR();
}

// Into an RGBA8 framebuffer (not sRGB) at the frame's size: the pixels toSrgb8(readFrame())
// gives, within one code (the GPU's pow and rounding against the CPU's).
TEST_F(HostFrame, DrawnIntoAHostFramebufferAsReadFrameEncodesIt) {
    ASSERT_TRUE(renderer->renderFrame(scene.cameras.front(), settings));
    const Image8 expected = toSrgb8(renderer->readFrame());
    HostTarget host(settings.width, settings.height, GL_RGBA8);
    const Status drawn =
        renderer->drawFrameInto(host.framebuffer.id(), 0, 0, settings.width, settings.height);
    ASSERT_TRUE(drawn) << drawn.error().message;
    const std::vector<std::uint8_t> got = host.read(settings.width, settings.height);
    ASSERT_EQ(got.size(), expected.rgba.size());
    int worst = 0;
    for (size_t i = 0; i < got.size(); ++i)
        worst = std::max(worst, std::abs(int(got[i]) - int(expected.rgba[i])));
    EXPECT_LE(worst, 1);
    EXPECT_NO_GL_ERROR();
}

// The texture handed over holds the frame readFrame reads (linear half floats).
TEST_F(HostFrame, TheFrameTextureIsTheFrame) {
    ASSERT_TRUE(renderer->renderFrame(scene.cameras.front(), settings));
    const LinearImage frame = renderer->readFrame();
    const GLuint texture = renderer->frameTexture();
    ASSERT_NE(texture, 0u);
    GLint width = 0, height = 0, format = 0;
    glGetTextureLevelParameteriv(texture, 0, GL_TEXTURE_WIDTH, &width);
    glGetTextureLevelParameteriv(texture, 0, GL_TEXTURE_HEIGHT, &height);
    glGetTextureLevelParameteriv(texture, 0, GL_TEXTURE_INTERNAL_FORMAT, &format);
    EXPECT_EQ(width, settings.width);
    EXPECT_EQ(height, settings.height);
    EXPECT_EQ(format, GL_RGBA16F);
    std::vector<float> texels(static_cast<size_t>(width) * height * 4);
    glGetTextureImage(texture, 0, GL_RGBA, GL_FLOAT, static_cast<GLsizei>(texels.size() * 4),
                      texels.data());
    // GL's row 0 is the bottom one, readFrame's the top.
    const size_t row = static_cast<size_t>(width) * 4;
    for (int y = 0; y < height; ++y)
        for (size_t i = 0; i < row; ++i)
            ASSERT_EQ(texels[y * row + i], frame.rgba[(height - 1 - y) * row + i]);
    EXPECT_NO_GL_ERROR();
}

TEST_F(HostFrame, RefusesAnEmptyRectangleAndAnIncompleteFramebuffer) {
    ASSERT_TRUE(renderer->renderFrame(scene.cameras.front(), settings));
    HostTarget host(16, 16, GL_RGBA8);
    EXPECT_EQ(renderer->drawFrameInto(host.framebuffer.id(), 0, 0, 0, 16).error().message,
              "drawFrameInto: the rectangle 0x16 is empty");
    gl::Framebuffer empty;
    EXPECT_FALSE(renderer->drawFrameInto(empty.id(), 0, 0, 16, 16));
    EXPECT_NO_GL_ERROR();
}

} // namespace
} // namespace vitrum
