#include "vitrum/context.h"

#include "vitrum/log.h"

#include <epoxy/gl.h>

#include <string>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace vitrum {
namespace {

void GLAPIENTRY onDebugMessage(GLenum source, GLenum type, GLuint id, GLenum severity,
                               GLsizei length, const GLchar* message, const void*) {
    LogLevel level = LogLevel::Debug;
    // A shader that does not compile is already returned as an error with its log.
    if (source == GL_DEBUG_SOURCE_SHADER_COMPILER)
        level = LogLevel::Debug;
    else if (type == GL_DEBUG_TYPE_ERROR || severity == GL_DEBUG_SEVERITY_HIGH)
        level = LogLevel::Error;
    else if (severity == GL_DEBUG_SEVERITY_MEDIUM)
        level = LogLevel::Warning;
    log(level, "GL [" + std::to_string(id) + "] " + std::string(message, length));
}

std::string glString(GLenum name) {
    const auto* s = reinterpret_cast<const char*>(glGetString(name));
    return s ? s : "";
}

int glInteger(GLenum name) {
    GLint value = 0;
    glGetIntegerv(name, &value);
    return value;
}

} // namespace

void keepFreedMemory() {
#if defined(__GLIBC__)
    // Free memory at the heap's top is kept up to this; blocks below the mmap threshold (its
    // largest, 32 MiB) come from the heap, so they are kept too instead of unmapped.
    mallopt(M_TRIM_THRESHOLD, 256 << 20);
    mallopt(M_MMAP_THRESHOLD, 32 << 20);
#endif
}

Status Context::initialise(std::string platform, const ContextOptions& options) {
    if (epoxy_gl_version() < 45 || epoxy_is_desktop_gl() == 0)
        return Error{platform + ": OpenGL 4.5 core is required, the driver offers " +
                     glString(GL_VERSION)};
    info_.platform = std::move(platform);
    info_.vendor = glString(GL_VENDOR);
    info_.renderer = glString(GL_RENDERER);
    info_.version = glString(GL_VERSION);
    info_.shadingLanguage = glString(GL_SHADING_LANGUAGE_VERSION);
    info_.maxTextureSize = glInteger(GL_MAX_TEXTURE_SIZE);
    info_.maxRenderbufferSize = glInteger(GL_MAX_RENDERBUFFER_SIZE);
    GLint viewport[2] = {0, 0};
    glGetIntegerv(GL_MAX_VIEWPORT_DIMS, viewport);
    info_.maxViewportWidth = viewport[0];
    info_.maxViewportHeight = viewport[1];
    info_.maxSamples = glInteger(GL_MAX_SAMPLES);
    if (options.debug) {
        glEnable(GL_DEBUG_OUTPUT);
        glEnable(GL_DEBUG_OUTPUT_SYNCHRONOUS);
        glDebugMessageCallback(onDebugMessage, nullptr);
    }
    return {};
}

} // namespace vitrum
