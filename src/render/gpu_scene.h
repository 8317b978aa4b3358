// A scene's GPU resources: one vertex array a primitive, textures with their samplers, and the
// lights in a shader storage buffer. Owned by the renderer; made once per scene.
#pragma once

#include "gl/handles.h"
#include "vitrum/error.h"
#include "vitrum/scene.h"

#include <vector>

namespace vitrum {

struct GpuPrimitive {
    gl::VertexArray vertexArray;
    gl::Buffer vertices;
    gl::Buffer indices;
    GLsizei indexCount = 0;
};

struct GpuTexture {
    gl::Texture texture{GL_TEXTURE_2D};
    gl::Sampler sampler;
};

// A portal's own triangles, drawn with its primitive's vertices.
struct GpuPortal {
    gl::VertexArray vertexArray;
    gl::Buffer indices;
    GLsizei indexCount = 0;
};

struct GpuScene {
    std::vector<std::vector<GpuPrimitive>> meshes; // [mesh][primitive]
    std::vector<GpuPortal> portals;                // [Scene::portals index]
    std::vector<GpuTexture> textures;
    gl::Buffer lights;
    int lightCount = 0;
};

Result<GpuScene> uploadScene(const Scene& scene);

// Binds `vertices` (an array of vitrum::Vertex) to the attributes of the vertex stages.
void bindVertexFormat(GLuint vao, const gl::Buffer& vertices);

} // namespace vitrum
