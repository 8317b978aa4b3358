// The example scenes that scenes/make_examples.py writes load with the portals, cameras and
// lights their description promises. Rendering them is the GL tests' business.
#include "vitrum/scene_io.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace vitrum {
namespace {

const std::string kScenes = std::string(VITRUM_SOURCE_DIR) + "/scenes/";

struct ExampleScene {
    const char* file;
    int mirrors;
    int glassFaces; // faces of closed volumes of index `ior`
    float ior;
    std::vector<const char*> cameras;
};

// World bounds of the vertices of the instance named `name`; empty when there is none.
Bounds instanceBounds(const Scene& scene, const std::string& name) {
    Bounds bounds;
    for (const Instance& instance : scene.instances) {
        if (instance.name != name)
            continue;
        for (const Primitive& primitive :
             scene.meshes[static_cast<std::size_t>(instance.mesh)].primitives)
            for (const Vertex& v : primitive.vertices)
                bounds.add(glm::vec3(instance.world * glm::vec4(v.position, 1.0f)));
    }
    return bounds;
}

TEST(ExampleScenesLoad, EachHasItsPortalsCamerasAndLights) {
    const ExampleScene examples[] = {
        {"glass_cube.glb", 0, 6, 1.5f, {"front", "corner"}},
        {"glass_cylinder.glb", 0, 26, 1.5f, {"front"}},
        {"glass_prism.glb", 1, 8, 1.5f, {"front", "above", "in_mirror"}},
        {"water_pool.glb", 0, 6, 1.333f, {"above", "grazing", "under_water"}},
        {"facing_mirrors.glb", 2, 0, 1.0f, {"corridor"}},
        {"glass_slab.glb", 0, 6, 1.5f, {"deg0", "deg30", "deg60"}},
    };
    for (const ExampleScene& example : examples) {
        SCOPED_TRACE(example.file);
        Result<Scene> scene = loadScene(kScenes + example.file);
        ASSERT_TRUE(scene) << scene.error().message;
        int mirrors = 0, glassFaces = 0;
        for (const Portal& portal : scene->portals) {
            mirrors += portal.kind == PortalKind::Mirror;
            glassFaces +=
                portal.kind == PortalKind::Glass && portal.volume && portal.ior == example.ior;
        }
        EXPECT_EQ(mirrors, example.mirrors);
        EXPECT_EQ(glassFaces, example.glassFaces);
        EXPECT_EQ(scene->portals.size(), static_cast<std::size_t>(mirrors + glassFaces));
        EXPECT_EQ(scene->cameras.size(), example.cameras.size());
        for (const char* camera : example.cameras)
            EXPECT_NE(scene->findCamera(camera), nullptr) << camera;
        EXPECT_FALSE(scene->lights.empty());
        EXPECT_FALSE(scene->images.empty());
    }
}

TEST(ExampleScenesLoad, PoolWaterKeepsClearOfTheBasinAndHoldsTheUnderWaterEye) {
    Result<Scene> scene = loadScene(kScenes + "water_pool.glb");
    ASSERT_TRUE(scene) << scene.error().message;
    const Bounds water = instanceBounds(*scene, "Water");
    const Bounds basin = instanceBounds(*scene, "Basin");
    ASSERT_FALSE(water.empty());
    ASSERT_FALSE(basin.empty());
    // SCENES.md: volumes do not touch; the file keeps 1 mm between water and tiles.
    for (int axis = 0; axis < 3; ++axis) {
        EXPECT_GE(water.min[axis] - basin.min[axis], 0.0009f) << "axis " << axis;
        EXPECT_GE(basin.max[axis] - water.max[axis], 0.0009f) << "axis " << axis;
    }
    const Camera* eye = scene->findCamera("under_water");
    ASSERT_NE(eye, nullptr);
    EXPECT_TRUE(water.contains(eye->position()));
    // It looks up, towards the surface.
    EXPECT_GT(eye->forward().y, 0.0f);
}

} // namespace
} // namespace vitrum
