#include "vitrum/shapes.h"

#include <glm/gtc/constants.hpp>

#include <cmath>

namespace vitrum {
namespace {

// Appends a quad with corners origin, origin + u, origin + u + v, origin + v (counter-clockwise
// about u × v), with one flat normal.
void addQuad(Primitive& out, const glm::vec3& origin, const glm::vec3& u, const glm::vec3& v,
             float uvScale) {
    const auto base = static_cast<std::uint32_t>(out.vertices.size());
    const glm::vec3 normal = glm::normalize(glm::cross(u, v));
    const float lu = glm::length(u) / uvScale, lv = glm::length(v) / uvScale;
    const glm::vec3 corners[4] = {origin, origin + u, origin + u + v, origin + v};
    const glm::vec2 uvs[4] = {{0.0f, lv}, {lu, lv}, {lu, 0.0f}, {0.0f, 0.0f}};
    for (int i = 0; i < 4; ++i)
        out.vertices.push_back({corners[i], normal, uvs[i], glm::vec4(1.0f)});
    for (std::uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u})
        out.indices.push_back(base + i);
}

} // namespace

Primitive makeBox(const glm::vec3& size, int material, bool inward, float uvScale) {
    Primitive box;
    box.material = material;
    const glm::vec3 h = 0.5f * size;
    // Each face: a corner and two edges whose cross product points outwards.
    struct Face {
        glm::vec3 origin, u, v;
    };
    const Face faces[6] = {
        {{h.x, -h.y, h.z}, {0, 0, -size.z}, {0, size.y, 0}},  // +X
        {{-h.x, -h.y, -h.z}, {0, 0, size.z}, {0, size.y, 0}}, // -X
        {{-h.x, h.y, h.z}, {size.x, 0, 0}, {0, 0, -size.z}},  // +Y
        {{-h.x, -h.y, -h.z}, {size.x, 0, 0}, {0, 0, size.z}}, // -Y
        {{-h.x, -h.y, h.z}, {size.x, 0, 0}, {0, size.y, 0}},  // +Z
        {{h.x, -h.y, -h.z}, {-size.x, 0, 0}, {0, size.y, 0}}, // -Z
    };
    for (const Face& f : faces) {
        if (inward)
            addQuad(box, f.origin + f.u, -f.u, f.v, uvScale);
        else
            addQuad(box, f.origin, f.u, f.v, uvScale);
    }
    return box;
}

Primitive makeQuad(float width, float height, int material, float uvScale) {
    Primitive quad;
    quad.material = material;
    addQuad(quad, {-0.5f * width, -0.5f * height, 0.0f}, {width, 0.0f, 0.0f}, {0.0f, height, 0.0f},
            uvScale);
    return quad;
}

Primitive makeCylinder(float radius, float height, int sides, int material) {
    Primitive cylinder;
    cylinder.material = material;
    const float h = 0.5f * height;
    auto rim = [&](int i) {
        const float a = glm::two_pi<float>() * static_cast<float>(i % sides) / sides;
        return glm::vec3(radius * std::cos(a), 0.0f, -radius * std::sin(a));
    };
    for (int i = 0; i < sides; ++i) {
        const glm::vec3 a = rim(i), b = rim(i + 1);
        addQuad(cylinder, a + glm::vec3(0, -h, 0), b - a, {0.0f, height, 0.0f}, 1.0f);
    }
    // Caps as fans around their centres.
    for (float side : {1.0f, -1.0f}) {
        const auto centre = static_cast<std::uint32_t>(cylinder.vertices.size());
        const glm::vec3 normal(0.0f, side, 0.0f);
        cylinder.vertices.push_back({{0.0f, side * h, 0.0f}, normal, {0.5f, 0.5f}, glm::vec4(1)});
        for (int i = 0; i < sides; ++i) {
            const glm::vec3 p = rim(i) + glm::vec3(0.0f, side * h, 0.0f);
            cylinder.vertices.push_back(
                {p, normal, glm::vec2(0.5f) + 0.5f * glm::vec2(p.x, p.z) / radius, glm::vec4(1)});
        }
        for (int i = 0; i < sides; ++i) {
            const std::uint32_t a = centre + 1 + i, b = centre + 1 + (i + 1) % sides;
            // The rim runs counter-clockwise seen from +Y.
            if (side > 0)
                cylinder.indices.insert(cylinder.indices.end(), {centre, a, b});
            else
                cylinder.indices.insert(cylinder.indices.end(), {centre, b, a});
        }
    }
    return cylinder;
}

Primitive makeSphere(float radius, int slices, int stacks, int material) {
    Primitive sphere;
    sphere.material = material;
    for (int j = 0; j <= stacks; ++j) {
        const float theta = glm::pi<float>() * static_cast<float>(j) / stacks;
        for (int i = 0; i <= slices; ++i) {
            const float phi = glm::two_pi<float>() * static_cast<float>(i) / slices;
            const glm::vec3 n(std::sin(theta) * std::cos(phi), std::cos(theta),
                              -std::sin(theta) * std::sin(phi));
            sphere.vertices.push_back(
                {radius * n,
                 n,
                 {static_cast<float>(i) / slices, static_cast<float>(j) / stacks},
                 glm::vec4(1.0f)});
        }
    }
    const auto row = static_cast<std::uint32_t>(slices + 1);
    for (int j = 0; j < stacks; ++j)
        for (int i = 0; i < slices; ++i) {
            const std::uint32_t a = j * row + i, b = a + row;
            if (j != 0)
                sphere.indices.insert(sphere.indices.end(), {a, b, a + 1});
            if (j != stacks - 1)
                sphere.indices.insert(sphere.indices.end(), {a + 1, b, b + 1});
        }
    return sphere;
}

Material makeMirrorMaterial(const std::string& name, glm::vec3 tint) {
    Material m;
    m.name = name;
    m.kind = MaterialKind::Mirror;
    m.baseColorFactor = glm::vec4(tint, 1.0f);
    m.metallic = 1.0f;
    m.roughness = 0.0f;
    return m;
}

Material makeGlassMaterial(const std::string& name, glm::vec3 tint, float ior, float thickness) {
    Material m;
    m.name = name;
    m.kind = MaterialKind::Glass;
    m.baseColorFactor = glm::vec4(tint, 1.0f);
    m.metallic = 0.0f;
    m.roughness = 0.0f;
    m.transmission = 1.0f;
    m.thickness = thickness;
    m.ior = ior;
    return m;
}

} // namespace vitrum
