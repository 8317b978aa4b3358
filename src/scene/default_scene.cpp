// The built-in default scene: the set of the paper's Figure 9. A closed room 8 m × 3 m × 8 m
// (floor at y = 0, centred on the origin) with brick walls, a tiled floor and a checked ceiling,
// a few lit objects, a glass cube (a closed volume, n = 1.5) on a pedestal and a wall mirror.
#include "vitrum/scene_io.h"

#include "math/check.h"
#include "vitrum/shapes.h"

#include <glm/gtc/matrix_transform.hpp>

#include <cstdint>

namespace vitrum {
namespace {

constexpr int kTextureSize = 256;

// A deterministic hash in [0, 1) for per-brick and per-tile colour variation.
float hash01(int a, int b) {
    std::uint32_t h =
        static_cast<std::uint32_t>(a) * 73856093u ^ static_cast<std::uint32_t>(b) * 19349663u;
    h ^= h >> 13;
    h *= 0x5bd1e995u;
    h ^= h >> 15;
    return static_cast<float>(h & 0xffffu) / 65536.0f;
}

// Texture pixels are sRGB-encoded 8-bit, as a glTF base colour texture's are.
TextureImage makeTexture(const std::string& name, auto&& colourAt) {
    TextureImage image{name, kTextureSize, kTextureSize, {}};
    image.rgba.reserve(static_cast<size_t>(kTextureSize) * kTextureSize * 4);
    for (int y = 0; y < kTextureSize; ++y)
        for (int x = 0; x < kTextureSize; ++x) {
            const glm::u8vec3 c = colourAt(x, y);
            image.rgba.insert(image.rgba.end(), {c.r, c.g, c.b, 255});
        }
    return image;
}

// Four courses of bricks 128 × 64 texels, every other course offset by half a brick.
TextureImage brickTexture() {
    return makeTexture("brick", [](int x, int y) {
        const int course = y / 64;
        const int shifted = x + (course % 2) * 64;
        const int brick = shifted / 128;
        const bool mortar = y % 64 < 6 || shifted % 128 < 6;
        if (mortar)
            return glm::u8vec3(190, 184, 172);
        const float v = hash01(brick, course);
        return glm::u8vec3(150 + static_cast<int>(50 * v), 62 + static_cast<int>(20 * v),
                           44 + static_cast<int>(12 * v));
    });
}

// Two by two tiles of 128 texels with grout between them, cream and terracotta.
TextureImage tileTexture() {
    return makeTexture("tiles", [](int x, int y) {
        if (x % 128 < 4 || y % 128 < 4)
            return glm::u8vec3(70, 66, 60);
        const bool dark = ((x / 128) + (y / 128)) % 2 == 1;
        return dark ? glm::u8vec3(168, 92, 60) : glm::u8vec3(226, 214, 188);
    });
}

// Eight by eight checks.
TextureImage checkerTexture() {
    return makeTexture("checker", [](int x, int y) {
        const bool dark = ((x / 32) + (y / 32)) % 2 == 1;
        return dark ? glm::u8vec3(90, 96, 110) : glm::u8vec3(214, 216, 222);
    });
}

class SceneBuilder {
public:
    Scene scene;

    int texture(TextureImage image) {
        scene.images.push_back(std::move(image));
        scene.textures.push_back({static_cast<int>(scene.images.size()) - 1, Sampler{}});
        return static_cast<int>(scene.textures.size()) - 1;
    }
    int material(Material m) {
        scene.materials.push_back(std::move(m));
        return static_cast<int>(scene.materials.size()) - 1;
    }
    int mesh(const std::string& name, Primitive primitive) {
        scene.meshes.push_back({name, {std::move(primitive)}});
        return static_cast<int>(scene.meshes.size()) - 1;
    }
    void instance(const std::string& name, int mesh, const glm::mat4& world) {
        scene.instances.push_back({name, -1, mesh, world, 0, {}});
    }
    void camera(const std::string& name, glm::vec3 eye, glm::vec3 target, float yfovDegrees) {
        Camera c;
        c.name = name;
        c.world = glm::inverse(glm::lookAt(eye, target, glm::vec3(0.0f, 1.0f, 0.0f)));
        c.yfov = glm::radians(yfovDegrees);
        c.znear = 0.05f;
        c.zfar = 50.0f;
        scene.cameras.push_back(c);
    }
    void pointLight(const std::string& name, glm::vec3 position, glm::vec3 colour,
                    float intensity) {
        Light light;
        light.name = name;
        light.type = LightType::Point;
        light.position = position;
        light.color = colour;
        light.intensity = intensity;
        scene.lights.push_back(light);
    }
};

Material litMaterial(const std::string& name, glm::vec3 colour, int texture = -1) {
    Material m;
    m.name = name;
    m.kind = MaterialKind::Lit;
    m.baseColorFactor = glm::vec4(colour, 1.0f);
    m.baseColorTexture = texture;
    m.metallic = 0.0f;
    m.roughness = 0.8f;
    return m;
}

glm::mat4 at(glm::vec3 position, float yawDegrees = 0.0f) {
    return glm::rotate(glm::translate(glm::mat4(1.0f), position), glm::radians(yawDegrees),
                       glm::vec3(0.0f, 1.0f, 0.0f));
}

} // namespace

Scene makeDefaultScene() {
    SceneBuilder b;
    b.scene.source = "<default>";
    b.scene.settings.ambient = glm::vec3(0.12f);

    const int brick = b.material(litMaterial("brick", glm::vec3(1.0f), b.texture(brickTexture())));
    const int tiles = b.material(litMaterial("tiles", glm::vec3(1.0f), b.texture(tileTexture())));
    const int checker =
        b.material(litMaterial("checker", glm::vec3(1.0f), b.texture(checkerTexture())));
    const int stone = b.material(litMaterial("stone", {0.45f, 0.43f, 0.4f}));
    const int red = b.material(litMaterial("red", {0.7f, 0.08f, 0.06f}));
    const int green = b.material(litMaterial("green", {0.1f, 0.5f, 0.15f}));
    const int blue = b.material(litMaterial("blue", {0.1f, 0.2f, 0.65f}));
    const int orange = b.material(litMaterial("orange", {0.85f, 0.4f, 0.05f}));

    const int mirrorMaterial = b.material(makeMirrorMaterial("mirror", glm::vec3(0.92f)));
    const int glassMaterial =
        b.material(makeGlassMaterial("glass", {0.9f, 1.0f, 0.95f}, 1.5f, 0.6f));

    // The room: each surface a quad facing inwards; texture repeats every metre (walls, floor)
    // or two metres (ceiling).
    const float half = 4.0f, height = 3.0f;
    const int floorMesh = b.mesh("floor", makeQuad(2 * half, 2 * half, tiles, 1.0f));
    const int ceilingMesh = b.mesh("ceiling", makeQuad(2 * half, 2 * half, checker, 2.0f));
    const int wallMesh = b.mesh("wall", makeQuad(2 * half, height, brick, 1.0f));
    const glm::vec3 xAxis(1.0f, 0.0f, 0.0f);
    b.instance("floor", floorMesh, glm::rotate(glm::mat4(1.0f), glm::radians(-90.0f), xAxis));
    b.instance("ceiling", ceilingMesh,
               glm::rotate(glm::translate(glm::mat4(1.0f), {0.0f, height, 0.0f}),
                           glm::radians(90.0f), xAxis));
    b.instance("wall_north", wallMesh, at({0.0f, 0.5f * height, -half}));
    b.instance("wall_south", wallMesh, at({0.0f, 0.5f * height, half}, 180.0f));
    b.instance("wall_east", wallMesh, at({half, 0.5f * height, 0.0f}, -90.0f));
    b.instance("wall_west", wallMesh, at({-half, 0.5f * height, 0.0f}, 90.0f));

    // Objects, some placed behind the cube so that refraction has something to show. The cube
    // floats 1 mm above the pedestal: volumes do not touch other surfaces (SCENES.md).
    b.instance("pedestal", b.mesh("pedestal", makeBox({0.7f, 0.8f, 0.7f}, stone)),
               at({0.0f, 0.4f, 0.0f}));
    b.instance("glass_cube", b.mesh("glass_cube", makeBox(glm::vec3(0.6f), glassMaterial)),
               at({0.0f, 1.101f, 0.0f}, 30.0f));
    b.instance("red_box", b.mesh("red_box", makeBox(glm::vec3(0.6f), red)),
               at({-2.2f, 0.3f, -1.8f}, 20.0f));
    b.instance("green_panel", b.mesh("green_panel", makeBox({0.9f, 1.2f, 0.3f}, green)),
               at({-0.3f, 0.6f, -2.3f}, -10.0f));
    b.instance("blue_column", b.mesh("blue_column", makeCylinder(0.3f, 2.2f, 16, blue)),
               at({-3.0f, 1.1f, 0.8f}));
    b.instance("orange_ball", b.mesh("orange_ball", makeSphere(0.4f, 32, 16, orange)),
               at({1.2f, 0.4f, -1.1f}));
    // The mirror hangs 2 cm in front of the north wall.
    b.instance("wall_mirror", b.mesh("wall_mirror", makeQuad(2.0f, 1.4f, mirrorMaterial)),
               at({1.8f, 1.5f, -half + 0.02f}));

    b.pointLight("ceiling_lamp", {0.0f, 2.3f, 0.5f}, {1.0f, 0.95f, 0.85f}, 3.0f);
    b.pointLight("fill_lamp", {-3.0f, 2.5f, 3.0f}, {0.85f, 0.9f, 1.0f}, 3.0f);

    b.camera("overview", {3.3f, 1.8f, 3.4f}, {0.0f, 1.0f, -0.5f}, 60.0f);
    b.camera("cube", {0.4f, 1.35f, 1.7f}, {0.0f, 1.1f, 0.0f}, 50.0f);
    b.camera("mirror", {1.2f, 1.7f, 2.2f}, {1.7f, 1.35f, -half}, 50.0f);
    b.camera("corner", {-3.5f, 2.6f, 3.5f}, {0.5f, 0.8f, -1.0f}, 70.0f);

    // Made in code, so it cannot break the contract; finalizing only derives portals and cells.
    VITRUM_CHECK_OK(finalizeScene(b.scene));
    return std::move(b.scene);
}

} // namespace vitrum
