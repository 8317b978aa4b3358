// The GLSL files of src/render/shaders/, embedded into the library at build time
// (cmake/embed_shaders.cmake), so that programs need no files at run time.
#pragma once

#include <span>
#include <string_view>

namespace vitrum {

struct ShaderFile {
    std::string_view name; // "surface.frag"
    std::string_view text;
};

// Every shader file, in a fixed order: a program's source numbers a file's lines from its place
// in this list plus one (render/programs.cpp; gl::linkProgram), 0 being the preamble of
// defines.
std::span<const ShaderFile> shaderFiles();

} // namespace vitrum
