#include "support/test_scenes.h"
#include "vitrum/log.h"
#include "vitrum/scene_io.h"
#include "vitrum/shapes.h"

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace vitrum {
namespace {

using test::glassVolume;
using test::mirrorMaterial;

Scene sceneWith(Primitive primitive, Material material, const glm::mat4& world = glm::mat4(1)) {
    Scene scene;
    scene.source = "test";
    primitive.material = 0;
    scene.materials.push_back(material);
    scene.meshes.push_back({"mesh", {std::move(primitive)}});
    scene.instances.push_back({"object", -1, 0, world, 0, {}});
    EXPECT_TRUE(finalizeScene(scene));
    return scene;
}

TEST(Portals, GlassBoxHasSixFacesOfFourCornersWithOutwardNormals) {
    const Scene scene = sceneWith(makeBox({1.0f, 2.0f, 3.0f}, 0), glassVolume(),
                                  glm::translate(glm::mat4(1.0f), {5.0f, 0.0f, 0.0f}));
    ASSERT_EQ(scene.portals.size(), 6u);
    float totalArea = 0.0f;
    for (const Portal& p : scene.portals) {
        EXPECT_EQ(p.kind, PortalKind::Glass);
        EXPECT_TRUE(p.volume);
        EXPECT_FLOAT_EQ(p.ior, 1.5f);
        EXPECT_EQ(p.outline.size(), 4u) << p.name;
        EXPECT_EQ(p.triangles.size(), 2u) << p.name;
        // Outward: the box's centre (5, 0, 0) lies behind every face.
        EXPECT_LT(p.plane.signedDistance({5.0f, 0.0f, 0.0f}), 0.0f) << p.name;
        for (const glm::vec3& corner : p.outline)
            EXPECT_NEAR(p.plane.signedDistance(corner), 0.0f, 1e-5f);
        totalArea += p.area;
    }
    EXPECT_NEAR(totalArea, 2.0f * (1 * 2 + 2 * 3 + 1 * 3), 1e-4f);
}

TEST(Portals, TwentyFourSidedCylinderHasTwentySixPortals) {
    const Scene scene = sceneWith(makeCylinder(0.5f, 1.0f, 24, 0), glassVolume());
    ASSERT_EQ(scene.portals.size(), 26u);
    const auto caps = std::count_if(scene.portals.begin(), scene.portals.end(),
                                    [](const Portal& p) { return p.outline.size() == 24; });
    EXPECT_EQ(caps, 2);
    const auto sides = std::count_if(scene.portals.begin(), scene.portals.end(),
                                     [](const Portal& p) { return p.outline.size() == 4; });
    EXPECT_EQ(sides, 24);
}

TEST(Portals, OutlineRunsCounterClockwiseAboutTheNormal) {
    const Scene scene = sceneWith(makeQuad(2.0f, 1.0f, 0), mirrorMaterial());
    ASSERT_EQ(scene.portals.size(), 1u);
    const Portal& p = scene.portals[0];
    EXPECT_EQ(p.kind, PortalKind::Mirror);
    EXPECT_FALSE(p.volume);
    EXPECT_NEAR(p.area, 2.0f, 1e-6f);
    EXPECT_NEAR(p.plane.normal.z, 1.0f, 1e-6f);
    glm::vec3 sum(0.0f);
    for (size_t i = 0; i < p.outline.size(); ++i)
        sum += glm::cross(p.outline[i], p.outline[(i + 1) % p.outline.size()]);
    EXPECT_GT(glm::dot(sum, p.plane.normal), 0.0f);
}

TEST(Portals, MirroringTransformKeepsNormalsOutward) {
    const Scene scene =
        sceneWith(makeBox(glm::vec3(1.0f), 0), glassVolume(),
                  glm::scale(glm::translate(glm::mat4(1.0f), {0, 3, 0}), {-1.0f, 1.0f, 1.0f}));
    ASSERT_EQ(scene.portals.size(), 6u);
    for (const Portal& p : scene.portals)
        EXPECT_LT(p.plane.signedDistance({0.0f, 3.0f, 0.0f}), 0.0f) << p.name;
}

TEST(Portals, NonPlanarMeshSplitsAtEveryFold) {
    // A tent: two rectangles meeting at a ridge, 90° apart, sharing an edge.
    Primitive tent;
    const glm::vec3 corners[6] = {{-1, 0, 0},  {0, 1, 0},  {1, 0, 0},
                                  {-1, 0, -2}, {0, 1, -2}, {1, 0, -2}};
    for (const glm::vec3& c : corners)
        tent.vertices.push_back({c, {0, 1, 0}, {0, 0}, glm::vec4(1)});
    tent.indices = {0, 1, 4, 0, 4, 3, 1, 2, 5, 1, 5, 4};
    const Scene scene = sceneWith(tent, mirrorMaterial());
    ASSERT_EQ(scene.portals.size(), 2u);
    for (const Portal& p : scene.portals)
        EXPECT_NEAR(p.area, std::sqrt(2.0f) * 2.0f, 1e-5f);
}

TEST(Portals, SphereGivesOnePortalPerFlatFace) {
    // 8 slices × 4 stacks: the polar rows are triangles, the middle rows flat quads.
    const Scene scene = sceneWith(makeSphere(1.0f, 8, 4, 0), mirrorMaterial());
    EXPECT_EQ(scene.portals.size(), 8u * 4u);
}

TEST(Portals, CoplanarButSeparateFacesAreSeparatePortals) {
    Primitive two = makeQuad(1.0f, 1.0f, 0);
    Primitive other = makeQuad(1.0f, 1.0f, 0);
    for (Vertex& v : other.vertices)
        v.position.x += 3.0f;
    for (std::uint32_t i : other.indices)
        two.indices.push_back(i + 4);
    two.vertices.insert(two.vertices.end(), other.vertices.begin(), other.vertices.end());
    const Scene scene = sceneWith(two, mirrorMaterial());
    EXPECT_EQ(scene.portals.size(), 2u);
}

TEST(Portals, OpaqueMaterialsMakeNoPortalsAndDegenerateFacesAreSkipped) {
    Material lit;
    lit.kind = MaterialKind::Lit;
    EXPECT_TRUE(sceneWith(makeBox(glm::vec3(1.0f), 0), lit).portals.empty());

    Primitive sliver;
    for (const glm::vec3& c : {glm::vec3(0, 0, 0), glm::vec3(1, 0, 0), glm::vec3(2, 0, 0)})
        sliver.vertices.push_back({c, {0, 1, 0}, {0, 0}, glm::vec4(1)});
    sliver.indices = {0, 1, 2};
    std::vector<std::string> warnings;
    setLogSink([&](LogLevel level, std::string_view message) {
        if (level == LogLevel::Warning)
            warnings.emplace_back(message);
    });
    EXPECT_TRUE(sceneWith(sliver, mirrorMaterial()).portals.empty());
    setLogSink({});
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_EQ(warnings[0],
              "test: object: 1 zero-area faces of its mirror mesh belong to no portal; skipped");
}

TEST(Portals, SceneWithoutCellsIsOneCell) {
    const Scene scene = sceneWith(makeBox(glm::vec3(1.0f), 0), glassVolume());
    ASSERT_EQ(scene.cells.size(), 1u);
    EXPECT_EQ(scene.cells[0].name, "");
    EXPECT_TRUE(scene.cells[0].bounds.contains({0.5f, 0.5f, 0.5f}));
}

} // namespace
} // namespace vitrum
