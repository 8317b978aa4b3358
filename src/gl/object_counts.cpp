#include "vitrum/gl_objects.h"

#include "gl/handles.h"

#include <atomic>

namespace vitrum {
namespace {

std::array<std::atomic<std::int64_t>, kGlObjectKinds> created{};
std::array<std::atomic<std::int64_t>, kGlObjectKinds> deleted{};

} // namespace

namespace gl::detail {

void countCreated(GlObjectKind kind) {
    created[static_cast<int>(kind)].fetch_add(1, std::memory_order_relaxed);
}
void countDeleted(GlObjectKind kind) {
    deleted[static_cast<int>(kind)].fetch_add(1, std::memory_order_relaxed);
}

} // namespace gl::detail

const char* glObjectKindName(GlObjectKind kind) {
    switch (kind) {
    case GlObjectKind::Buffer: return "buffer";
    case GlObjectKind::VertexArray: return "vertex array";
    case GlObjectKind::Texture: return "texture";
    case GlObjectKind::Sampler: return "sampler";
    case GlObjectKind::Renderbuffer: return "renderbuffer";
    case GlObjectKind::Framebuffer: return "framebuffer";
    case GlObjectKind::Shader: return "shader";
    case GlObjectKind::Program: return "program";
    case GlObjectKind::Query: return "query";
    }
    return "object";
}

std::int64_t GlObjectCounts::live() const {
    std::int64_t total = 0;
    for (int k = 0; k < kGlObjectKinds; ++k)
        total += created[k] - deleted[k];
    return total;
}

std::string GlObjectCounts::describe() const {
    std::string text = std::to_string(live()) + " live";
    const char* separator = ": ";
    for (int k = 0; k < kGlObjectKinds; ++k) {
        const auto kind = static_cast<GlObjectKind>(k);
        if (const std::int64_t n = live(kind); n != 0) {
            text.append(separator).append(std::to_string(n)).append(" ");
            text.append(glObjectKindName(kind)).append(n == 1 ? "" : "s");
            separator = ", ";
        }
    }
    return text;
}

GlObjectCounts glObjectCounts() {
    GlObjectCounts counts;
    for (int k = 0; k < kGlObjectKinds; ++k) {
        counts.created[k] = created[k].load(std::memory_order_relaxed);
        counts.deleted[k] = deleted[k].load(std::memory_order_relaxed);
    }
    return counts;
}

} // namespace vitrum
