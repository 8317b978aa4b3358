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

Result<Shader> compile(std::string_view name, GLenum type, std::string_view source,
                       std::span<const std::string_view> sourceNames) {
    Shader shader(type);
    const char* text = source.data();
    const auto length = static_cast<GLint>(source.size());
    glShaderSource(shader.id(), 1, &text, &length);
    glCompileShader(shader.id());
    GLint ok = GL_FALSE;
    glGetShaderiv(shader.id(), GL_COMPILE_STATUS, &ok);
    if (!ok)
        return Error{std::string(name) + ": " + stageName(type) + " shader does not compile: " +
                     nameSourceLines(shaderLog(shader.id()), sourceNames)};
    return shader;
}

} // namespace

Result<Program> linkProgram(std::string_view name, std::string_view vertexSource,
                            std::string_view fragmentSource) {
    return linkProgram(name, vertexSource, {}, {}, fragmentSource);
}

Result<Program> linkProgram(std::string_view name, std::string_view vertexSource,
                            std::string_view controlSource, std::string_view evaluationSource,
                            std::string_view fragmentSource,
                            std::span<const std::string_view> sourceNames) {
    const std::pair<GLenum, std::string_view> stages[] = {
        {GL_VERTEX_SHADER, vertexSource},
        {GL_TESS_CONTROL_SHADER, controlSource},
        {GL_TESS_EVALUATION_SHADER, evaluationSource},
        {GL_FRAGMENT_SHADER, fragmentSource}};
    std::vector<Shader> shaders;
    for (const auto& [stage, source] : stages) {
        if (source.empty())
            continue;
        Result<Shader> shader = compile(name, stage, source, sourceNames);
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

std::string nameSourceLines(std::string_view log, std::span<const std::string_view> names) {
    // The number of decimal digits at `at` (at most `most`, else 0) and their value.
    const auto number = [](std::string_view text, size_t at, size_t most) {
        size_t digits = 0;
        long value = 0;
        while (at + digits < text.size() && text[at + digits] >= '0' && text[at + digits] <= '9') {
            if (digits < most) // beyond `most` digits the number is refused: no overflow
                value = value * 10 + (text[at + digits] - '0');
            ++digits;
        }
        return digits > most ? std::pair<size_t, long>{0, 0} : std::pair{digits, value};
    };
    std::string out;
    size_t start = 0;
    while (start < log.size()) {
        size_t end = log.find('\n', start);
        end = end == std::string_view::npos ? log.size() : end + 1;
        const std::string_view line = log.substr(start, end - start);
        start = end;
        // "S:L" (Mesa) or "S(L" (NVIDIA): source string S, line L.
        const auto [stringDigits, unused] = number(line, 0, 6);
        if (stringDigits == 0 || stringDigits >= line.size() ||
            (line[stringDigits] != ':' && line[stringDigits] != '(')) {
            out.append(line);
            continue;
        }
        const auto [lineDigits, lineNumber] = number(line, stringDigits + 1, 9);
        const auto part = static_cast<size_t>(lineNumber / kLinesPerSource);
        if (lineDigits == 0 || part >= names.size()) {
            out.append(line);
            continue;
        }
        out.append(names[part])
            .append(1, line[stringDigits])
            .append(std::to_string(lineNumber % kLinesPerSource))
            .append(line.substr(stringDigits + 1 + lineDigits));
    }
    return out;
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
