#include "vitrum/image.h"
#include "vitrum/scene_io.h"

#include "scene/gltf_builder.h"
#include "support/test_files.h"
#include "support/test_images.h"

#include <gtest/gtest.h>

#include <map>

#include <glm/gtc/matrix_transform.hpp>

#include <cmath>
#include <functional>
#include <sys/stat.h>

namespace vitrum {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using test::GltfBuilder;

std::vector<std::uint8_t> toBytes(std::string_view text) {
    return std::vector<std::uint8_t>(text.begin(), text.end());
}

// Loads the builder's document as a .gltf file of its own (buffer as a data: URI).
Result<Scene> loadBuilt(const GltfBuilder& b, const std::string& tag) {
    const fs::path path = test::makeTempDir(tag) / "scene.gltf";
    test::writeFile(path, b.gltf());
    return loadScene(path);
}

std::string pngBytes(const Image8& image) {
    const std::vector<std::uint8_t> png = encodePng(image);
    return std::string(png.begin(), png.end());
}

void expectMatrixNear(const glm::mat4& actual, const glm::mat4& expected) {
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            EXPECT_NEAR(actual[c][r], expected[c][r], 1e-5f) << "column " << c << " row " << r;
}

std::vector<std::uint32_t> triangleOf(const Primitive& p, std::size_t t) {
    return {p.indices[3 * t], p.indices[3 * t + 1], p.indices[3 * t + 2]};
}

TEST(LoaderScene, TwoLevelHierarchyGivesWorldMatrices) {
    GltfBuilder b;
    const int mesh = b.addTriangleMesh();
    const int child = b.addNode({{"name", "Child"},
                                 {"mesh", mesh},
                                 {"rotation", {0.0, 0.7071067811865476, 0.0, 0.7071067811865476}},
                                 {"scale", {2.0, 2.0, 2.0}}},
                                false);
    b.addNode({{"name", "Parent"},
               {"mesh", mesh},
               {"translation", {1.0, 2.0, 3.0}},
               {"children", {child}}});
    b.addNode({{"matrix", {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 5, 6, 7, 1}}, {"mesh", mesh}});
    Result<Scene> scene = loadBuilt(b, "hierarchy");
    ASSERT_TRUE(scene) << scene.error().message;
    ASSERT_EQ(scene->instances.size(), 3u);
    EXPECT_EQ(scene->meshes.size(), 1u);

    const glm::mat4 parentWorld = glm::translate(glm::mat4(1.0f), {1, 2, 3});
    const glm::mat4 childWorld = parentWorld *
                                 glm::rotate(glm::mat4(1.0f), glm::radians(90.0f), {0, 1, 0}) *
                                 glm::scale(glm::mat4(1.0f), {2, 2, 2});
    EXPECT_EQ(scene->instances[0].name, "Parent");
    expectMatrixNear(scene->instances[0].world, parentWorld);
    EXPECT_EQ(scene->instances[1].name, "Child");
    expectMatrixNear(scene->instances[1].world, childWorld);
    EXPECT_EQ(scene->instances[2].name, "nodes[2]");
    expectMatrixNear(scene->instances[2].world, glm::translate(glm::mat4(1.0f), {5, 6, 7}));
    // (1, 0, 0) of the child: scaled to 2, turned to -Z, moved by (1, 2, 3).
    const glm::vec4 p = scene->instances[1].world * glm::vec4(1, 0, 0, 1);
    EXPECT_NEAR(glm::distance(glm::vec3(p), glm::vec3(1, 2, 1)), 0.0f, 1e-5f);
}

TEST(LoaderScene, IndicesOfEveryUnsignedTypeReadTheSame) {
    for (int type : {test::kUnsignedByte, test::kUnsignedShort, test::kUnsignedInt}) {
        GltfBuilder b;
        const int positions = b.addFloats({0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0}, "VEC3", 3);
        const std::vector<std::uint32_t> values = {0, 1, 2, 2, 1, 3};
        std::string bytes;
        for (std::uint32_t v : values) {
            const int size = type == test::kUnsignedByte ? 1 : type == test::kUnsignedShort ? 2 : 4;
            for (int k = 0; k < size; ++k)
                bytes += static_cast<char>(v >> (8 * k) & 0xff);
        }
        const int indices = b.addAccessor(bytes, type, "SCALAR", values.size());
        const int mesh = b.addMesh(positions, indices);
        b.doc["meshes"][mesh]["primitives"][0]["attributes"]["NORMAL"] =
            b.addFloats({0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1}, "VEC3", 3);
        b.addNode({{"mesh", mesh}});
        Result<Scene> scene = loadBuilt(b, "indices");
        ASSERT_TRUE(scene) << scene.error().message;
        const Primitive& p = scene->meshes[0].primitives[0];
        EXPECT_EQ(p.indices, values) << "componentType " << type;
        EXPECT_EQ(p.vertices.size(), 4u);
    }
}

// A primitive with NORMAL keeps its vertices, so the unrolled indices show directly.
Primitive loadModeWithNormals(int mode, const std::vector<float>& positions,
                              const std::string& tag) {
    GltfBuilder b;
    const int pos = b.addFloats(positions, "VEC3", 3);
    std::vector<float> normals;
    for (std::size_t i = 0; i < positions.size() / 3; ++i)
        normals.insert(normals.end(), {0, 0, 1});
    const int mesh = b.addMesh(pos, -1, -1, mode);
    b.doc["meshes"][mesh]["primitives"][0]["attributes"]["NORMAL"] =
        b.addFloats(normals, "VEC3", 3);
    b.addNode({{"mesh", mesh}});
    Result<Scene> scene = loadBuilt(b, tag);
    EXPECT_TRUE(scene) << scene.error().message;
    return scene ? scene->meshes[0].primitives[0] : Primitive{};
}

TEST(LoaderScene, TriangleStripUnrollsWithAlternatingWinding) {
    const Primitive p =
        loadModeWithNormals(5, {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0, 0, 2, 0}, "strip");
    ASSERT_EQ(p.indices.size(), 9u);
    EXPECT_EQ(triangleOf(p, 0), (std::vector<std::uint32_t>{0, 1, 2}));
    EXPECT_EQ(triangleOf(p, 1), (std::vector<std::uint32_t>{1, 3, 2}));
    EXPECT_EQ(triangleOf(p, 2), (std::vector<std::uint32_t>{2, 3, 4}));
}

TEST(LoaderScene, TriangleFanUnrollsAroundTheFirstVertex) {
    const Primitive p =
        loadModeWithNormals(6, {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, -1, 1, 0}, "fan");
    ASSERT_EQ(p.indices.size(), 9u);
    EXPECT_EQ(triangleOf(p, 0), (std::vector<std::uint32_t>{1, 2, 0}));
    EXPECT_EQ(triangleOf(p, 1), (std::vector<std::uint32_t>{2, 3, 0}));
    EXPECT_EQ(triangleOf(p, 2), (std::vector<std::uint32_t>{3, 4, 0}));
}

TEST(LoaderScene, MissingNormalsBecomeFlatFaceNormals) {
    GltfBuilder b;
    // A quad of two triangles sharing an edge, facing -Y (counter-clockwise seen from below).
    const int pos = b.addFloats({0, 0, 0, 1, 0, 0, 0, 0, 1, 1, 0, 1}, "VEC3", 3);
    const int idx = b.addAccessor(test::bytesOf(std::vector<std::uint16_t>{0, 1, 2, 2, 1, 3}),
                                  test::kUnsignedShort, "SCALAR", 6);
    b.addNode({{"mesh", b.addMesh(pos, idx)}});
    Result<Scene> scene = loadBuilt(b, "normals");
    ASSERT_TRUE(scene) << scene.error().message;
    const Primitive& p = scene->meshes[0].primitives[0];
    ASSERT_EQ(p.vertices.size(), 6u); // flat: no corner shared
    ASSERT_EQ(p.indices.size(), 6u);
    for (const Vertex& v : p.vertices) {
        EXPECT_NEAR(v.normal.x, 0.0f, 1e-6f);
        EXPECT_NEAR(v.normal.y, -1.0f, 1e-6f);
        EXPECT_NEAR(v.normal.z, 0.0f, 1e-6f);
    }
    EXPECT_EQ(p.vertices[p.indices[5]].position, glm::vec3(1, 0, 1));
}

TEST(LoaderScene, NormalizedUnsignedColorsAndTexcoords) {
    GltfBuilder b;
    const int mesh = b.addTriangleMesh();
    auto& attributes = b.doc["meshes"][mesh]["primitives"][0]["attributes"];
    const std::string rgba = {'\xff', '\x00', '\x80', '\xff', '\x00', '\xff',
                              '\x00', '\x33', '\x00', '\x00', '\xff', '\x00'};
    attributes["COLOR_0"] = b.addAccessor(rgba, test::kUnsignedByte, "VEC4", 3, true);
    attributes["TEXCOORD_0"] =
        b.addAccessor(test::bytesOf(std::vector<std::uint16_t>{0, 65535, 65535, 0, 32768, 32768}),
                      test::kUnsignedShort, "VEC2", 3, true);
    b.addNode({{"mesh", mesh}});
    Result<Scene> scene = loadBuilt(b, "colors");
    ASSERT_TRUE(scene) << scene.error().message;
    const Primitive& p = scene->meshes[0].primitives[0];
    // Flat normals de-index the triangle, in order.
    ASSERT_EQ(p.vertices.size(), 3u);
    EXPECT_NEAR(glm::distance(p.vertices[0].color, glm::vec4(1, 0, 128 / 255.0f, 1)), 0, 1e-6f);
    EXPECT_NEAR(glm::distance(p.vertices[1].color, glm::vec4(0, 1, 0, 0.2f)), 0, 1e-6f);
    EXPECT_NEAR(glm::distance(p.vertices[0].uv, glm::vec2(0, 1)), 0, 1e-6f);
    EXPECT_NEAR(glm::distance(p.vertices[2].uv, glm::vec2(32768 / 65535.0f)), 0, 1e-6f);
}

struct MaterialCase {
    const char* name;
    json material;
    MaterialKind expected;
};

TEST(LoaderScene, MaterialsAreClassifiedGlassUnlitMirrorLitInThatOrder) {
    const json unlit = {{"KHR_materials_unlit", json::object()}};
    const json transmission = {{"transmissionFactor", 0.5}};
    const json mirror = {{"metallicFactor", 1.0}, {"roughnessFactor", 0.0}};
    const MaterialCase cases[] = {
        {"plain", json::object(), MaterialKind::Lit},
        {"unlit", {{"extensions", unlit}}, MaterialKind::Unlit},
        {"mirror", {{"pbrMetallicRoughness", mirror}}, MaterialKind::Mirror},
        {"mirror at the limits",
         {{"pbrMetallicRoughness", {{"metallicFactor", 0.99}, {"roughnessFactor", 0.01}}}},
         MaterialKind::Mirror},
        {"not metallic enough",
         {{"pbrMetallicRoughness", {{"metallicFactor", 0.98}, {"roughnessFactor", 0.0}}}},
         MaterialKind::Lit},
        {"mirror with a metallic-roughness texture",
         {{"pbrMetallicRoughness",
           {{"metallicFactor", 1.0},
            {"roughnessFactor", 0.0},
            {"metallicRoughnessTexture", {{"index", 0}}}}}},
         MaterialKind::Lit},
        {"glass",
         {{"extensions", {{"KHR_materials_transmission", transmission}}}},
         MaterialKind::Glass},
        {"zero transmission",
         {{"extensions", {{"KHR_materials_transmission", {{"transmissionFactor", 0.0}}}}}},
         MaterialKind::Lit},
        {"unlit mirror",
         {{"pbrMetallicRoughness", mirror}, {"extensions", unlit}},
         MaterialKind::Unlit},
        {"unlit glass",
         {{"pbrMetallicRoughness", mirror},
          {"extensions",
           {{"KHR_materials_unlit", json::object()},
            {"KHR_materials_transmission", transmission}}}},
         MaterialKind::Glass},
    };
    GltfBuilder b;
    b.doc["images"] = json::array(
        {{{"uri", "data:image/png;base64," + test::base64(pngBytes(Image8{1, 1, {1, 2, 3, 4}}))}}});
    b.doc["textures"] = json::array({{{"source", 0}}});
    for (const MaterialCase& c : cases) {
        json material = c.material;
        material["name"] = c.name;
        const int m = b.push("materials", material);
        b.addNode({{"mesh", b.addTriangleMesh(m)}});
    }
    // Two primitives without a material share one default.
    b.addNode({{"mesh", b.addTriangleMesh()}});
    b.addNode({{"mesh", b.addTriangleMesh()}});
    Result<Scene> scene = loadBuilt(b, "materials");
    ASSERT_TRUE(scene) << scene.error().message;
    const std::size_t n = std::size(cases);
    ASSERT_EQ(scene->materials.size(), n + 1);
    for (std::size_t i = 0; i < n; ++i) {
        EXPECT_EQ(scene->materials[i].name, cases[i].name);
        EXPECT_EQ(scene->materials[i].kind, cases[i].expected) << cases[i].name;
    }
    const Material& fallback = scene->materials[n];
    EXPECT_EQ(fallback.name, "default");
    EXPECT_EQ(fallback.kind, MaterialKind::Lit);
    EXPECT_EQ(fallback.baseColorFactor, glm::vec4(1.0f));
    EXPECT_EQ(scene->meshes[n].primitives[0].material, static_cast<int>(n));
    EXPECT_EQ(scene->meshes[n + 1].primitives[0].material, static_cast<int>(n));
}

TEST(LoaderScene, GlassReadsVolumeIorAndFactors) {
    GltfBuilder b;
    b.push("materials", {{"name", "water"},
                         {"doubleSided", true},
                         {"pbrMetallicRoughness", {{"baseColorFactor", {0.5, 0.75, 1.0, 1.0}}}},
                         {"extensions",
                          {{"KHR_materials_transmission", {{"transmissionFactor", 1.0}}},
                           {"KHR_materials_volume", {{"thicknessFactor", 0.2}}},
                           {"KHR_materials_ior", {{"ior", 1.33}}}}}});
    b.push("materials",
           {{"name", "thin"},
            {"extensions", {{"KHR_materials_transmission", {{"transmissionFactor", 0.25}}}}}});
    b.addNode({{"mesh", b.addTetrahedronMesh(0)}});
    Result<Scene> scene = loadBuilt(b, "glass");
    ASSERT_TRUE(scene) << scene.error().message;
    const Material& water = scene->materials[0];
    EXPECT_EQ(water.kind, MaterialKind::Glass);
    EXPECT_TRUE(water.isVolume());
    EXPECT_FLOAT_EQ(water.ior, 1.33f);
    EXPECT_FLOAT_EQ(water.thickness, 0.2f);
    EXPECT_FLOAT_EQ(water.transmission, 1.0f);
    EXPECT_TRUE(water.doubleSided);
    EXPECT_EQ(water.baseColorFactor, glm::vec4(0.5f, 0.75f, 1.0f, 1.0f));
    const Material& thin = scene->materials[1];
    EXPECT_FALSE(thin.isVolume());
    EXPECT_FLOAT_EQ(thin.ior, 1.5f);
    EXPECT_FLOAT_EQ(thin.transmission, 0.25f);
}

TEST(LoaderScene, TexturesKeepTheirSamplerAndImageRows) {
    GltfBuilder b;
    // Red on the top row, blue below: row 0 stays the top.
    const Image8 image{1, 2, {255, 0, 0, 255, 0, 0, 255, 255}};
    b.doc["images"] = json::array(
        {{{"name", "rb"}, {"uri", "data:image/png;base64," + test::base64(pngBytes(image))}}});
    b.doc["samplers"] = json::array(
        {{{"magFilter", 9728}, {"minFilter", 9728}, {"wrapS", 33071}, {"wrapT", 33648}}});
    b.doc["textures"] = json::array({{{"source", 0}, {"sampler", 0}}, {{"source", 0}}});
    b.push("materials", {{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}});
    b.addNode({{"mesh", b.addTriangleMesh(0)}});
    Result<Scene> scene = loadBuilt(b, "textures");
    ASSERT_TRUE(scene) << scene.error().message;
    ASSERT_EQ(scene->images.size(), 1u);
    EXPECT_EQ(scene->images[0].name, "rb");
    EXPECT_EQ(scene->images[0].width, 1);
    EXPECT_EQ(scene->images[0].height, 2);
    EXPECT_EQ(scene->images[0].rgba, image.rgba);
    ASSERT_EQ(scene->textures.size(), 2u);
    EXPECT_EQ(scene->textures[0].image, 0);
    EXPECT_EQ(scene->textures[0].sampler.magFilter, 9728);
    EXPECT_EQ(scene->textures[0].sampler.minFilter, 9728);
    EXPECT_EQ(scene->textures[0].sampler.wrapS, 33071);
    EXPECT_EQ(scene->textures[0].sampler.wrapT, 33648);
    // Without a sampler glTF's defaults hold.
    EXPECT_EQ(scene->textures[1].sampler.magFilter, 9729);
    EXPECT_EQ(scene->textures[1].sampler.minFilter, 9987);
    EXPECT_EQ(scene->textures[1].sampler.wrapS, 10497);
    EXPECT_EQ(scene->materials[0].baseColorTexture, 0);
}

TEST(LoaderScene, GlbWithImageInBufferViewAndExternalFilesLoad) {
    const Image8 image{2, 1, {10, 20, 30, 255, 40, 50, 60, 255}};
    GltfBuilder b;
    b.addNode({{"mesh", b.addTriangleMesh()}});
    const int view = b.addView(pngBytes(image));
    b.doc["images"] = json::array({{{"bufferView", view}, {"mimeType", "image/png"}}});
    const fs::path dir = test::makeTempDir("glb");
    test::writeFile(dir / "scene.glb", b.glb());
    Result<Scene> glb = loadScene(dir / "scene.glb");
    ASSERT_TRUE(glb) << glb.error().message;
    ASSERT_EQ(glb->images.size(), 1u);
    EXPECT_EQ(glb->images[0].rgba, image.rgba);
    EXPECT_EQ(glb->triangleCount(), 1u);

    // The same as .gltf with its buffer and image in files beside it, one in a subfolder.
    GltfBuilder external = b;
    external.doc["images"] = json::array({{{"uri", "textures/my%20image.png"}}});
    test::writeFile(dir / "scene.bin", external.bin);
    test::writeFile(dir / "textures" / "my image.png", pngBytes(image));
    test::writeFile(dir / "scene.gltf", external.withBuffer("scene.bin").dump());
    Result<Scene> gltf = loadScene(dir / "scene.gltf");
    ASSERT_TRUE(gltf) << gltf.error().message;
    EXPECT_EQ(gltf->images[0].rgba, image.rgba);
    EXPECT_EQ(gltf->triangleCount(), 1u);
}

TEST(LoaderScene, PerspectiveCameraOnAScaledNode) {
    GltfBuilder b;
    b.doc["cameras"] = json::array(
        {{{"type", "perspective"},
          {"perspective", {{"yfov", 0.5}, {"znear", 0.1}, {"zfar", 50.0}, {"aspectRatio", 1.5}}}},
         {{"type", "perspective"}, {"perspective", {{"yfov", 1.0}, {"znear", 0.01}}}}});
    b.addNode({{"name", "eye"},
               {"camera", 0},
               {"translation", {1.0, 2.0, 3.0}},
               {"rotation", {0.0, 0.7071067811865476, 0.0, 0.7071067811865476}},
               {"scale", {3.0, 3.0, 3.0}}});
    b.addNode({{"name", "wide"}, {"camera", 1}});
    Result<Scene> scene = loadBuilt(b, "camera");
    ASSERT_TRUE(scene) << scene.error().message;
    ASSERT_EQ(scene->cameras.size(), 2u);
    const Camera* eye = scene->findCamera("eye");
    ASSERT_NE(eye, nullptr);
    EXPECT_FLOAT_EQ(eye->yfov, 0.5f);
    EXPECT_FLOAT_EQ(eye->znear, 0.1f);
    ASSERT_TRUE(eye->zfar.has_value());
    EXPECT_FLOAT_EQ(*eye->zfar, 50.0f);
    ASSERT_TRUE(eye->aspectRatio.has_value());
    EXPECT_FLOAT_EQ(*eye->aspectRatio, 1.5f);
    EXPECT_NEAR(glm::distance(eye->position(), glm::vec3(1, 2, 3)), 0.0f, 1e-5f);
    // A quarter turn about +Y looks down -X; the scale is gone.
    EXPECT_NEAR(glm::distance(eye->forward(), glm::vec3(-1, 0, 0)), 0.0f, 1e-5f);
    for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(glm::length(glm::vec3(eye->world[c])), 1.0f, 1e-5f);
    const Camera* wide = scene->findCamera("wide");
    ASSERT_NE(wide, nullptr);
    EXPECT_FALSE(wide->zfar.has_value());
    EXPECT_FALSE(wide->aspectRatio.has_value());
}

TEST(LoaderScene, PointAndDirectionalLightsFromTheirNodes) {
    GltfBuilder b;
    b.doc["extensionsUsed"] = {"KHR_lights_punctual"};
    b.doc["extensions"]["KHR_lights_punctual"]["lights"] = json::array(
        {{{"type", "point"}, {"color", {1.0, 0.5, 0.25}}, {"intensity", 20.0}, {"range", 8.0}},
         {{"type", "directional"}, {"intensity", 3.0}}});
    const json light0 = {{"KHR_lights_punctual", {{"light", 0}}}};
    const json light1 = {{"KHR_lights_punctual", {{"light", 1}}}};
    b.addNode({{"name", "bulb"}, {"translation", {0.0, 3.0, -1.0}}, {"extensions", light0}});
    // A quarter turn about +X turns -Z to -Y: the sun shines down.
    b.addNode({{"name", "sun"},
               {"rotation", {-0.7071067811865476, 0.0, 0.0, 0.7071067811865476}},
               {"extensions", light1}});
    Result<Scene> scene = loadBuilt(b, "lights");
    ASSERT_TRUE(scene) << scene.error().message;
    ASSERT_EQ(scene->lights.size(), 2u);
    const Light& bulb = scene->lights[0];
    EXPECT_EQ(bulb.name, "bulb");
    EXPECT_EQ(bulb.type, LightType::Point);
    EXPECT_EQ(bulb.color, glm::vec3(1.0f, 0.5f, 0.25f));
    EXPECT_FLOAT_EQ(bulb.intensity, 20.0f);
    ASSERT_TRUE(bulb.range.has_value());
    EXPECT_FLOAT_EQ(*bulb.range, 8.0f);
    EXPECT_NEAR(glm::distance(bulb.position, glm::vec3(0, 3, -1)), 0.0f, 1e-6f);
    const Light& sun = scene->lights[1];
    EXPECT_EQ(sun.type, LightType::Directional);
    EXPECT_EQ(sun.color, glm::vec3(1.0f));
    EXPECT_FLOAT_EQ(sun.intensity, 3.0f);
    EXPECT_FALSE(sun.range.has_value());
    EXPECT_NEAR(glm::distance(sun.direction, glm::vec3(0, -1, 0)), 0.0f, 1e-5f);
}

TEST(LoaderScene, SettingsComeFromTheSceneObjectElseTheTopLevel) {
    const json topLevel = {{"background", {0.5, 0.25, 0.125}}, {"fresnel", "none"}};
    {
        GltfBuilder b;
        b.doc["extras"]["vitrum"] = topLevel;
        Result<Scene> scene = loadBuilt(b, "settings-top");
        ASSERT_TRUE(scene) << scene.error().message;
        EXPECT_EQ(scene->settings.background, glm::vec3(0.5f, 0.25f, 0.125f));
        EXPECT_EQ(scene->settings.ambient, glm::vec3(0.1f));
        EXPECT_EQ(scene->settings.fresnel, FresnelMode::None);
    }
    {
        GltfBuilder b;
        b.doc["extras"]["vitrum"] = topLevel;
        b.doc["scenes"][0]["extras"]["vitrum"] = {{"ambient", {0.2, 0.3, 0.4}}};
        Result<Scene> scene = loadBuilt(b, "settings-scene");
        ASSERT_TRUE(scene) << scene.error().message;
        // The scene's own object wins whole: nothing is taken from the top level.
        EXPECT_EQ(scene->settings.ambient, glm::vec3(0.2f, 0.3f, 0.4f));
        EXPECT_EQ(scene->settings.background, glm::vec3(0.0f));
        EXPECT_EQ(scene->settings.fresnel, FresnelMode::Schlick);
    }
}

// Two rooms side by side along X, joined by a unit square door in the plane x = 0.
GltfBuilder twoRooms(const std::vector<float>& doorPositions) {
    GltfBuilder b;
    const int floor = b.addFloats({0, 0, 0, 1, 0, -1, 0, 0, -1}, "VEC3", 3);
    const int floorMesh = b.addMesh(floor);
    const int roomA = b.addNode(
        {{"name", "a-floor"}, {"mesh", floorMesh}, {"translation", {-2.0, 0.0, 0.0}}}, false);
    const int roomB = b.addNode(
        {{"name", "b-floor"}, {"mesh", floorMesh}, {"translation", {2.0, 0.0, 0.0}}}, false);
    b.addNode({{"name", "A"},
               {"children", {roomA}},
               {"extras",
                {{"vitrum", {{"cell", "A"}, {"bounds", {{-4.0, 0.0, -2.0}, {0.0, 3.0, 2.0}}}}}}}});
    b.addNode({{"name", "B"}, {"children", {roomB}}, {"extras", {{"vitrum", {{"cell", "B"}}}}}});
    b.addNode({{"name", "door"},
               {"mesh", b.addMesh(b.addFloats(doorPositions, "VEC3", 3))},
               {"extras", {{"vitrum", {{"portal", {{"cells", {"A", "B"}}}}}}}}});
    b.addNode({{"name", "outside"}, {"mesh", floorMesh}, {"translation", {0.0, -5.0, 0.0}}});
    return b;
}

// The square 0 <= y, z <= 1 at x = 0, as two triangles facing +X.
const std::vector<float> squareDoor = {0, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 1, 0, 1, 0, 0, 1, 1};

TEST(LoaderScene, CellsAndACellPortal) {
    Result<Scene> scene = loadBuilt(twoRooms(squareDoor), "cells");
    ASSERT_TRUE(scene) << scene.error().message;
    ASSERT_EQ(scene->cells.size(), 3u);
    EXPECT_EQ(scene->cells[0].name, "A");
    EXPECT_EQ(scene->cells[1].name, "B");
    EXPECT_EQ(scene->cells[2].name, ""); // what lies outside every named cell
    EXPECT_TRUE(scene->cells[0].explicitBounds);
    EXPECT_EQ(scene->cells[0].bounds.min, glm::vec3(-4, 0, -2));
    EXPECT_EQ(scene->cells[0].bounds.max, glm::vec3(0, 3, 2));
    EXPECT_FALSE(scene->cells[1].explicitBounds);
    EXPECT_EQ(scene->cells[1].bounds.min, glm::vec3(2, 0, -1));
    EXPECT_EQ(scene->cells[1].bounds.max, glm::vec3(3, 0, 0));

    ASSERT_EQ(scene->instances.size(), 3u); // the door is never drawn
    EXPECT_EQ(scene->instances[0].name, "a-floor");
    EXPECT_EQ(scene->instances[0].cell, 0);
    EXPECT_EQ(scene->instances[1].cell, 1);
    EXPECT_EQ(scene->instances[2].name, "outside");
    EXPECT_EQ(scene->instances[2].cell, 2);

    ASSERT_EQ(scene->cellPortals.size(), 1u);
    const CellPortal& door = scene->cellPortals[0];
    EXPECT_EQ(door.name, "door");
    EXPECT_EQ(door.cells[0], 0);
    EXPECT_EQ(door.cells[1], 1);
    EXPECT_NEAR(glm::distance(door.plane.normal, glm::vec3(1, 0, 0)), 0.0f, 1e-6f);
    EXPECT_NEAR(door.plane.d, 0.0f, 1e-6f);
    ASSERT_EQ(door.polygon.size(), 4u);
    // Counter-clockwise seen from the front (+X).
    glm::vec3 winding(0.0f);
    for (std::size_t i = 0; i < 4; ++i)
        winding += glm::cross(door.polygon[i], door.polygon[(i + 1) % 4]);
    EXPECT_GT(winding.x, 0.0f);
}

TEST(LoaderScene, SceneWithoutCellsGetsTheImplicitOne) {
    GltfBuilder b;
    b.addNode({{"mesh", b.addTriangleMesh()}});
    Result<Scene> scene = loadBuilt(b, "one-cell");
    ASSERT_TRUE(scene) << scene.error().message;
    ASSERT_EQ(scene->cells.size(), 1u);
    EXPECT_EQ(scene->cells[0].name, "");
    EXPECT_EQ(scene->instances[0].cell, 0);
}

// A glass triangle "Glass" carrying `vitrum` as its extras.vitrum, with a child "Inner" that has
// none, and a plain node "Other" beside them.
GltfBuilder glassWithSettings(const json& vitrum) {
    GltfBuilder b;
    b.push("materials",
           {{"extensions", {{"KHR_materials_transmission", {{"transmissionFactor", 1.0}}}}}});
    const int mesh = b.addTriangleMesh(0);
    const int inner = b.addNode({{"name", "Inner"}, {"mesh", mesh}}, false);
    b.addNode({{"name", "Glass"},
               {"mesh", mesh},
               {"children", {inner}},
               {"extras", {{"vitrum", vitrum}}}});
    b.addNode({{"name", "Other"}, {"mesh", mesh}, {"translation", {2.0, 0.0, 0.0}}});
    return b;
}

TEST(LoaderScene, PortalSettingsApplyToTheirOwnNodeOnly) {
    Result<Scene> scene = loadBuilt(
        glassWithSettings({{"resolution", 512}, {"refraction", "apparent-depth"}}), "portal");
    ASSERT_TRUE(scene) << scene.error().message;
    ASSERT_EQ(scene->instances.size(), 3u);
    EXPECT_EQ(scene->instances[0].name, "Glass");
    EXPECT_EQ(scene->instances[0].portalSettings.resolution, 512);
    EXPECT_EQ(scene->instances[0].portalSettings.refraction, RefractionMode::ApparentDepth);
    for (const std::size_t i : {1u, 2u}) {
        EXPECT_FALSE(scene->instances[i].portalSettings.resolution) << scene->instances[i].name;
        EXPECT_FALSE(scene->instances[i].portalSettings.refraction) << scene->instances[i].name;
    }
}

TEST(LoaderScene, PortalSettingsTakeEveryModeAndTheLimitsOfResolution) {
    const std::pair<const char*, RefractionMode> modes[] = {
        {"paper", RefractionMode::Paper},   {"paper-center", RefractionMode::PaperCenter},
        {"axis", RefractionMode::Axis},     {"apparent-depth", RefractionMode::ApparentDepth},
        {"vertex", RefractionMode::Vertex}, {"none", RefractionMode::None}};
    for (const auto& [name, mode] : modes) {
        Result<Scene> scene = loadBuilt(glassWithSettings({{"refraction", name}}), "mode");
        ASSERT_TRUE(scene) << scene.error().message;
        EXPECT_EQ(scene->instances[0].portalSettings.refraction, mode) << name;
        EXPECT_FALSE(scene->instances[0].portalSettings.resolution) << name;
    }
    // JSON does not tell 1 from 1.0; a whole number written either way is an integer.
    for (const json& resolution : {json(1), json(16384), json(256.0)}) {
        Result<Scene> scene =
            loadBuilt(glassWithSettings({{"resolution", resolution}}), "resolution");
        ASSERT_TRUE(scene) << scene.error().message;
        EXPECT_EQ(scene->instances[0].portalSettings.resolution,
                  static_cast<int>(resolution.get<double>()));
        EXPECT_FALSE(scene->instances[0].portalSettings.refraction);
    }
}

TEST(LoaderScene, PortalSettingsSurviveSavingAsGlb) {
    Result<Scene> scene = loadBuilt(
        glassWithSettings({{"resolution", 300}, {"refraction", "paper-center"}, {"range", 12.5}}),
        "save");
    ASSERT_TRUE(scene) << scene.error().message;
    scene->instances[2].portalSettings.refraction = RefractionMode::Axis;
    const fs::path path = test::makeTempDir("save-portal") / "saved.glb";
    ASSERT_TRUE(saveSceneGlb(*scene, path));
    Result<Scene> loaded = loadScene(path);
    ASSERT_TRUE(loaded) << loaded.error().message;
    ASSERT_EQ(loaded->instances.size(), scene->instances.size());
    for (std::size_t i = 0; i < scene->instances.size(); ++i) {
        const PortalSettings& saved = scene->instances[i].portalSettings;
        const PortalSettings& read = loaded->instances[i].portalSettings;
        EXPECT_EQ(loaded->instances[i].name, scene->instances[i].name);
        EXPECT_EQ(read.resolution, saved.resolution) << scene->instances[i].name;
        EXPECT_EQ(read.refraction, saved.refraction) << scene->instances[i].name;
        EXPECT_EQ(read.range, saved.range) << scene->instances[i].name;
    }
    EXPECT_EQ(loaded->instances[0].portalSettings.range, 12.5f);
    EXPECT_EQ(loaded->instances[0].portalSettings.resolution, 300);
    EXPECT_EQ(loaded->instances[0].portalSettings.refraction, RefractionMode::PaperCenter);
}

TEST(LoaderScene, LayerExpressionsAreReadAndSurviveSavingAsGlb) {
    Result<Scene> scene = loadScene(std::string(VITRUM_SOURCE_DIR) + "/scenes/layer_gallery.glb");
    ASSERT_TRUE(scene) << scene.error().message;
    std::map<std::string, std::string> layers;
    for (const Material& m : scene->materials)
        if (!m.layers.empty())
            layers[m.name] = m.layers;
    ASSERT_EQ(layers.size(), 3u);
    EXPECT_EQ(layers["StainedGlass"], "base * refraction");
    const fs::path path = test::makeTempDir("save-layers") / "saved.glb";
    ASSERT_TRUE(saveSceneGlb(*scene, path));
    Result<Scene> loaded = loadScene(path);
    ASSERT_TRUE(loaded) << loaded.error().message;
    ASSERT_EQ(loaded->materials.size(), scene->materials.size());
    for (std::size_t i = 0; i < scene->materials.size(); ++i)
        EXPECT_EQ(loaded->materials[i].layers, scene->materials[i].layers);
}

// ---- Bad input: one line "FILE: OBJECT: reason" each ----

struct BadInput {
    const char* what;
    // Writes the input into `dir` and returns the file to load.
    std::function<fs::path(const fs::path& dir)> make;
    std::string expected; // the message after "FILE: "
};

fs::path writeGltf(const fs::path& dir, const json& doc) {
    test::writeFile(dir / "scene.gltf", doc.dump());
    return dir / "scene.gltf";
}

fs::path writeGlb(const fs::path& dir, const std::string& bytes) {
    test::writeFile(dir / "scene.glb", bytes);
    return dir / "scene.glb";
}

// One triangle with positions at accessors[0] (36 bytes, bufferViews[0]).
GltfBuilder triangle() {
    GltfBuilder b;
    b.addNode({{"mesh", b.addTriangleMesh()}});
    return b;
}

json triangleWith(const std::function<void(json&)>& edit) {
    json doc = triangle().withBuffer();
    edit(doc);
    return doc;
}

// The triangle with one material of these members.
fs::path withMaterial(const fs::path& dir, const json& material) {
    return writeGltf(dir, triangleWith([&](json& d) { d["materials"] = json::array({material}); }));
}

// The triangle with one camera, "eye", of these perspective members.
fs::path withPerspective(const fs::path& dir, const json& perspective) {
    return writeGltf(
        dir, triangleWith([&](json& d) {
            d["cameras"] = json::array(
                {{{"name", "eye"}, {"type", "perspective"}, {"perspective", perspective}}});
        }));
}

// The triangle whose material "bad" has KHR_materials_ior's `ior`.
fs::path withIor(const fs::path& dir, double ior) {
    return withMaterial(dir,
                        {{"name", "bad"}, {"extensions", {{"KHR_materials_ior", {{"ior", ior}}}}}});
}

// The triangle whose material "tile" has extras.vitrum.layers `layers`.
fs::path withLayers(const fs::path& dir, const json& layers) {
    return withMaterial(dir, {{"name", "tile"}, {"extras", {{"vitrum", {{"layers", layers}}}}}});
}

fs::path glassWith(const fs::path& dir, const json& vitrum) {
    return writeGltf(dir, glassWithSettings(vitrum).withBuffer());
}

std::string patchU32(std::string bytes, std::size_t offset, std::uint32_t value) {
    for (int k = 0; k < 4; ++k)
        bytes[offset + static_cast<std::size_t>(k)] = static_cast<char>(value >> (8 * k) & 0xff);
    return bytes;
}

const std::vector<BadInput>& badInputs() {
    static const std::vector<BadInput> table = {
        {"missing file", [](const fs::path& dir) { return dir / "nothing.gltf"; },
         "file: not found"},
        {"not glTF",
         [](const fs::path& dir) {
             test::writeFile(dir / "notes.gltf", "hello, world");
             return dir / "notes.gltf";
         },
         "file: not glTF: neither a JSON object nor binary glTF (GLB)"},
        {"JSON syntax error",
         [](const fs::path& dir) {
             test::writeFile(dir / "scene.gltf", "{\"asset\": ");
             return dir / "scene.gltf";
         },
         "JSON: parse error at line 1, column 11: syntax error while parsing value - "
         "unexpected end of input; expected '[', '{', or a literal (in asset)"},
        {"number beyond a double",
         [](const fs::path& dir) {
             test::writeFile(dir / "scene.gltf", "{\"asset\": {\"version\": \"2.0\"}, "
                                                 "\"nodes\": [{\"translation\": [1e999, 0, 0]}]}");
             return dir / "scene.gltf";
         },
         "nodes[0]: translation[0]: number overflow parsing '1e999'"},
        {"glTF 1.0",
         [](const fs::path& dir) {
             return writeGltf(dir, {{"asset", {{"version", "1.0"}}}});
         },
         "asset: version \"1.0\" is not 2.x (UNKNOWN_ASSET_MAJOR_VERSION)"},
        {"unsupported required extension",
         [](const fs::path& dir) {
             return writeGltf(dir, triangleWith([](json& d) {
                                  d["extensionsRequired"] = {"KHR_draco_mesh_compression"};
                              }));
         },
         "extensionsRequired: \"KHR_draco_mesh_compression\" is not supported"},
        {"truncated glb",
         [](const fs::path& dir) {
             const std::string glb = triangle().glb();
             return writeGlb(dir, glb.substr(0, 100));
         },
         "GLB: header length " + std::to_string(triangle().glb().size()) +
             " exceeds the file's 100 bytes: the file is truncated (GLB_LENGTH_MISMATCH)"},
        {"glb shorter than its header",
         [](const fs::path& dir) { return writeGlb(dir, "glTF\x02"); },
         "GLB: the file is 5 bytes, shorter than the 12-byte header "
         "(GLB_UNEXPECTED_END_OF_HEADER)"},
        {"glb bad magic",
         [](const fs::path& dir) { return writeGlb(dir, "glTf" + triangle().glb().substr(4)); },
         "GLB: magic is not \"glTF\" (GLB_INVALID_MAGIC)"},
        {"glb version 1",
         [](const fs::path& dir) { return writeGlb(dir, patchU32(triangle().glb(), 4, 1)); },
         "GLB: version 1 is not 2 (GLB_INVALID_VERSION)"},
        {"glb length too small",
         [](const fs::path& dir) {
             const std::string glb = triangle().glb();
             return writeGlb(dir, patchU32(glb, 8, static_cast<std::uint32_t>(glb.size() - 8)));
         },
         "GLB: header length " + std::to_string(triangle().glb().size() - 8) +
             " but the file has " + std::to_string(triangle().glb().size()) +
             " bytes (GLB_LENGTH_MISMATCH)"},
        {"glb chunk past the end",
         [](const fs::path& dir) { return writeGlb(dir, patchU32(triangle().glb(), 12, 4000)); },
         "GLB: chunk 0 length 4000 exceeds the " + std::to_string(triangle().glb().size() - 20) +
             " bytes left in the file (GLB_CHUNK_TOO_BIG)"},
        {"glb BIN first",
         [](const fs::path& dir) {
             return writeGlb(dir, patchU32(triangle().glb(), 16, 0x004E4942));
         },
         "GLB: the first chunk is not JSON (GLB_UNEXPECTED_FIRST_CHUNK)"},
        {"accessor past its buffer view",
         [](const fs::path& dir) {
             return writeGltf(dir, triangleWith([](json& d) {
                                  d["accessors"][0]["name"] = "Cube_pos";
                                  d["accessors"][0]["byteOffset"] = 16;
                              }));
         },
         "accessors[0] \"Cube_pos\": byteOffset 16 + 3 elements × 12 bytes = 52 exceeds "
         "bufferViews[0] length 36 (ACCESSOR_TOO_LONG)"},
        {"strided accessor past its buffer view",
         [](const fs::path& dir) {
             return writeGltf(
                 dir, triangleWith([](json& d) { d["bufferViews"][0]["byteStride"] = 16; }));
         },
         "accessors[0]: byteOffset 0 + 2 strides × 16 bytes + 12 bytes = 44 exceeds "
         "bufferViews[0] length 36 (ACCESSOR_TOO_LONG)"},
        {"byteStride below the element size",
         [](const fs::path& dir) {
             return writeGltf(dir,
                              triangleWith([](json& d) { d["bufferViews"][0]["byteStride"] = 8; }));
         },
         "accessors[0]: byteStride 8 of bufferViews[0] is less than the element's 12 bytes "
         "(ACCESSOR_SMALL_BYTESTRIDE)"},
        {"huge accessor count",
         [](const fs::path& dir) {
             return writeGltf(dir, triangleWith([](json& d) {
                                  d["accessors"][0]["count"] = 4611686018427387904ull;
                              }));
         },
         "accessors[0]: byteOffset 0 + 4611686018427387904 elements × 12 bytes = more than "
         "2^64 exceeds bufferViews[0] length 36 (ACCESSOR_TOO_LONG)"},
        {"buffer view past its buffer",
         [](const fs::path& dir) {
             return writeGltf(dir,
                              triangleWith([](json& d) { d["bufferViews"][0]["byteOffset"] = 4; }));
         },
         "bufferViews[0]: byteOffset 4 + byteLength 36 exceeds buffers[0] length 36 "
         "(BUFFER_VIEW_TOO_LONG)"},
        {"buffer byteLength beyond its data",
         [](const fs::path& dir) {
             return writeGltf(dir,
                              triangleWith([](json& d) { d["buffers"][0]["byteLength"] = 48; }));
         },
         "buffers[0]: byteLength 48 but its data: uri holds 36 bytes "
         "(BUFFER_BYTE_LENGTH_MISMATCH)"},
        {"missing bin file",
         [](const fs::path& dir) { return writeGltf(dir, triangle().withBuffer("gone.bin")); },
         "buffers[0]: uri \"gone.bin\": file not found"},
        {"absolute buffer uri",
         [](const fs::path& dir) { return writeGltf(dir, triangle().withBuffer("/etc/passwd")); },
         "buffers[0]: uri \"/etc/passwd\": is an absolute path (only relative paths and data: "
         "are allowed)"},
        {"http buffer uri",
         [](const fs::path& dir) {
             return writeGltf(dir, triangle().withBuffer("http://example.com/a.bin"));
         },
         "buffers[0]: uri \"http://example.com/a.bin\": scheme \"http:\" is not allowed (only "
         "relative paths and data:)"},
        {"image path leaving the folder",
         [](const fs::path& dir) {
             test::writeFile(dir / "secret.png", pngBytes(Image8{1, 1, {0, 0, 0, 255}}));
             return writeGltf(dir / "scene", triangleWith([](json& d) {
                                  d["images"] = json::array({{{"uri", "../secret.png"}}});
                              }));
         },
         "images[0]: uri \"../secret.png\": leaves the scene's folder"},
        {"percent-encoded escape",
         [](const fs::path& dir) {
             test::writeFile(dir / "secret.png", pngBytes(Image8{1, 1, {0, 0, 0, 255}}));
             return writeGltf(dir / "scene", triangleWith([](json& d) {
                                  d["images"] = json::array({{{"uri", "%2e%2e/secret.png"}}});
                              }));
         },
         "images[0]: uri \"%2e%2e/secret.png\": leaves the scene's folder"},
        {"symbolic link out of the folder",
         [](const fs::path& dir) {
             test::writeFile(dir / "secret.png", pngBytes(Image8{1, 1, {0, 0, 0, 255}}));
             fs::create_directories(dir / "scene");
             fs::create_symlink(dir / "secret.png", dir / "scene" / "link.png");
             return writeGltf(dir / "scene", triangleWith([](json& d) {
                                  d["images"] = json::array({{{"uri", "link.png"}}});
                              }));
         },
         "images[0]: uri \"link.png\": leaves the scene's folder through a symbolic link"},
        {"undecodable image",
         [](const fs::path& dir) {
             test::writeFile(dir / "bad.png", "not a png at all");
             return writeGltf(dir, triangleWith([](json& d) {
                                  d["images"] = json::array({{{"uri", "bad.png"}}});
                              }));
         },
         "images[0]: cannot decode image (unknown image type)"},
        {"image bufferView out of range",
         [](const fs::path& dir) {
             GltfBuilder b = triangle();
             b.doc["images"] = json::array({{{"bufferView", 7}, {"mimeType", "image/png"}}});
             return writeGlb(dir, b.glb());
         },
         "images[0]: bufferView 7 does not exist (UNRESOLVED_REFERENCE)"},
        {"image bufferView past its buffer",
         [](const fs::path& dir) {
             GltfBuilder b = triangle();
             b.doc["bufferViews"].push_back(
                 {{"buffer", 0}, {"byteOffset", 1000000}, {"byteLength", 64}});
             b.doc["images"] = json::array({{{"bufferView", 1}, {"mimeType", "image/png"}}});
             return writeGlb(dir, b.glb());
         },
         "bufferViews[1]: byteOffset 1000000 + byteLength 64 exceeds buffers[0] length 36 "
         "(BUFFER_VIEW_TOO_LONG)"},
        {"index past the vertex count",
         [](const fs::path& dir) {
             GltfBuilder b;
             const int pos = b.addFloats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3", 3);
             const int idx = b.addAccessor(test::bytesOf(std::vector<std::uint16_t>{0, 1, 3}),
                                           test::kUnsignedShort, "SCALAR", 3);
             b.doc["accessors"][idx]["name"] = "idx";
             b.addNode({{"mesh", b.addMesh(pos, idx, -1, 4, "Tri")}});
             return writeGltf(dir, b.withBuffer());
         },
         "accessors[1] \"idx\": index 3 (element 2) is not below the vertex count 3 of "
         "meshes[0] \"Tri\" primitives[0] (ACCESSOR_INDEX_OOB)"},
        {"node cycle",
         [](const fs::path& dir) {
             return writeGltf(dir, triangleWith([](json& d) {
                                  d["nodes"].push_back({{"name", "a"}, {"children", {2}}});
                                  d["nodes"].push_back({{"name", "b"}, {"children", {1}}});
                              }));
         },
         "nodes[1] \"a\": is its own ancestor (NODE_LOOP)"},
        {"node with two parents",
         [](const fs::path& dir) {
             return writeGltf(dir, triangleWith([](json& d) {
                                  d["nodes"].push_back({{"children", {0}}});
                                  d["nodes"].push_back({{"children", {0}}});
                              }));
         },
         "nodes[0]: has two parents, nodes[1] and nodes[2] (NODE_LOOP)"},
        {"unresolved mesh",
         [](const fs::path& dir) {
             return writeGltf(dir, triangleWith([](json& d) { d["nodes"][0]["mesh"] = 5; }));
         },
         "nodes[0]: mesh 5 does not exist (UNRESOLVED_REFERENCE)"},
        {"unresolved material",
         [](const fs::path& dir) {
             return writeGltf(dir, triangleWith([](json& d) {
                                  d["meshes"][0]["primitives"][0]["material"] = 3;
                              }));
         },
         "meshes[0] primitives[0]: material 3 does not exist (UNRESOLVED_REFERENCE)"},
        {"unresolved accessor",
         [](const fs::path& dir) {
             return writeGltf(dir, triangleWith([](json& d) {
                                  d["meshes"][0]["primitives"][0]["attributes"]["NORMAL"] = 9;
                              }));
         },
         "meshes[0] primitives[0]: NORMAL accessor 9 does not exist (UNRESOLVED_REFERENCE)"},
        {"unresolved indices accessor",
         [](const fs::path& dir) {
             return writeGltf(dir, triangleWith([](json& d) {
                                  d["meshes"][0]["primitives"][0]["indices"] = 4;
                              }));
         },
         "meshes[0] primitives[0]: indices 4 does not exist (UNRESOLVED_REFERENCE)"},
        {"unresolved scene node",
         [](const fs::path& dir) {
             return writeGltf(dir, triangleWith([](json& d) { d["scenes"][0]["nodes"] = {3}; }));
         },
         "scenes[0]: node 3 does not exist (UNRESOLVED_REFERENCE)"},
        {"POSITION of the wrong type",
         [](const fs::path& dir) {
             return writeGltf(dir,
                              triangleWith([](json& d) { d["accessors"][0]["type"] = "VEC2"; }));
         },
         "meshes[0] primitives[0]: POSITION accessors[0] is VEC2 FLOAT, not VEC3 FLOAT "
         "(MESH_PRIMITIVE_ATTRIBUTES_ACCESSOR_INVALID_FORMAT)"},
        {"accessor type not glTF",
         [](const fs::path& dir) {
             return writeGltf(dir,
                              triangleWith([](json& d) { d["accessors"][0]["type"] = "VEC5"; }));
         },
         "accessors[0]: type \"VEC5\" is not a glTF accessor type (VALUE_NOT_IN_LIST)"},
        {"triangles not a multiple of 3",
         [](const fs::path& dir) {
             GltfBuilder b;
             b.addNode({{"mesh",
                         b.addMesh(b.addFloats({0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0}, "VEC3", 3))}});
             return writeGltf(dir, b.withBuffer());
         },
         "meshes[0] primitives[0]: triangles need a multiple of 3 vertices, not 4 "
         "(MESH_PRIMITIVE_INCOMPATIBLE_MODE)"},
        {"sparse accessor",
         [](const fs::path& dir) {
             return writeGltf(dir, triangleWith([](json& d) {
                                  d["accessors"][0]["sparse"] = {
                                      {"count", 1},
                                      {"indices", {{"bufferView", 0}, {"componentType", 5125}}},
                                      {"values", {{"bufferView", 0}}}};
                              }));
         },
         "accessors[0]: sparse accessors are not supported"},
        {"lines",
         [](const fs::path& dir) {
             return writeGltf(
                 dir, triangleWith([](json& d) { d["meshes"][0]["primitives"][0]["mode"] = 1; }));
         },
         "meshes[0] primitives[0]: mode 1 (points or lines) is not supported; only triangles, "
         "strips and fans are"},
        {"value too large for a float in a transform",
         [](const fs::path& dir) {
             return writeGltf(dir, triangleWith([](json& d) {
                                  d["nodes"][0]["translation"] = {1e39, 0.0, 0.0};
                              }));
         },
         "nodes[0]: translation[0] is not finite as a float (INVALID_FLOAT)"},
        {"world matrix overflowing",
         [](const fs::path& dir) {
             return writeGltf(
                 dir, triangleWith([](json& d) {
                     d["nodes"][0]["scale"] = {1e30, 1e30, 1e30};
                     d["nodes"].push_back({{"children", {0}}, {"scale", {1e30, 1e30, 1e30}}});
                     d["scenes"][0]["nodes"] = {1};
                 }));
         },
         "nodes[0]: its world matrix is not finite"},
        {"orthographic camera",
         [](const fs::path& dir) {
             return writeGltf(
                 dir, triangleWith([](json& d) {
                     d["cameras"] = json::array(
                         {{{"name", "top"},
                           {"type", "orthographic"},
                           {"orthographic",
                            {{"xmag", 1.0}, {"ymag", 1.0}, {"znear", 0.1}, {"zfar", 10.0}}}}});
                 }));
         },
         "cameras[0] \"top\": orthographic cameras are not supported"},
        {"ior zero", [](const fs::path& dir) { return withIor(dir, 0.0); },
         "materials[0] \"bad\": extensions.KHR_materials_ior.ior 0: 0 serves "
         "KHR_materials_specular, which vitrum does not support; give the index itself (1 to 10)"},
        {"ior below one", [](const fs::path& dir) { return withIor(dir, 0.5); },
         "materials[0] \"bad\": extensions.KHR_materials_ior.ior 0.5 must be a number from 1 to 10 "
         "(below 1 KHR_materials_ior allows only 0)"},
        {"ior beyond any material", [](const fs::path& dir) { return withIor(dir, 1e30); },
         "materials[0] \"bad\": extensions.KHR_materials_ior.ior 1e+30 must be a number from 1 to "
         "10 (below 1 KHR_materials_ior allows only 0)"},
        {"yfov of pi or more",
         [](const fs::path& dir) {
             return withPerspective(dir, {{"yfov", 3.5}, {"znear", 0.1}});
         },
         "cameras[0] \"eye\": yfov 3.5 must be less than pi: no perspective sees 180 degrees or "
         "more (CAMERA_YFOV_GEQUAL_PI)"},
        {"zfar beyond a float",
         [](const fs::path& dir) {
             return withPerspective(dir, {{"yfov", 1.0}, {"znear", 0.1}, {"zfar", 1e300}});
         },
         "cameras[0] \"eye\": zfar 1e+300 must be a positive number a 32-bit float holds"},
        {"zfar before znear",
         [](const fs::path& dir) {
             return withPerspective(dir, {{"yfov", 1.0}, {"znear", 0.5}, {"zfar", 0.25}});
         },
         "cameras[0] \"eye\": zfar 0.25 must be greater than znear 0.5 (CAMERA_ZFAR_LEQUAL_ZNEAR)"},
        {"JSON nested 20,000 deep",
         [](const fs::path& dir) {
             // The text itself: a json value that deep would take the test's own stack.
             const std::string doc = triangle().withBuffer().dump();
             const std::string deep = std::string(20000, '[') + std::string(20000, ']');
             test::writeFile(dir / "scene.gltf",
                             doc.substr(0, doc.size() - 1) + ",\"extras\":" + deep + "}");
             return dir / "scene.gltf";
         },
         "JSON: arrays and objects nest deeper than 256 levels (at byte ..."},
        {"a node's mesh -1",
         [](const fs::path& dir) {
             return writeGltf(dir, triangleWith([](json& d) { d["nodes"][0]["mesh"] = -1; }));
         },
         "nodes[0]: mesh -1 is not an index (UNRESOLVED_REFERENCE)"},
        {"a primitive's material -1",
         [](const fs::path& dir) {
             return writeGltf(dir, triangleWith([](json& d) {
                                  d["meshes"][0]["primitives"][0]["material"] = -1;
                              }));
         },
         "meshes[0]: primitives[0].material -1 is not an index (UNRESOLVED_REFERENCE)"},
        {"layer expression that does not parse",
         [](const fs::path& dir) { return withLayers(dir, "base * lightning"); },
         "materials[0] \"tile\": extras.vitrum.layers, column 8: unknown layer 'lightning' "
         "(layers: base, factor, vertex_colour, lighting, reflection, refraction, transmission, "
         "emissive, occlusion, textures texture(i), and the expression's own definitions)"},
        {"layer expression with a layer its material lacks",
         [](const fs::path& dir) { return withLayers(dir, "lerp(base, reflection, 0.5)"); },
         "materials[0] \"tile\": extras.vitrum.layers, column 12: reflection: only mirrors and "
         "glass have portal images, and this material is lit"},
        {"layer expression naming a texture the file lacks",
         [](const fs::path& dir) { return withLayers(dir, "texture(0)"); },
         "materials[0] \"tile\": extras.vitrum.layers, column 1: texture 0 does not exist (the "
         "scene has 0 textures)"},
        {"layer expression that is not text",
         [](const fs::path& dir) { return withLayers(dir, 3); },
         "materials[0] \"tile\": extras.vitrum.layers must be a string: a layer expression "
         "(README \"Layer expressions\")"},
        {"second texture coordinates",
         [](const fs::path& dir) {
             return writeGltf(
                 dir, triangleWith([](json& d) {
                     d["images"] = json::array(
                         {{{"uri", "data:image/png;base64," +
                                       test::base64(pngBytes(Image8{1, 1, {0, 0, 0, 255}}))}}});
                     d["textures"] = json::array({{{"source", 0}}});
                     d["materials"] =
                         json::array({{{"pbrMetallicRoughness",
                                        {{"baseColorTexture", {{"index", 0}, {"texCoord", 1}}}}}}});
                 }));
         },
         "materials[0]: baseColorTexture uses TEXCOORD_1; only TEXCOORD_0 is supported"},
        {"bad ambient",
         [](const fs::path& dir) {
             return writeGltf(dir, triangleWith([](json& d) {
                                  d["scenes"][0]["name"] = "main";
                                  d["scenes"][0]["extras"]["vitrum"]["ambient"] = {1, 2};
                              }));
         },
         "scenes[0] \"main\": extras.vitrum.ambient must be an array of 3 non-negative numbers "
         "(linear RGB)"},
        {"bad fresnel",
         [](const fs::path& dir) {
             return writeGltf(
                 dir, triangleWith([](json& d) { d["extras"]["vitrum"]["fresnel"] = "fancy"; }));
         },
         "top level: extras.vitrum.fresnel must be \"schlick\" or \"none\""},
        {"non-convex cell portal",
         [](const fs::path& dir) {
             // An L of three unit squares at x = 0.
             const std::vector<float> l = {0, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 1, 0, 1, 0, 0, 1, 1,
                                           0, 1, 0, 0, 2, 0, 0, 1, 1, 0, 1, 1, 0, 2, 0, 0, 2, 1,
                                           0, 0, 1, 0, 1, 1, 0, 0, 2, 0, 0, 2, 0, 1, 1, 0, 1, 2};
             return writeGltf(dir, twoRooms(l).withBuffer());
         },
         "nodes[4] \"door\": extras.vitrum.portal: its mesh is not one convex polygon (its "
         "triangles cover 3 m² of its convex hull's 3.5 m²)"},
        {"bent cell portal",
         [](const fs::path& dir) {
             const std::vector<float> bent = {0, 0, 0, 0, 1, 0, 0,    0, 1,
                                              0, 0, 1, 0, 1, 0, 0.5f, 1, 1};
             return writeGltf(dir, twoRooms(bent).withBuffer());
         },
         "nodes[4] \"door\": extras.vitrum.portal: its mesh is not flat ..."},
        {"portal resolution zero",
         [](const fs::path& dir) {
             return glassWith(dir, {{"resolution", 0}});
         },
         "nodes[1] \"Glass\": extras.vitrum.resolution 0: must be an integer from 1 to 16384"},
        {"portal resolution too large",
         [](const fs::path& dir) {
             return glassWith(dir, {{"resolution", 16385}});
         },
         "nodes[1] \"Glass\": extras.vitrum.resolution 16385: must be an integer from 1 to "
         "16384"},
        {"portal resolution not whole",
         [](const fs::path& dir) {
             return glassWith(dir, {{"resolution", 512.5}});
         },
         "nodes[1] \"Glass\": extras.vitrum.resolution 512.5: must be an integer from 1 to "
         "16384"},
        {"portal resolution a string",
         [](const fs::path& dir) {
             return glassWith(dir, {{"resolution", "512"}});
         },
         "nodes[1] \"Glass\": extras.vitrum.resolution \"512\": must be an integer from 1 to "
         "16384"},
        {"unknown refraction mode",
         [](const fs::path& dir) {
             return glassWith(dir, {{"refraction", "bogus"}});
         },
         "nodes[1] \"Glass\": extras.vitrum.refraction \"bogus\": expected paper, paper-center, "
         "axis, apparent-depth, vertex or none"},
        {"refraction mode not a string",
         [](const fs::path& dir) {
             return glassWith(dir, {{"refraction", 2}});
         },
         "nodes[1] \"Glass\": extras.vitrum.refraction 2: expected paper, paper-center, axis, "
         "apparent-depth, vertex or none"},
        {"portal range zero",
         [](const fs::path& dir) {
             return glassWith(dir, {{"range", 0}});
         },
         "nodes[1] \"Glass\": extras.vitrum.range 0: must be a distance in metres above 0 and at "
         "most 1e9"},
        {"portal range a string",
         [](const fs::path& dir) {
             return glassWith(dir, {{"range", "far"}});
         },
         "nodes[1] \"Glass\": extras.vitrum.range \"far\": must be a distance in metres above 0 "
         "and at most 1e9"},
        {"portal settings without a mesh",
         [](const fs::path& dir) {
             GltfBuilder b = glassWithSettings(json::object());
             b.addNode({{"name", "Empty"}, {"extras", {{"vitrum", {{"refraction", "axis"}}}}}});
             return writeGltf(dir, b.withBuffer());
         },
         "nodes[3] \"Empty\": extras.vitrum.refraction needs a mesh: the portals it applies to"},
        {"matrix beside translation",
         [](const fs::path& dir) {
             return writeGltf(dir, triangleWith([](json& d) {
                                  d["nodes"][0]["matrix"] = {1, 0, 0, 0, 0, 1, 0, 0,
                                                             0, 0, 1, 0, 0, 0, 0, 1};
                                  d["nodes"][0]["translation"] = {0, 1, 0};
                              }));
         },
         "nodes[0]: has both a matrix and translation, rotation or scale (NODE_MATRIX_TRS)"},
        {"accessor offset not a multiple of its component",
         [](const fs::path& dir) {
             return writeGltf(dir, triangleWith([](json& d) {
                                  d["accessors"][0]["byteOffset"] = 2;
                                  d["accessors"][0]["count"] = 2;
                              }));
         },
         "accessors[0]: byteOffset 2 is not a multiple of the 4 bytes of its component type "
         "(ACCESSOR_OFFSET_ALIGNMENT)"},
        {"buffer view offset leaving an accessor misaligned",
         [](const fs::path& dir) {
             GltfBuilder b = triangle();
             b.bin += std::string(4, '\0');
             json doc = b.withBuffer();
             doc["bufferViews"][0]["byteOffset"] = 2;
             return writeGltf(dir, doc);
         },
         "accessors[0]: byteOffset 0 in bufferViews[0] at byteOffset 2 starts at byte 2, not a "
         "multiple of the 4 bytes of its component type (ACCESSOR_TOTAL_OFFSET_ALIGNMENT)"},
        {"min of the wrong length",
         [](const fs::path& dir) {
             return writeGltf(dir, triangleWith([](json& d) {
                                  d["accessors"][0]["min"] = {0, 0};
                                  d["accessors"][0]["max"] = {1, 1, 0};
                              }));
         },
         "accessors[0]: min has 2 numbers, not the 3 of a VEC3 (ARRAY_LENGTH_NOT_IN_LIST)"},
        {"member of the wrong type",
         [](const fs::path& dir) {
             return withMaterial(dir, {{"name", "tile"}, {"pbrMetallicRoughness", {"shiny"}}});
         },
         "materials[0] \"tile\": pbrMetallicRoughness [\"shiny\"] is not an object "
         "(TYPE_MISMATCH)"},
        {"nested member of the wrong type",
         [](const fs::path& dir) {
             return withMaterial(dir, {{"name", "tile"},
                                       {"pbrMetallicRoughness", {{"baseColorFactor", {1, 1, "1", 1}}}}});
         },
         "materials[0] \"tile\": pbrMetallicRoughness.baseColorFactor[2] \"1\" is not a number "
         "(TYPE_MISMATCH)"},
        {"array of the wrong length",
         [](const fs::path& dir) {
             return writeGltf(dir, triangleWith([](json& d) {
                                  d["nodes"][0]["rotation"] = {0, 0, 1};
                              }));
         },
         "nodes[0]: rotation has 3 elements, not 4 (ARRAY_LENGTH_NOT_IN_LIST)"},
        {"image data not of its mimeType",
         [](const fs::path& dir) {
             GltfBuilder b = triangle();
             b.doc["images"] = json::array(
                 {{{"bufferView", b.addView(pngBytes(Image8{1, 1, {1, 2, 3, 4}}))},
                   {"mimeType", "image/jpeg"}}});
             return writeGlb(dir, b.glb());
         },
         "images[0]: mimeType \"image/jpeg\" but the data is \"image/png\" "
         "(IMAGE_MIME_TYPE_INVALID)"},
        {"PNG with a wrong CRC",
         [](const fs::path& dir) {
             std::string png = pngBytes(Image8{1, 1, {1, 2, 3, 4}});
             png[png.find("IDAT") + 5] ^= 1;
             test::writeFile(dir / "damaged.png", png);
             return writeGltf(dir, triangleWith([](json& d) {
                                  d["images"] = json::array({{{"uri", "damaged.png"}}});
                              }));
         },
         "images[0]: PNG chunk IDAT at byte 33: CRC ..."},
        {"image uri naming a folder",
         [](const fs::path& dir) {
             fs::create_directories(dir / "textures");
             return writeGltf(dir, triangleWith([](json& d) {
                                  d["images"] = json::array({{{"uri", "textures"}}});
                              }));
         },
         "images[0]: uri \"textures\": not a regular file"},
        {"image uri naming a FIFO",
         [](const fs::path& dir) {
             if (mkfifo((dir / "pipe.png").c_str(), 0600) != 0)
                 ADD_FAILURE() << "mkfifo failed";
             return writeGltf(dir, triangleWith([](json& d) {
                                  d["images"] = json::array({{{"uri", "pipe.png"}}});
                              }));
         },
         "images[0]: uri \"pipe.png\": not a regular file"},
        {"image over the largest side",
         [](const fs::path& dir) {
             const std::vector<std::uint8_t> png = test::pngHeaderClaiming(100000, 100000);
             test::writeFile(dir / "huge.png", std::string(png.begin(), png.end()));
             return writeGltf(dir, triangleWith([](json& d) {
                                  d["images"] = json::array({{{"uri", "huge.png"}}});
                              }));
         },
         "images[0]: a 100000x100000 image; images may be 1 to 16384 pixels a side"},
        {"images decoding past the memory limit",
         [](const fs::path& dir) {
             // Five headers of 16384² each claim 5 GiB decoded in a file of 300 bytes.
             const std::vector<std::uint8_t> png = test::pngHeaderClaiming(16384, 16384);
             test::writeFile(dir / "big.png", std::string(png.begin(), png.end()));
             return writeGltf(dir, triangleWith([](json& d) {
                                  for (int i = 0; i < 5; ++i)
                                      d["images"].push_back({{"uri", "big.png"}});
                              }));
         },
         "images[1]: the images decode to more than 1024 MiB (LoadLimits::imageBytes; vitrum "
         "--max-image-mib)"},
        {"glass volume that is not closed",
         [](const fs::path& dir) {
             GltfBuilder b;
             b.push("materials", {{"name", "water"},
                                  {"extensions",
                                   {{"KHR_materials_transmission", {{"transmissionFactor", 1.0}}},
                                    {"KHR_materials_volume", {{"thicknessFactor", 0.2}}}}}});
             b.addNode({{"name", "sheet"}, {"mesh", b.addTriangleMesh(0)}});
             return writeGltf(dir, b.withBuffer());
         },
         "nodes[0] \"sheet\": its glass volume is not closed: the edge from (0, 0, 0) to (1, 0, "
         "0) borders one face only (SCENES.md: a volume is a closed mesh)"},
        {"two glass volumes nested",
         [](const fs::path& dir) {
             GltfBuilder b;
             b.push("materials", {{"name", "glass"},
                                  {"extensions",
                                   {{"KHR_materials_transmission", {{"transmissionFactor", 1.0}}},
                                    {"KHR_materials_volume", {{"thicknessFactor", 1.0}}}}}});
             const int mesh = b.addTetrahedronMesh(0);
             b.addNode({{"name", "big"}, {"mesh", mesh}, {"scale", {4, 4, 4}}});
             b.addNode({{"name", "small"}, {"mesh", mesh}, {"translation", {0.2, 0.2, 0.2}}});
             return writeGltf(dir, b.withBuffer());
         },
         "nodes[1] \"small\": its glass volume meets that of nodes[0] \"big\": lies inside it "
         "(its corner (0.2, 0.2, 0.2)) (SCENES.md: volumes do not nest or touch)"},
        {"portal to an unknown cell",
         [](const fs::path& dir) {
             json doc = twoRooms(squareDoor).withBuffer();
             doc["nodes"][4]["extras"]["vitrum"]["portal"]["cells"][1] = "C";
             return writeGltf(dir, doc);
         },
         "nodes[4] \"door\": extras.vitrum.portal: cell \"C\" is not a cell of the scene"},
    };
    return table;
}

TEST(LoaderScene, ANodeChainThousandsDeepLoadsWithoutExhaustingTheStack) {
    // 12,000 nodes each the only child of the one before, the last with the triangle.
    json doc = triangle().withBuffer();
    const int depth = 12000;
    json nodes = json::array();
    for (int i = 0; i < depth - 1; ++i)
        nodes.push_back({{"children", {i + 1}}, {"translation", {0.0, 0.001, 0.0}}});
    nodes.push_back({{"mesh", 0}});
    doc["nodes"] = nodes;
    doc["scenes"] = json::array({{{"nodes", {0}}}});
    Result<Scene> scene = loadScene(writeGltf(test::makeTempDir("deep-chain"), doc));
    ASSERT_TRUE(scene) << scene.error().message;
    ASSERT_EQ(scene->instances.size(), 1u);
    // Each level moves it 1 mm up (to float rounding, 12,000 products of matrices deep).
    EXPECT_NEAR(scene->instances[0].world[3].y, 0.001f * (depth - 1), 0.01f);
}

TEST(LoaderBadInput, EachIsRefusedInOneLineNamingFileObjectAndReason) {
    for (const BadInput& input : badInputs()) {
        SCOPED_TRACE(input.what);
        const fs::path dir = test::makeTempDir("bad");
        const fs::path path = input.make(dir);
        Result<Scene> scene = loadScene(path);
        ASSERT_FALSE(scene);
        const std::string& message = scene.error().message;
        EXPECT_EQ(message.find('\n'), std::string::npos) << message;
        const std::string prefix = path.string() + ": ";
        ASSERT_EQ(message.substr(0, prefix.size()), prefix) << message;
        const std::string rest = message.substr(prefix.size());
        // An expected text ending in " ..." is a prefix: the rest is a measured distance.
        const std::string ellipsis = " ...";
        if (input.expected.ends_with(ellipsis)) {
            const std::string head = input.expected.substr(0, input.expected.size() - 3);
            EXPECT_EQ(rest.substr(0, head.size()), head);
        } else {
            EXPECT_EQ(rest, input.expected);
        }
    }
}

TEST(LoaderBadInput, KeptFilesInTestsDataAreRefused) {
    const fs::path data = fs::path(VITRUM_SOURCE_DIR) / "tests" / "data";
    const std::pair<const char*, const char*> kept[] = {
        {"truncated.glb", "GLB: header length 1032 exceeds the file's 100 bytes: the file is "
                          "truncated (GLB_LENGTH_MISMATCH)"},
        {"image_bufferview_oob.glb",
         "images[0]: bufferView 7 does not exist (UNRESOLVED_REFERENCE)"},
        {"node_cycle.gltf", "nodes[0] \"a\": is its own ancestor (NODE_LOOP)"},
        {"escape/scene.gltf", "images[0]: uri \"../secret.png\": leaves the scene's folder"},
        {"accessor_too_long.gltf",
         "accessors[0] \"Cube_pos\": byteOffset 16 + 3 elements × 12 bytes = 52 exceeds "
         "bufferViews[0] length 36 (ACCESSOR_TOO_LONG)"},
    };
    for (const auto& [file, expected] : kept) {
        const fs::path path = data / file;
        Result<Scene> scene = loadScene(path);
        ASSERT_FALSE(scene) << file;
        EXPECT_EQ(scene.error().message, path.string() + ": " + expected);
    }
}

// Debian's assimp-testmodels (scripts/setup.sh installs them): the malformed glTF 2.0 files
// assimp's own tests keep, each refused with the reason it was made for.
TEST(LoaderBadInput, AssimpsMalformedTestModelsAreRefusedForWhatTheyBreak) {
    const fs::path models = "/usr/share/assimp/models/glTF2";
    ASSERT_TRUE(fs::is_directory(models))
        << models << " is missing: scripts/setup.sh installs Debian's assimp-testmodels";
    const std::pair<const char*, const char*> malformed[] = {
        {"RecursiveNodes/RecursiveNodes.gltf", "nodes[0]: is its own ancestor (NODE_LOOP)"},
        {"IndexOutOfRange/IndexOutOfRange.gltf",
         "accessors[0]: index 255 (element 0) is not below the vertex count 24 of meshes[0] "
         "\"Mesh\" primitives[0] (ACCESSOR_INDEX_OOB)"},
        {"IndexOutOfRange/AllIndicesOutOfRange.gltf",
         "accessors[0]: index 65535 (element 0) is not below the vertex count 24 of meshes[0] "
         "\"Mesh\" primitives[0] (ACCESSOR_INDEX_OOB)"},
        {"MissingBin/BoxTextured.gltf", "buffers[0]: uri \"BoxTextured0.bin\": file not found"},
        {"BoxWithInfinites-glTF-Binary/BoxWithInfinites.glb",
         "accessors[2]: element 0 is not a finite number (ACCESSOR_INVALID_FLOAT)"},
        {"IncorrectVertexArrays/Cube.gltf",
         "bufferViews[2]: byteOffset 504 + byteLength 432 exceeds buffers[0] length 514 "
         "(BUFFER_VIEW_TOO_LONG)"},
        {"SchemaFailures/sceneWrongType.gltf", "scene: \"hello\" is not an index (TYPE_MISMATCH)"},
        {"wrongTypes/badArray.gltf",
         "meshes[0] \"Mesh\": primitives {\"indices\":0,\"material\":0,\"mode\":4,\"n... is not "
         "an array (TYPE_MISMATCH)"},
        {"wrongTypes/badExtension.gltf",
         "materials[0] \"Texture\": pbrMetallicRoughness.baseColorTexture.extensions."
         "KHR_texture_transform \"Not an object\" is not an object (TYPE_MISMATCH)"},
        {"wrongTypes/badNumber.gltf",
         "materials[0] \"Texture\": normalTexture.scale \"not a number\" is not a number "
         "(TYPE_MISMATCH)"},
        {"wrongTypes/badObject.gltf",
         "materials[0] \"Texture\": pbrMetallicRoughness [\"not an object\"] is not an object "
         "(TYPE_MISMATCH)"},
        {"wrongTypes/badString.gltf", "scenes[0]: name 42 is not a string (TYPE_MISMATCH)"},
        {"wrongTypes/badUint.gltf",
         "materials[0] \"Texture\": pbrMetallicRoughness.baseColorTexture.index -1 is not an "
         "index (UNRESOLVED_REFERENCE)"},
    };
    for (const auto& [file, expected] : malformed) {
        const fs::path path = models / file;
        Result<Scene> scene = loadScene(path);
        ASSERT_FALSE(scene) << file;
        EXPECT_EQ(scene.error().message, path.string() + ": " + expected);
    }
    // And the well-formed models of the same set that vitrum reads load.
    for (const char* file : {"BoxTextured-glTF/BoxTextured.gltf",
                             "BoxTextured-glTF-Binary/BoxTextured.glb",
                             "BoxTextured-glTF-Embedded/BoxTextured.gltf",
                             "2CylinderEngine-glTF-Binary/2CylinderEngine.glb"}) {
        Result<Scene> scene = loadScene(models / file);
        EXPECT_TRUE(scene) << file << ": " << scene.error().message;
    }
}

TEST(LoaderBadInput, LoadLimitsRefuseWhatWouldTakeMoreMemoryBeforeTakingIt) {
    GltfBuilder b = triangle();
    b.doc["images"] = json::array({{{"bufferView", b.addView(pngBytes(Image8{4, 4, std::vector<std::uint8_t>(64, 9)}))},
                                    {"mimeType", "image/png"}}});
    const std::vector<std::uint8_t> glb = toBytes(b.glb());
    ASSERT_TRUE(loadSceneFromMemory(glb, "fits.glb", {}));
    // 4 x 4 RGBA8 is 64 bytes decoded; the triangle's 3 vertices are 144 bytes, 12 of indices.
    LoadLimits images;
    images.imageBytes = 63;
    EXPECT_EQ(loadSceneFromMemory(glb, "images.glb", {}, images).error().message,
              "images.glb: images[0]: the images decode to more than 63 bytes "
              "(LoadLimits::imageBytes; vitrum --max-image-mib)");
    LoadLimits geometry;
    geometry.geometryBytes = 100;
    EXPECT_EQ(loadSceneFromMemory(glb, "geometry.glb", {}, geometry).error().message,
              "geometry.glb: meshes[0] primitives[0]: the meshes need more than 100 bytes of "
              "vertices and indices (LoadLimits::geometryBytes; vitrum --max-geometry-mib)");
}

TEST(LoaderBadInput, FromMemoryNoFileMayBeRead) {
    const std::string text = triangle().withBuffer("scene.bin").dump();
    Result<Scene> scene = loadSceneFromMemory(toBytes(text), "mem.gltf", {});
    ASSERT_FALSE(scene);
    EXPECT_EQ(scene.error().message, "mem.gltf: buffers[0]: uri \"scene.bin\": no folder to read "
                                     "files from (the scene was loaded from memory)");
}

TEST(LoaderBadInput, EveryPrefixOfAGlbIsRefusedWithoutACrash) {
    GltfBuilder b = triangle();
    b.doc["images"] = json::array({{{"bufferView", b.addView(pngBytes(Image8{1, 1, {1, 2, 3, 4}}))},
                                    {"mimeType", "image/png"}}});
    const std::string glb = b.glb();
    ASSERT_TRUE(loadSceneFromMemory(toBytes(glb), "whole.glb", {}));
    for (std::size_t size = 0; size < glb.size(); size += 7) {
        Result<Scene> scene = loadSceneFromMemory(toBytes(glb.substr(0, size)), "cut.glb", {});
        ASSERT_FALSE(scene) << size;
        EXPECT_EQ(scene.error().message.rfind("cut.glb: GLB: ", 0), 0u) << scene.error().message;
    }
}

} // namespace
} // namespace vitrum
