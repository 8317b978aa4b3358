#include "gl/shader.h"

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

namespace vitrum::gl {
namespace {

std::string shaderLog(GLuint shader) {
    GLint length = 0;
    glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &length);
    std::string log(static_cast<size_t>(std::max(length, 1)), '\0');
    GLsizei written = 0;
    glGetShaderInfoLog(shader, length, &written, log.data());
    log.resize(static_cast<size_t>(written));
    return log;
}

const char* stageName(GLenum type) {
    switch (type) {
    case GL_VERTEX_SHADER: return "vertex";
    case GL_TESS_CONTROL_SHADER: return "tessellation control";
    case GL_TESS_EVALUATION_SHADER: return "tessellation evaluation";
    default: return "fragment";
    }
}

Result<Shader> compile(std::string_view name, GLenum type, std::string_view source) {
    Shader shader(type);
    const char* text = source.data();
    const auto length = static_cast<GLint>(source.size());
    glShaderSource(shader.id(), 1, &text, &length);
    glCompileShader(shader.id());
    GLint ok = GL_FALSE;
    glGetShaderiv(shader.id(), GL_COMPILE_STATUS, &ok);
    if (!ok)
        return Error{std::string(name) + ": " + stageName(type) +
                     " shader does not compile: " + shaderLog(shader.id())};
    return shader;
}

} // namespace

Result<Program> linkProgram(std::string_view name, std::string_view vertexSource,
                            std::string_view fragmentSource) {
    return linkProgram(name, vertexSource, {}, {}, fragmentSource);
}

Result<Program> linkProgram(std::string_view name, std::string_view vertexSource,
                            std::string_view controlSource, std::string_view evaluationSource,
                            std::string_view fragmentSource) {
    const std::pair<GLenum, std::string_view> stages[] = {
        {GL_VERTEX_SHADER, vertexSource},
        {GL_TESS_CONTROL_SHADER, controlSource},
        {GL_TESS_EVALUATION_SHADER, evaluationSource},
        {GL_FRAGMENT_SHADER, fragmentSource}};
    std::vector<Shader> shaders;
    for (const auto& [stage, source] : stages) {
        if (source.empty())
            continue;
        Result<Shader> shader = compile(name, stage, source);
        if (!shader)
            return shader.error();
        shaders.push_back(std::move(shader).value());
    }
    Program program;
    for (const Shader& shader : shaders)
        glAttachShader(program.id(), shader.id());
    glLinkProgram(program.id());
    for (const Shader& shader : shaders)
        glDetachShader(program.id(), shader.id());
    GLint ok = GL_FALSE;
    glGetProgramiv(program.id(), GL_LINK_STATUS, &ok);
    if (!ok) {
        GLint length = 0;
        glGetProgramiv(program.id(), GL_INFO_LOG_LENGTH, &length);
        std::string log(static_cast<size_t>(std::max(length, 1)), '\0');
        glGetProgramInfoLog(program.id(), length, nullptr, log.data());
        return Error{std::string(name) + ": program does not link: " + log.c_str()};
    }
    return program;
}

Status checkFramebuffer(const Framebuffer& framebuffer, std::string_view what) {
    const GLenum status = glCheckNamedFramebufferStatus(framebuffer.id(), GL_FRAMEBUFFER);
    if (status == GL_FRAMEBUFFER_COMPLETE)
        return {};
    const char* reason = "incomplete";
    switch (status) {
    case GL_FRAMEBUFFER_INCOMPLETE_ATTACHMENT: reason = "an attachment is incomplete"; break;
    case GL_FRAMEBUFFER_INCOMPLETE_MISSING_ATTACHMENT: reason = "it has no attachment"; break;
    case GL_FRAMEBUFFER_UNSUPPORTED: reason = "its formats are not supported"; break;
    case GL_FRAMEBUFFER_INCOMPLETE_MULTISAMPLE: reason = "its sample counts differ"; break;
    default: break;
    }
    return Error{std::string(what) + ": framebuffer is not complete: " + reason};
}

std::string takeGlErrors() {
    std::string first;
    for (GLenum e = glGetError(); e != GL_NO_ERROR; e = glGetError()) {
        if (!first.empty())
            continue;
        switch (e) {
        case GL_INVALID_ENUM: first = "GL_INVALID_ENUM"; break;
        case GL_INVALID_VALUE: first = "GL_INVALID_VALUE"; break;
        case GL_INVALID_OPERATION: first = "GL_INVALID_OPERATION"; break;
        case GL_INVALID_FRAMEBUFFER_OPERATION: first = "GL_INVALID_FRAMEBUFFER_OPERATION"; break;
        case GL_OUT_OF_MEMORY: first = "GL_OUT_OF_MEMORY"; break;
        default: first = "GL error " + std::to_string(e); break;
        }
    }
    return first;
}

} // namespace vitrum::gl
