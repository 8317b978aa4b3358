#include "gl/shader.h"

#include <algorithm>
#include <string>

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

Result<Shader> compile(std::string_view name, GLenum type, std::string_view source) {
    Shader shader(type);
    const char* text = source.data();
    const auto length = static_cast<GLint>(source.size());
    glShaderSource(shader.id(), 1, &text, &length);
    glCompileShader(shader.id());
    GLint ok = GL_FALSE;
    glGetShaderiv(shader.id(), GL_COMPILE_STATUS, &ok);
    if (!ok)
        return Error{std::string(name) + (type == GL_VERTEX_SHADER ? ": vertex" : ": fragment") +
                     " shader does not compile: " + shaderLog(shader.id())};
    return shader;
}

} // namespace

Result<Program> linkProgram(std::string_view name, std::string_view vertexSource,
                            std::string_view fragmentSource) {
    Result<Shader> vertex = compile(name, GL_VERTEX_SHADER, vertexSource);
    if (!vertex)
        return vertex.error();
    Result<Shader> fragment = compile(name, GL_FRAGMENT_SHADER, fragmentSource);
    if (!fragment)
        return fragment.error();
    Program program;
    glAttachShader(program.id(), vertex->id());
    glAttachShader(program.id(), fragment->id());
    glLinkProgram(program.id());
    glDetachShader(program.id(), vertex->id());
    glDetachShader(program.id(), fragment->id());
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
