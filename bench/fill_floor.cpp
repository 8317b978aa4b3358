// The rasterizer's floor: what drawing a frame costs on this GL when every pixel is textured
// once and nothing else is done, measured with GL alone (no vitrum renderer). A renderer that
// textures every pixel of a frame, as vitrum and three.js do on the peer room, cannot draw it
// in less; BENCHMARKS.md holds its frame times against these. Run on purpose, never by ctest:
//   build/bench/vitrum_fill_floor [WIDTHxHEIGHT] [IMAGE_SIDE] [IMAGES]
// (default 1280x720, 256, 12: the peer room's frame, mirror images and mirrors).
#include "vitrum/context.h"

#include <epoxy/gl.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace {

// The whole target in `cells` x `cells` squares of two triangles each, the texture repeated
// `uvScale` times across its width (and as often a texel, down it): magnified or minified as the
// scale says.
constexpr const char* kVertexShader = R"(#version 450
layout(location = 0) uniform vec2 uvScale;
layout(location = 1) uniform int cells;
out vec2 uv;
const ivec2 kCorners[6] = ivec2[6](ivec2(0, 0), ivec2(1, 0), ivec2(1, 1), ivec2(0, 0),
                                   ivec2(1, 1), ivec2(0, 1));
void main() {
    int cell = gl_VertexID / 6;
    ivec2 corner = ivec2(cell % cells, cell / cells) + kCorners[gl_VertexID % 6];
    vec2 p = vec2(corner) / float(cells);
    uv = p * uvScale;
    gl_Position = vec4(p * 2.0 - 1.0, 0.5, 1.0);
})";

constexpr const char* kFragmentShader = R"(#version 450
layout(binding = 0) uniform sampler2D base;
in vec2 uv;
out vec4 colour;
void main() { colour = texture(base, uv); })";

GLuint compile(GLenum stage, const char* source) {
    const GLuint shader = glCreateShader(stage);
    glShaderSource(shader, 1, &source, nullptr);
    glCompileShader(shader);
    return shader;
}

// A colour (RGBA16F) and depth (32F) target, as vitrum's frame and portal images are.
struct Target {
    GLuint framebuffer = 0, colour = 0, depth = 0;
    int width = 0, height = 0;
    Target(int w, int h) : width(w), height(h) {
        glCreateFramebuffers(1, &framebuffer);
        glCreateTextures(GL_TEXTURE_2D, 1, &colour);
        glTextureStorage2D(colour, 1, GL_RGBA16F, w, h);
        glCreateRenderbuffers(1, &depth);
        glNamedRenderbufferStorage(depth, GL_DEPTH_COMPONENT32F, w, h);
        glNamedFramebufferTexture(framebuffer, GL_COLOR_ATTACHMENT0, colour, 0);
        glNamedFramebufferRenderbuffer(framebuffer, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth);
    }
    // Cleared, then one textured pass over all of it in `cells`² squares.
    void draw(GLuint texture, float uvScale, int cells = 1) const {
        const float background[4] = {0.0f, 0.0f, 0.0f, 1.0f}, farDepth = 1.0f;
        glClearNamedFramebufferfv(framebuffer, GL_COLOR, 0, background);
        glClearNamedFramebufferfv(framebuffer, GL_DEPTH, 0, &farDepth);
        glBindFramebuffer(GL_FRAMEBUFFER, framebuffer);
        glViewport(0, 0, width, height);
        glBindTextureUnit(0, texture);
        glUniform2f(0, uvScale, uvScale * static_cast<float>(height) / static_cast<float>(width));
        glUniform1i(1, cells);
        glDrawArrays(GL_TRIANGLES, 0, 6 * cells * cells);
    }
};

// Median milliseconds of `draw` over 40 frames after 5, each finished before the next.
template <class Draw> double medianMs(Draw draw) {
    std::vector<double> ms;
    for (int frame = 0; frame < 45; ++frame) {
        const auto start = std::chrono::steady_clock::now();
        draw();
        glFinish();
        if (frame >= 5)
            ms.push_back(
                std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                    .count());
    }
    std::nth_element(ms.begin(), ms.begin() + ms.size() / 2, ms.end());
    return ms[ms.size() / 2];
}

} // namespace

int main(int argc, char** argv) {
    int width = 1280, height = 720;
    if (argc > 1 && std::sscanf(argv[1], "%dx%d", &width, &height) != 2) {
        std::fprintf(stderr, "vitrum_fill_floor: size %s: expected WIDTHxHEIGHT\n", argv[1]);
        return 2;
    }
    const int side = argc > 2 ? std::atoi(argv[2]) : 256;
    const int images = argc > 3 ? std::atoi(argv[3]) : 12;
    if (width < 1 || height < 1 || width > 8192 || height > 8192 || side < 16 || side > 4096 ||
        images < 0 || images > 64) {
        std::fprintf(stderr, "vitrum_fill_floor: expected a size up to 8192x8192, an image side "
                             "of 16 to 4096 and 0 to 64 images\n");
        return 2;
    }
    vitrum::keepFreedMemory();
    vitrum::Result<std::unique_ptr<vitrum::Context>> context =
        vitrum::createHeadlessContext({.debug = false});
    if (!context) {
        std::fprintf(stderr, "vitrum_fill_floor: %s\n", context.error().message.c_str());
        return 1;
    }
    const vitrum::ContextInfo& info = (*context)->info();

    // The peer room's textures: 256² sRGB with a full mip chain, filtered trilinearly and
    // repeated (glTF's minFilter 9987); texels of a hashed pattern, so that no cache holds them.
    constexpr int kTexture = 256;
    GLuint texture = 0;
    glCreateTextures(GL_TEXTURE_2D, 1, &texture);
    glTextureStorage2D(texture, 9, GL_SRGB8_ALPHA8, kTexture, kTexture);
    std::vector<unsigned> texels(kTexture * kTexture);
    for (std::size_t i = 0; i < texels.size(); ++i)
        texels[i] = static_cast<unsigned>(i * 2654435761u) | 0xff000000u;
    glTextureSubImage2D(texture, 0, 0, 0, kTexture, kTexture, GL_RGBA, GL_UNSIGNED_BYTE,
                        texels.data());
    glGenerateTextureMipmap(texture);
    glTextureParameteri(texture, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
    glTextureParameteri(texture, GL_TEXTURE_MAG_FILTER, GL_LINEAR);

    const GLuint program = glCreateProgram();
    glAttachShader(program, compile(GL_VERTEX_SHADER, kVertexShader));
    glAttachShader(program, compile(GL_FRAGMENT_SHADER, kFragmentShader));
    glLinkProgram(program);
    GLint linked = 0;
    glGetProgramiv(program, GL_LINK_STATUS, &linked);
    if (!linked) {
        std::fprintf(stderr, "vitrum_fill_floor: the shaders did not link\n");
        return 1;
    }
    glUseProgram(program);
    GLuint vertexArray = 0;
    glCreateVertexArrays(1, &vertexArray);
    glBindVertexArray(vertexArray);
    glEnable(GL_DEPTH_TEST);

    const Target frame(width, height);
    std::vector<Target> portalImages;
    for (int i = 0; i < images; ++i)
        portalImages.emplace_back(side, side);
    // Half a repeat across the frame: every pixel magnifies the texture, one bilinear lookup,
    // the least a trilinear texture costs; 4 texels a pixel: minified, two mip levels.
    const auto repeats = [&](int pixels, float texelsPerPixel) {
        return texelsPerPixel * static_cast<float>(pixels) / kTexture;
    };
    const double frameMs = medianMs([&] { frame.draw(texture, repeats(width, 0.5f)); });
    const double frameMinifiedMs = medianMs([&] { frame.draw(texture, repeats(width, 4.0f)); });
    // As many triangles as the peer room has (2,768), in a grid: each triangle's edge blocks
    // of pixels are shaded once for every triangle they touch.
    constexpr int kGrid = 37;
    const double gridMs = medianMs([&] { frame.draw(texture, repeats(width, 0.5f), kGrid); });
    // The images drawn first, then the frame, as portal images are.
    const auto withImages = [&](float texelsPerPixel) {
        return medianMs([&] {
            for (const Target& image : portalImages)
                image.draw(texture, repeats(side, texelsPerPixel));
            frame.draw(texture, repeats(width, 0.5f));
        });
    };
    const double imagesMs = withImages(0.5f), imagesMinifiedMs = withImages(4.0f);

    std::printf("> The rasterizer's floor (bench/fill_floor.cpp): %s, %s; each target cleared, "
                "then every pixel textured once\n>\n",
                info.renderer.c_str(), info.version.c_str());
    std::printf("> | what is drawn | ms (median of 40 frames) |\n> |---|---|\n");
    std::printf("> | the %dx%d frame, the texture magnified (bilinear) | %.2f |\n", width, height,
                frameMs);
    std::printf("> | the %dx%d frame, the texture minified (trilinear) | %.2f |\n", width, height,
                frameMinifiedMs);
    std::printf("> | the %dx%d frame in %d triangles (a %dx%d grid), magnified | %.2f |\n", width,
                height, 2 * kGrid * kGrid, kGrid, kGrid, gridMs);
    std::printf("> | %d images of %d², magnified, then the frame, magnified | %.2f |\n", images,
                side, imagesMs);
    std::printf("> | %d images of %d², minified, then the frame, magnified | %.2f |\n", images,
                side, imagesMinifiedMs);
    if (images > 0)
        std::printf(">\n> fps with the images ÷ fps without, at most: %.2f (magnified), %.2f "
                    "(minified)\n",
                    frameMs / imagesMs, frameMs / imagesMinifiedMs);
    return 0;
}
