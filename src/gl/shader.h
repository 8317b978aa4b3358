// Shader compilation and small GL checks. Sources and driver logs are bad input to the library:
// failures come back as errors naming the program and carrying the driver's log.
#pragma once

#include "gl/handles.h"
#include "vitrum/error.h"

#include <string_view>

namespace vitrum::gl {

Result<Program> linkProgram(std::string_view name, std::string_view vertexSource,
                            std::string_view fragmentSource);
// The same with tessellation control and evaluation stages.
Result<Program> linkProgram(std::string_view name, std::string_view vertexSource,
                            std::string_view controlSource, std::string_view evaluationSource,
                            std::string_view fragmentSource);

// Checks a framebuffer's completeness; `what` names it in the error.
Status checkFramebuffer(const Framebuffer& framebuffer, std::string_view what);

// The first pending GL error as text ("GL_INVALID_ENUM"), or empty when none; clears them all.
std::string takeGlErrors();

} // namespace vitrum::gl
