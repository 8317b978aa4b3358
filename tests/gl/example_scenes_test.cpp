// The example scenes in scenes/ load and render as their files say.
#include "gl/gl_environment.h"
#include "support/test_scenes.h"
#include "vitrum/renderer.h"
#include "vitrum/scene_io.h"

#include <cmath>

namespace vitrum {
namespace {

const std::string kScenes = std::string(VITRUM_SOURCE_DIR) + "/scenes/";

// Where a world point lands in the image, pixel coordinates with row 0 at the top.
glm::vec2 project(const Camera& camera, glm::vec3 world, int width, int height) {
    const glm::vec3 eye = glm::inverse(camera.world) * glm::vec4(world, 1.0f);
    const float f = 1.0f / std::tan(0.5f * camera.yfov);
    const float aspect = static_cast<float>(width) / height;
    const glm::vec2 ndc(f / aspect * eye.x / -eye.z, f * eye.y / -eye.z);
    return {0.5f * (ndc.x + 1.0f) * width, 0.5f * (1.0f - ndc.y) * height};
}

TEST(ExampleScenes, UnlitPanelsShowTheirExactColoursOnTheBackground) {
    Result<Scene> scene = loadScene(kScenes + "unlit_panels.gltf");
    ASSERT_TRUE(scene) << scene.error().message;
    ASSERT_EQ(scene->cameras.size(), 1u);
    const Camera& camera = scene->cameras[0];
    Result<std::unique_ptr<Renderer>> renderer = Renderer::create(*scene);
    ASSERT_TRUE(renderer);
    ASSERT_TRUE((*renderer)->renderFrame(camera, test::sized(320, 180, 0)));
    const Image8 image = toSrgb8((*renderer)->readFrame());
    EXPECT_NO_GL_ERROR();
    // Panel centres at x = -1.2, 0, 1.2 on z = -3; colours red, green and linear 0.2158605,
    // which is sRGB code 128; the background 0.05 linear is code 63.
    const glm::u8vec3 expected[3] = {{255, 0, 0}, {0, 255, 0}, {128, 128, 128}};
    for (int i = 0; i < 3; ++i) {
        const glm::vec2 p = project(camera, {(i - 1) * 1.2f, 0.0f, -3.0f}, 320, 180);
        const std::uint8_t* pixel = image.pixel(static_cast<int>(p.x), static_cast<int>(p.y));
        for (int c = 0; c < 3; ++c)
            EXPECT_EQ(pixel[c], expected[i][c]) << "panel " << i << " channel " << c;
    }
    EXPECT_EQ(image.pixel(2, 2)[2], 63);
    EXPECT_EQ(image.pixel(2, 2)[0], 0);
}

TEST(ExampleScenes, BlenderRoomLoadsItsHierarchyMaterialsLightsAndCamera) {
    Result<Scene> scene = loadScene(kScenes + "blender_room.glb");
    ASSERT_TRUE(scene) << scene.error().message;
    EXPECT_NE(scene->findCamera("Camera"), nullptr);
    EXPECT_EQ(scene->lights.size(), 2u);
    // The glass slab is a child of the rotated table: six faces, a closed volume of n = 1.45.
    int glassFaces = 0, mirrors = 0;
    for (const Portal& portal : scene->portals) {
        glassFaces += portal.kind == PortalKind::Glass && portal.volume && portal.ior == 1.45f;
        mirrors += portal.kind == PortalKind::Mirror;
    }
    EXPECT_EQ(glassFaces, 6);
    EXPECT_EQ(mirrors, 1);
    Result<std::unique_ptr<Renderer>> renderer = Renderer::create(*scene);
    ASSERT_TRUE(renderer);
    RenderSettings settings = test::sized(64, 36);
    settings.maxDepth = 0;
    Result<FrameStats> stats = (*renderer)->renderFrame(*scene->findCamera("Camera"), settings);
    ASSERT_TRUE(stats);
    // Only the slab's faces turned away from the camera are hidden.
    EXPECT_EQ(stats->trianglesDrawn, scene->triangleCount() - 6);
    EXPECT_NO_GL_ERROR();
}

} // namespace
} // namespace vitrum
