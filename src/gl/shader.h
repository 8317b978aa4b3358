// Shader compilation and small GL checks. Sources and driver logs are bad input to the library:
// failures come back as errors naming the program and carrying the driver's log.
#pragma once

#include "gl/handles.h"
#include "vitrum/error.h"

#include <span>
#include <string>
#include <string_view>

namespace vitrum::gl {

Result<Program> linkProgram(std::string_view name, std::string_view vertexSource,
                            std::string_view fragmentSource);
// The same with tessellation control and evaluation stages (empty: none). A source made of
// several parts numbers its lines by part, kLinesPerSource each (part k starts with
// "#line k * kLinesPerSource + 1"), and names them in `sourceNames` ([0] what precedes the
// first #line): a driver's error then says "surface.frag:12(5)", not "0:30012(5)". Lines, not
// #line's source-string number, because Mesa reports every error in string 0.
inline constexpr int kLinesPerSource = 10000;
Result<Program> linkProgram(std::string_view name, std::string_view vertexSource,
                            std::string_view controlSource, std::string_view evaluationSource,
                            std::string_view fragmentSource,
                            std::span<const std::string_view> sourceNames = {});

// A driver's info log with the line numbers that start its messages named by their source
// part (see linkProgram): Mesa's "0:30012(5): error" and NVIDIA's "0(30012) : error" become
// "surface.frag:12(5): error" and "surface.frag(12) : error". Parts without a name are left
// as they are.
std::string nameSourceLines(std::string_view log, std::span<const std::string_view> names);

// Checks a framebuffer's completeness; `what` names it in the error.
Status checkFramebuffer(const Framebuffer& framebuffer, std::string_view what);

// The first pending GL error as text ("GL_INVALID_ENUM"), or empty when none; clears them all.
std::string takeGlErrors();

} // namespace vitrum::gl
