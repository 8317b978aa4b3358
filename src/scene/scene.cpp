#include "vitrum/scene.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>

namespace vitrum {

const char* toString(MaterialKind kind) {
    switch (kind) {
    case MaterialKind::Unlit: return "unlit";
    case MaterialKind::Lit: return "lit";
    case MaterialKind::Mirror: return "mirror";
    case MaterialKind::Glass: return "glass";
    }
    return "?";
}

const char* toString(PortalKind kind) { return kind == PortalKind::Mirror ? "mirror" : "glass"; }

namespace {
constexpr struct {
    RefractionMode mode;
    const char* name;
} kRefractionModes[] = {
    {RefractionMode::Paper, "paper"},   {RefractionMode::PaperCenter, "paper-center"},
    {RefractionMode::Axis, "axis"},     {RefractionMode::ApparentDepth, "apparent-depth"},
    {RefractionMode::Vertex, "vertex"}, {RefractionMode::None, "none"}};
} // namespace

const char* toString(RefractionMode mode) {
    for (const auto& m : kRefractionModes)
        if (m.mode == mode)
            return m.name;
    return "?";
}

bool parseRefractionMode(const std::string& text, RefractionMode& mode) {
    for (const auto& m : kRefractionModes)
        if (text == m.name) {
            mode = m.mode;
            return true;
        }
    return false;
}

Bounds Scene::bounds() const {
    Bounds b;
    for (const Instance& instance : instances)
        for (const Primitive& primitive : meshes[instance.mesh].primitives)
            for (const Vertex& v : primitive.vertices)
                b.add(glm::vec3(instance.world * glm::vec4(v.position, 1.0f)));
    return b;
}

std::size_t Scene::triangleCount() const {
    std::size_t count = 0;
    for (const Instance& instance : instances)
        for (const Primitive& primitive : meshes[instance.mesh].primitives)
            count += primitive.indices.size() / 3;
    return count;
}

const Camera* Scene::findCamera(const std::string& name) const {
    for (const Camera& camera : cameras)
        if (camera.name == name)
            return &camera;
    return nullptr;
}

Camera framingCamera(const Scene& scene) {
    Camera camera;
    camera.name = "<framing>";
    camera.yfov = glm::radians(45.0f);
    const Bounds b = scene.bounds();
    const glm::vec3 centre = b.empty() ? glm::vec3(0.0f) : b.center();
    const float radius = b.empty() ? 1.0f : std::max(0.5f * b.extent(), 1e-3f);
    const float distance = radius / std::sin(0.5f * camera.yfov);
    camera.world = glm::translate(glm::mat4(1.0f), centre + glm::vec3(0.0f, 0.0f, distance));
    camera.znear = std::max(distance - radius, distance * 1e-3f) * 0.5f;
    camera.zfar = distance + 2.0f * radius;
    return camera;
}

} // namespace vitrum
