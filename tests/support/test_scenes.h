// Small scenes made in code for tests: materials of each kind and a way to place shapes.
#pragma once

#include "vitrum/shapes.h"
#include "vitrum/scene.h"
#include "vitrum/scene_io.h"
#include "vitrum/settings.h"

#include <glm/gtc/matrix_transform.hpp>

#include <string>

namespace vitrum::test {

inline Material unlitMaterial(glm::vec3 colour) {
    Material m;
    m.name = "unlit";
    m.kind = MaterialKind::Unlit;
    m.baseColorFactor = glm::vec4(colour, 1.0f);
    return m;
}

inline Material mirrorMaterial(float tint = 1.0f) {
    return makeMirrorMaterial("mirror", glm::vec3(tint));
}

inline Material glassVolume(float ior = 1.5f) {
    return makeGlassMaterial("glass", glm::vec3(1.0f), ior, 1.0f);
}

// Adds `material` and an instance of `primitive` with it at `world`; returns the instance.
inline int place(Scene& scene, const std::string& name, Primitive primitive,
                 const Material& material, const glm::mat4& world) {
    scene.materials.push_back(material);
    primitive.material = static_cast<int>(scene.materials.size()) - 1;
    scene.meshes.push_back({name, {std::move(primitive)}});
    scene.instances.push_back({name, -1, static_cast<int>(scene.meshes.size()) - 1, world, 0, {}});
    return static_cast<int>(scene.instances.size()) - 1;
}

inline RenderSettings sized(int width, int height, int msaaSamples = 0) {
    RenderSettings settings;
    settings.width = width;
    settings.height = height;
    settings.msaaSamples = msaaSamples;
    return settings;
}

inline glm::mat4 translation(glm::vec3 t) { return glm::translate(glm::mat4(1.0f), t); }

// A camera at `eye` looking at `target` with +Y up.
inline Camera lookingAt(glm::vec3 eye, glm::vec3 target, float yfovDegrees = 60.0f) {
    Camera camera;
    camera.name = "test";
    camera.world = glm::inverse(glm::lookAt(eye, target, glm::vec3(0.0f, 1.0f, 0.0f)));
    camera.yfov = glm::radians(yfovDegrees);
    camera.znear = 0.05f;
    camera.zfar = 100.0f;
    return camera;
}

// Two parallel 2 m × 2 m mirrors facing each other across z = ±1.5, with an unlit marker
// between them.
inline Scene facingMirrors(float tint = 1.0f) {
    Scene scene;
    scene.source = "facing mirrors";
    place(scene, "mirror_a", makeQuad(2.0f, 2.0f, 0), mirrorMaterial(tint),
          translation({0.0f, 0.0f, -1.5f}));
    place(scene, "mirror_b", makeQuad(2.0f, 2.0f, 0), mirrorMaterial(tint),
          glm::rotate(translation({0.0f, 0.0f, 1.5f}), glm::radians(180.0f),
                      glm::vec3(0.0f, 1.0f, 0.0f)));
    place(scene, "marker", makeBox(glm::vec3(0.2f), 0), unlitMaterial({1.0f, 0.0f, 0.0f}),
          translation({0.3f, 0.0f, 0.0f}));
    (void)finalizeScene(scene);
    return scene;
}

} // namespace vitrum::test
