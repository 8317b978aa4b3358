// Move-only owners of OpenGL objects, created with direct state access (glCreate*) in the
// constructor and deleted in the destructor unless released or moved out. `wrap()` makes a
// non-owning handle to an object someone else deletes. A GL context must be current for every
// constructor and destructor of an owning handle. Each creation and deletion is counted
// (vitrum/gl_objects.h).
#pragma once

#include "vitrum/gl_objects.h"

#include <epoxy/gl.h>

#include <type_traits>
#include <utility>

namespace vitrum::gl {

namespace detail {
void countCreated(GlObjectKind kind);
void countDeleted(GlObjectKind kind);
} // namespace detail

struct NoCreateT {
    explicit constexpr NoCreateT() = default;
};
inline constexpr NoCreateT NoCreate{};

template <class Traits> class Object {
public:
    // Creates the object; arguments are those of Traits::create (a target or a shader type).
    template <class... Args>
    requires(!(std::is_same_v<std::decay_t<Args>, Object> || ...)) explicit Object(Args... args)
        : id_(Traits::create(args...)) {
        if (id_ != 0)
            detail::countCreated(Traits::kind);
    }
    // An empty handle, to be moved into later.
    explicit Object(NoCreateT) noexcept {}

    static Object wrap(GLuint id) noexcept {
        Object object(NoCreate);
        object.id_ = id;
        object.owned_ = false;
        return object;
    }

    Object(const Object&) = delete;
    Object& operator=(const Object&) = delete;
    Object(Object&& other) noexcept
        : id_(std::exchange(other.id_, 0)), owned_(std::exchange(other.owned_, true)) {}
    Object& operator=(Object&& other) noexcept {
        std::swap(id_, other.id_);
        std::swap(owned_, other.owned_);
        return *this;
    }
    ~Object() {
        if (id_ != 0 && owned_) {
            Traits::destroy(id_);
            detail::countDeleted(Traits::kind);
        }
    }

    GLuint id() const noexcept { return id_; }
    // Gives up ownership: the caller deletes the object, which vitrum's counts no longer hold.
    GLuint release() noexcept {
        if (id_ != 0 && owned_)
            detail::countDeleted(Traits::kind);
        return std::exchange(id_, 0);
    }

private:
    GLuint id_ = 0;
    bool owned_ = true;
};

struct BufferTraits {
    static constexpr GlObjectKind kind = GlObjectKind::Buffer;
    static GLuint create() {
        GLuint id = 0;
        glCreateBuffers(1, &id);
        return id;
    }
    static void destroy(GLuint id) { glDeleteBuffers(1, &id); }
};
struct VertexArrayTraits {
    static constexpr GlObjectKind kind = GlObjectKind::VertexArray;
    static GLuint create() {
        GLuint id = 0;
        glCreateVertexArrays(1, &id);
        return id;
    }
    static void destroy(GLuint id) { glDeleteVertexArrays(1, &id); }
};
struct TextureTraits {
    static constexpr GlObjectKind kind = GlObjectKind::Texture;
    static GLuint create(GLenum target) {
        GLuint id = 0;
        glCreateTextures(target, 1, &id);
        return id;
    }
    static void destroy(GLuint id) { glDeleteTextures(1, &id); }
};
struct SamplerTraits {
    static constexpr GlObjectKind kind = GlObjectKind::Sampler;
    static GLuint create() {
        GLuint id = 0;
        glCreateSamplers(1, &id);
        return id;
    }
    static void destroy(GLuint id) { glDeleteSamplers(1, &id); }
};
struct RenderbufferTraits {
    static constexpr GlObjectKind kind = GlObjectKind::Renderbuffer;
    static GLuint create() {
        GLuint id = 0;
        glCreateRenderbuffers(1, &id);
        return id;
    }
    static void destroy(GLuint id) { glDeleteRenderbuffers(1, &id); }
};
struct FramebufferTraits {
    static constexpr GlObjectKind kind = GlObjectKind::Framebuffer;
    static GLuint create() {
        GLuint id = 0;
        glCreateFramebuffers(1, &id);
        return id;
    }
    static void destroy(GLuint id) { glDeleteFramebuffers(1, &id); }
};
struct ShaderTraits {
    static constexpr GlObjectKind kind = GlObjectKind::Shader;
    static GLuint create(GLenum type) { return glCreateShader(type); }
    static void destroy(GLuint id) { glDeleteShader(id); }
};
struct ProgramTraits {
    static constexpr GlObjectKind kind = GlObjectKind::Program;
    static GLuint create() { return glCreateProgram(); }
    static void destroy(GLuint id) { glDeleteProgram(id); }
};
struct QueryTraits {
    static constexpr GlObjectKind kind = GlObjectKind::Query;
    static GLuint create(GLenum target) {
        GLuint id = 0;
        glCreateQueries(target, 1, &id);
        return id;
    }
    static void destroy(GLuint id) { glDeleteQueries(1, &id); }
};

using Buffer = Object<BufferTraits>;
using VertexArray = Object<VertexArrayTraits>;
using Texture = Object<TextureTraits>;
using Sampler = Object<SamplerTraits>;
using Renderbuffer = Object<RenderbufferTraits>;
using Framebuffer = Object<FramebufferTraits>;
using Shader = Object<ShaderTraits>;
using Program = Object<ProgramTraits>;
using Query = Object<QueryTraits>;

} // namespace vitrum::gl
