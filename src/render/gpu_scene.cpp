#include "render/gpu_scene.h"

#include "gl/shader.h"
#include "render/shader_interface.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace vitrum {
namespace {

// std430 layout of one light; must match `struct Light` in shaders/surface.frag.
struct GpuLight {
    glm::vec4 positionType;   // xyz world position (m), w: 0 directional, 1 point, 2 spot
    glm::vec4 directionRange; // xyz unit direction the light points, w: range (m, 0 = none)
    glm::vec4 colorIntensity; // rgb linear colour, w: intensity
    glm::vec4 cone;           // x: cos(outer), y: cos(inner)
};

GpuPortal uploadPortal(const Scene& scene, const Portal& portal, const GpuPrimitive& primitive) {
    const Primitive& source =
        scene.meshes[scene.instances[portal.instance].mesh].primitives[portal.primitive];
    std::vector<std::uint32_t> indices;
    for (std::uint32_t t : portal.triangles)
        indices.insert(indices.end(), source.indices.begin() + 3 * t,
                       source.indices.begin() + 3 * t + 3);
    GpuPortal gpu;
    glNamedBufferStorage(gpu.indices.id(),
                         static_cast<GLsizeiptr>(indices.size() * sizeof(std::uint32_t)),
                         indices.data(), 0);
    bindVertexFormat(gpu.vertexArray.id(), primitive.vertices);
    glVertexArrayElementBuffer(gpu.vertexArray.id(), gpu.indices.id());
    gpu.indexCount = static_cast<GLsizei>(indices.size());
    return gpu;
}

GpuPrimitive uploadPrimitive(const Primitive& primitive) {
    GpuPrimitive gpu;
    glNamedBufferStorage(gpu.vertices.id(),
                         static_cast<GLsizeiptr>(primitive.vertices.size() * sizeof(Vertex)),
                         primitive.vertices.data(), 0);
    glNamedBufferStorage(gpu.indices.id(),
                         static_cast<GLsizeiptr>(primitive.indices.size() * sizeof(std::uint32_t)),
                         primitive.indices.data(), 0);
    bindVertexFormat(gpu.vertexArray.id(), gpu.vertices);
    glVertexArrayElementBuffer(gpu.vertexArray.id(), gpu.indices.id());
    gpu.indexCount = static_cast<GLsizei>(primitive.indices.size());
    return gpu;
}

GpuTexture uploadTexture(const TextureImage& image, const Sampler& sampler) {
    GpuTexture gpu;
    const int levels =
        1 + static_cast<int>(std::floor(std::log2(std::max(image.width, image.height))));
    // sRGB storage: the sampler decodes to linear before it filters (SCENES.md "Colour").
    glTextureStorage2D(gpu.texture.id(), levels, GL_SRGB8_ALPHA8, image.width, image.height);
    glTextureSubImage2D(gpu.texture.id(), 0, 0, 0, image.width, image.height, GL_RGBA,
                        GL_UNSIGNED_BYTE, image.rgba.data());
    glGenerateTextureMipmap(gpu.texture.id());
    glSamplerParameteri(gpu.sampler.id(), GL_TEXTURE_MAG_FILTER, sampler.magFilter);
    glSamplerParameteri(gpu.sampler.id(), GL_TEXTURE_MIN_FILTER, sampler.minFilter);
    glSamplerParameteri(gpu.sampler.id(), GL_TEXTURE_WRAP_S, sampler.wrapS);
    glSamplerParameteri(gpu.sampler.id(), GL_TEXTURE_WRAP_T, sampler.wrapT);
    return gpu;
}

} // namespace

void bindVertexFormat(GLuint vao, const gl::Buffer& vertices) {
    glVertexArrayVertexBuffer(vao, 0, vertices.id(), 0, sizeof(Vertex));
    const struct {
        GLuint location;
        GLint size;
        size_t offset;
    } attributes[] = {{shader::kPositionAttribute, 3, offsetof(Vertex, position)},
                      {shader::kNormalAttribute, 3, offsetof(Vertex, normal)},
                      {shader::kUvAttribute, 2, offsetof(Vertex, uv)},
                      {shader::kColorAttribute, 4, offsetof(Vertex, color)}};
    for (const auto& a : attributes) {
        glEnableVertexArrayAttrib(vao, a.location);
        glVertexArrayAttribFormat(vao, a.location, a.size, GL_FLOAT, GL_FALSE,
                                  static_cast<GLuint>(a.offset));
        glVertexArrayAttribBinding(vao, a.location, 0);
    }
}

Result<GpuScene> uploadScene(const Scene& scene) {
    GpuScene gpu;
    for (const Mesh& mesh : scene.meshes) {
        std::vector<GpuPrimitive>& primitives = gpu.meshes.emplace_back();
        for (const Primitive& primitive : mesh.primitives)
            primitives.push_back(uploadPrimitive(primitive));
    }
    for (const Portal& portal : scene.portals)
        gpu.portals.push_back(uploadPortal(
            scene, portal, gpu.meshes[scene.instances[portal.instance].mesh][portal.primitive]));
    for (const Texture& texture : scene.textures)
        gpu.textures.push_back(uploadTexture(scene.images[texture.image], texture.sampler));

    std::vector<GpuLight> lights;
    for (const Light& light : scene.lights) {
        const auto type = static_cast<float>(shader::lightTypeCode(light.type));
        lights.push_back({glm::vec4(light.position, type),
                          glm::vec4(light.direction, light.range.value_or(0.0f)),
                          glm::vec4(light.color, light.intensity),
                          glm::vec4(std::cos(light.outerConeAngle), std::cos(light.innerConeAngle),
                                    0.0f, 0.0f)});
    }
    // An empty storage buffer cannot be bound; one unused light keeps the binding valid.
    if (lights.empty())
        lights.push_back({});
    glNamedBufferStorage(gpu.lights.id(), static_cast<GLsizeiptr>(lights.size() * sizeof(GpuLight)),
                         lights.data(), 0);
    gpu.lightCount = static_cast<int>(scene.lights.size());
    if (std::string error = gl::takeGlErrors(); !error.empty())
        return Error{scene.source + ": uploading the scene to the GPU failed (" + error + ")"};
    return gpu;
}

} // namespace vitrum
