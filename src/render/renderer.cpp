#include "vitrum/renderer.h"

#include "gl/shader.h"
#include "math/camera_math.h"
#include "render/gpu_scene.h"

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <optional>

namespace vitrum {
namespace {

// Forward shading by SCENES.md "Surfaces". Positions and normals are shaded in world space.
constexpr const char* kVertexShader = R"(#version 450 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in vec2 uv;
layout(location = 3) in vec4 color;
layout(location = 0) uniform mat4 model;
layout(location = 1) uniform mat4 viewProjection;
layout(location = 2) uniform mat3 normalMatrix;
out vec3 worldPosition;
out vec3 worldNormal;
out vec2 texCoord;
out vec4 vertexColor;
void main() {
    vec4 world = model * vec4(position, 1.0);
    worldPosition = world.xyz;
    worldNormal = normalMatrix * normal;
    texCoord = uv;
    vertexColor = color;
    gl_Position = viewProjection * world;
}
)";

constexpr const char* kFragmentShader = R"(#version 450 core
struct Light {
    vec4 positionType;   // w: 0 directional, 1 point, 2 spot
    vec4 directionRange; // w: range, 0 for none
    vec4 colorIntensity;
    vec4 cone;           // cos(outer), cos(inner)
};
layout(std430, binding = 0) readonly buffer Lights { Light lights[]; };
layout(location = 3) uniform int shading;  // 0: L = B, 1: lit
layout(location = 4) uniform vec4 baseColorFactor;
layout(location = 5) uniform bool hasTexture;
layout(location = 6) uniform vec3 ambient;
layout(location = 7) uniform int lightCount;
layout(location = 8) uniform bool doubleSided;
layout(binding = 0) uniform sampler2D baseColorTexture;
in vec3 worldPosition;
in vec3 worldNormal;
in vec2 texCoord;
in vec4 vertexColor;
layout(location = 0) out vec4 fragColor;

vec3 irradiance(vec3 n) {
    vec3 sum = vec3(0.0);
    for (int i = 0; i < lightCount; ++i) {
        Light light = lights[i];
        int type = int(light.positionType.w);
        vec3 toLight;
        vec3 e = light.colorIntensity.rgb * light.colorIntensity.w;
        if (type == 0) {
            toLight = -light.directionRange.xyz;
        } else {
            vec3 d = light.positionType.xyz - worldPosition;
            float distance = length(d);
            float range = light.directionRange.w;
            if (range > 0.0 && distance > range)
                continue;
            toLight = d / distance;
            e /= distance * distance;
            if (type == 2) {
                // KHR_lights_punctual's cone falloff between the outer and inner angles.
                float cd = dot(light.directionRange.xyz, -toLight);
                float t = clamp((cd - light.cone.x) / max(light.cone.y - light.cone.x, 1e-4),
                                0.0, 1.0);
                e *= t * t;
            }
        }
        sum += max(dot(n, toLight), 0.0) * e;
    }
    return sum;
}

void main() {
    vec4 base = baseColorFactor * vertexColor;
    if (hasTexture)
        base *= texture(baseColorTexture, texCoord);
    vec3 color = base.rgb;
    if (shading == 1) {
        vec3 n = normalize(worldNormal);
        if (doubleSided && !gl_FrontFacing)
            n = -n;
        color *= ambient + irradiance(n);
    }
    fragColor = vec4(color, 1.0);
}
)";

constexpr int kLocationModel = 0;
constexpr int kLocationViewProjection = 1;
constexpr int kLocationNormalMatrix = 2;
constexpr int kLocationShading = 3;
constexpr int kLocationBaseColor = 4;
constexpr int kLocationHasTexture = 5;
constexpr int kLocationAmbient = 6;
constexpr int kLocationLightCount = 7;
constexpr int kLocationDoubleSided = 8;

// Where a frame is drawn: float colour so that sRGB encoding happens once, exactly, on
// read-back; with MSAA, a multisampled target resolved into a single-sampled one.
struct FrameTarget {
    int width = 0, height = 0, samples = 0;
    gl::Framebuffer framebuffer{gl::NoCreate};
    gl::Renderbuffer colour{gl::NoCreate};
    gl::Renderbuffer depth{gl::NoCreate};
    gl::Framebuffer resolved{gl::NoCreate};
    gl::Renderbuffer resolvedColour{gl::NoCreate};

    Status resize(int w, int h, int s) {
        if (w == width && h == height && s == samples)
            return {};
        width = w;
        height = h;
        samples = s;
        framebuffer = gl::Framebuffer();
        colour = gl::Renderbuffer();
        depth = gl::Renderbuffer();
        glNamedRenderbufferStorageMultisample(colour.id(), s, GL_RGBA32F, w, h);
        glNamedRenderbufferStorageMultisample(depth.id(), s, GL_DEPTH_COMPONENT32F, w, h);
        glNamedFramebufferRenderbuffer(framebuffer.id(), GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                                       colour.id());
        glNamedFramebufferRenderbuffer(framebuffer.id(), GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER,
                                       depth.id());
        if (Status complete = gl::checkFramebuffer(framebuffer, "frame target"); !complete)
            return complete;
        if (s > 0) {
            resolved = gl::Framebuffer();
            resolvedColour = gl::Renderbuffer();
            glNamedRenderbufferStorage(resolvedColour.id(), GL_RGBA32F, w, h);
            glNamedFramebufferRenderbuffer(resolved.id(), GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                                           resolvedColour.id());
            return gl::checkFramebuffer(resolved, "resolved frame target");
        }
        resolved = gl::Framebuffer(gl::NoCreate);
        return {};
    }
    GLuint readFramebuffer() const { return samples > 0 ? resolved.id() : framebuffer.id(); }
};

} // namespace

struct Renderer::Impl {
    const Scene& scene;
    GpuScene gpu;
    gl::Program forward;
    FrameTarget target;
    int maxSamples = 0;
    int maxSize = 0;

    Impl(const Scene& s, GpuScene g, gl::Program p)
        : scene(s), gpu(std::move(g)), forward(std::move(p)) {}
};

Renderer::Renderer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Renderer::~Renderer() = default;

Result<std::unique_ptr<Renderer>> Renderer::create(const Scene& scene) {
    Result<gl::Program> program = gl::linkProgram("forward shader", kVertexShader, kFragmentShader);
    if (!program)
        return program.error();
    Result<GpuScene> gpu = uploadScene(scene);
    if (!gpu)
        return gpu.error();
    auto impl = std::make_unique<Impl>(scene, std::move(gpu).value(), std::move(program).value());
    glGetIntegerv(GL_MAX_SAMPLES, &impl->maxSamples);
    GLint renderbuffer = 0, viewport[2] = {0, 0};
    glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &renderbuffer);
    glGetIntegerv(GL_MAX_VIEWPORT_DIMS, viewport);
    impl->maxSize = std::min({renderbuffer, viewport[0], viewport[1]});
    return std::unique_ptr<Renderer>(new Renderer(std::move(impl)));
}

Result<FrameStats> Renderer::renderFrame(const Camera& camera, const RenderSettings& settings) {
    Impl& r = *impl_;
    if (settings.width < 1 || settings.height < 1 || settings.width > r.maxSize ||
        settings.height > r.maxSize)
        return Error{"size " + std::to_string(settings.width) + "x" +
                     std::to_string(settings.height) + ": width and height must be 1 to " +
                     std::to_string(r.maxSize) + " on this GL"};
    if (settings.msaaSamples < 0 || settings.msaaSamples > r.maxSamples)
        return Error{"MSAA " + std::to_string(settings.msaaSamples) +
                     ": this GL supports 0 to " + std::to_string(r.maxSamples) + " samples"};
    if (Status resized = r.target.resize(settings.width, settings.height, settings.msaaSamples);
        !resized)
        return resized.error();

    const Scene& scene = r.scene;
    const float aspect = static_cast<float>(settings.width) / settings.height;
    std::optional<float> zfar = camera.zfar;
    if (!zfar) {
        // glTF's infinite projection, made finite just beyond the scene for depth precision.
        const Bounds b = scene.bounds();
        zfar = b.empty() ? 1000.0f
                         : 2.0f * (glm::length(b.center() - camera.position()) + b.extent()) +
                               camera.znear;
    }
    const glm::mat4 viewProjection =
        perspectiveProjection(camera.yfov, aspect, camera.znear, zfar) *
        glm::inverse(rigidPart(camera.world));

    glBindFramebuffer(GL_FRAMEBUFFER, r.target.framebuffer.id());
    glViewport(0, 0, settings.width, settings.height);
    if (settings.msaaSamples > 0)
        glEnable(GL_MULTISAMPLE);
    else
        glDisable(GL_MULTISAMPLE);
    const glm::vec4 background(scene.settings.background, 1.0f);
    glClearNamedFramebufferfv(r.target.framebuffer.id(), GL_COLOR, 0, glm::value_ptr(background));
    const float farDepth = 1.0f;
    glClearNamedFramebufferfv(r.target.framebuffer.id(), GL_DEPTH, 0, &farDepth);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);

    glUseProgram(r.forward.id());
    glUniformMatrix4fv(kLocationViewProjection, 1, GL_FALSE, glm::value_ptr(viewProjection));
    glUniform3fv(kLocationAmbient, 1, glm::value_ptr(scene.settings.ambient));
    glUniform1i(kLocationLightCount, r.gpu.lightCount);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, r.gpu.lights.id());

    FrameStats stats;
    for (const Instance& instance : scene.instances) {
        const glm::mat3 normalMatrix = glm::transpose(glm::inverse(glm::mat3(instance.world)));
        glUniformMatrix4fv(kLocationModel, 1, GL_FALSE, glm::value_ptr(instance.world));
        glUniformMatrix3fv(kLocationNormalMatrix, 1, GL_FALSE, glm::value_ptr(normalMatrix));
        // A mirroring transform turns counter-clockwise faces clockwise on screen.
        glFrontFace(glm::determinant(glm::mat3(instance.world)) < 0.0f ? GL_CW : GL_CCW);
        const Mesh& mesh = scene.meshes[instance.mesh];
        for (size_t p = 0; p < mesh.primitives.size(); ++p) {
            const Material& material = scene.materials[mesh.primitives[p].material];
            // Mirrors and glass show their base colour until portal views land; glass is
            // always two-sided.
            const bool lit = material.kind == MaterialKind::Lit;
            const bool doubleSided = material.doubleSided || material.kind == MaterialKind::Glass;
            if (doubleSided)
                glDisable(GL_CULL_FACE);
            else
                glEnable(GL_CULL_FACE);
            glUniform1i(kLocationShading, lit ? 1 : 0);
            glUniform4fv(kLocationBaseColor, 1, glm::value_ptr(material.baseColorFactor));
            glUniform1i(kLocationDoubleSided, doubleSided ? 1 : 0);
            const bool textured = material.baseColorTexture >= 0;
            glUniform1i(kLocationHasTexture, textured ? 1 : 0);
            if (textured) {
                const GpuTexture& texture = r.gpu.textures[material.baseColorTexture];
                glBindTextureUnit(0, texture.texture.id());
                glBindSampler(0, texture.sampler.id());
            }
            const GpuPrimitive& gpu = r.gpu.meshes[instance.mesh][p];
            glBindVertexArray(gpu.vertexArray.id());
            glDrawElements(GL_TRIANGLES, gpu.indexCount, GL_UNSIGNED_INT, nullptr);
            stats.trianglesDrawn += static_cast<size_t>(gpu.indexCount / 3);
            ++stats.drawCalls;
        }
    }
    glBindVertexArray(0);
    if (settings.msaaSamples > 0)
        glBlitNamedFramebuffer(r.target.framebuffer.id(), r.target.resolved.id(), 0, 0,
                               settings.width, settings.height, 0, 0, settings.width,
                               settings.height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    if (std::string error = gl::takeGlErrors(); !error.empty())
        return Error{"rendering failed (" + error + ")"};
    return stats;
}

void Renderer::finish() { glFinish(); }

LinearImage Renderer::readFrame() {
    const FrameTarget& target = impl_->target;
    LinearImage image{target.width, target.height,
                      std::vector<float>(static_cast<size_t>(target.width) * target.height * 4)};
    glBindFramebuffer(GL_READ_FRAMEBUFFER, target.readFramebuffer());
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    glReadPixels(0, 0, target.width, target.height, GL_RGBA, GL_FLOAT, image.rgba.data());
    // GL's row 0 is the bottom; images keep the top row first.
    const size_t row = static_cast<size_t>(target.width) * 4;
    for (int y = 0; y < target.height / 2; ++y)
        std::swap_ranges(image.rgba.begin() + y * row, image.rgba.begin() + (y + 1) * row,
                         image.rgba.begin() + (target.height - 1 - y) * row);
    return image;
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
