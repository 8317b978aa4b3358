// How many OpenGL objects vitrum has created and deleted, per kind: the library's own
// buffers, vertex arrays, textures, samplers, renderbuffers, framebuffers, shaders, programs
// and queries (every one goes through src/gl/handles.h). A host checks with it that
// unloading a scene gives back what loading it took: live counts return to where they were.
#pragma once

#include <array>
#include <cstdint>
#include <string>

namespace vitrum {

enum class GlObjectKind {
    Buffer,
    VertexArray,
    Texture,
    Sampler,
    Renderbuffer,
    Framebuffer,
    Shader,
    Program,
    Query,
};
inline constexpr int kGlObjectKinds = 9;

const char* glObjectKindName(GlObjectKind kind); // "buffer", "vertex array", ...

struct GlObjectCounts {
    std::array<std::int64_t, kGlObjectKinds> created{};
    std::array<std::int64_t, kGlObjectKinds> deleted{};

    std::int64_t live(GlObjectKind kind) const {
        return created[static_cast<int>(kind)] - deleted[static_cast<int>(kind)];
    }
    std::int64_t live() const; // of every kind together
    // "12 live: 3 buffers, 2 textures, ..." (kinds with none live left out).
    std::string describe() const;
};

// Since the program started, over every context (vitrum creates GL objects on one thread).
GlObjectCounts glObjectCounts();

} // namespace vitrum
