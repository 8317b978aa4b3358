#include "vitrum/scene_io.h"

#include "support/test_files.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace vitrum {
namespace {

TEST(DefaultScene, HasTheFigureNineSet) {
    const Scene scene = makeDefaultScene();
    for (const char* name : {"overview", "cube", "mirror", "corner"})
        EXPECT_NE(scene.findCamera(name), nullptr) << name;
    const auto mirrors =
        std::count_if(scene.portals.begin(), scene.portals.end(),
                      [](const Portal& p) { return p.kind == PortalKind::Mirror; });
    const auto glass =
        std::count_if(scene.portals.begin(), scene.portals.end(), [](const Portal& p) {
            return p.kind == PortalKind::Glass && p.volume && p.ior == 1.5f;
        });
    EXPECT_EQ(mirrors, 1);
    EXPECT_EQ(glass, 6);
    EXPECT_EQ(scene.images.size(), 3u); // brick, tiles, checker
    EXPECT_FALSE(scene.lights.empty());
    // A closed room: every camera is inside the walls.
    const Bounds room = scene.bounds();
    for (const Camera& camera : scene.cameras)
        EXPECT_TRUE(room.contains(camera.position())) << camera.name;
}

TEST(DefaultScene, ExportedGlbLoadsBackTheSameScene) {
    const Scene scene = makeDefaultScene();
    const auto path = test::makeTempDir("default") / "default.glb";
    ASSERT_TRUE(saveSceneGlb(scene, path));
    Result<Scene> loaded = loadScene(path);
    ASSERT_TRUE(loaded) << loaded.error().message;
    EXPECT_EQ(loaded->triangleCount(), scene.triangleCount());
    EXPECT_EQ(loaded->portals.size(), scene.portals.size());
    EXPECT_EQ(loaded->cameras.size(), scene.cameras.size());
    EXPECT_EQ(loaded->lights.size(), scene.lights.size());
    ASSERT_EQ(loaded->images.size(), scene.images.size());
    for (size_t i = 0; i < scene.images.size(); ++i)
        EXPECT_EQ(loaded->images[i].rgba, scene.images[i].rgba) << "image " << i;
    ASSERT_EQ(loaded->materials.size(), scene.materials.size());
    for (size_t i = 0; i < scene.materials.size(); ++i)
        EXPECT_EQ(loaded->materials[i].kind, scene.materials[i].kind) << scene.materials[i].name;
    for (size_t i = 0; i < scene.cameras.size(); ++i) {
        EXPECT_EQ(loaded->cameras[i].name, scene.cameras[i].name);
        EXPECT_NEAR(glm::distance(loaded->cameras[i].position(), scene.cameras[i].position()), 0.0f,
                    1e-5f);
        EXPECT_NEAR(glm::dot(loaded->cameras[i].forward(), scene.cameras[i].forward()), 1.0f,
                    1e-5f);
    }
    EXPECT_NEAR(loaded->settings.ambient.r, scene.settings.ambient.r, 1e-6f);
}

} // namespace
} // namespace vitrum
