#include "gl/gl_environment.h"
#include "gl/handles.h"

#include <type_traits>

namespace vitrum::gl {
namespace {

static_assert(!std::is_copy_constructible_v<Buffer>);
static_assert(!std::is_copy_assignable_v<Texture>);
static_assert(std::is_nothrow_move_constructible_v<Framebuffer>);
static_assert(std::is_nothrow_move_assignable_v<Program>);

TEST(GlHandles, CreateNamesAnObjectAndDestroyDeletesIt) {
    GLuint id = 0;
    {
        Buffer buffer;
        id = buffer.id();
        EXPECT_NE(id, 0u);
        EXPECT_TRUE(glIsBuffer(id));
    }
    EXPECT_FALSE(glIsBuffer(id));
    EXPECT_NO_GL_ERROR();
}

TEST(GlHandles, MoveTransfersOwnership) {
    Texture a(GL_TEXTURE_2D);
    const GLuint id = a.id();
    Texture b(std::move(a));
    EXPECT_EQ(b.id(), id);
    EXPECT_EQ(a.id(), 0u); // NOLINT(bugprone-use-after-move): checking the moved-from state
    Texture c(NoCreate);
    c = std::move(b);
    EXPECT_EQ(c.id(), id);
    EXPECT_TRUE(glIsTexture(id));
    EXPECT_NO_GL_ERROR();
}

TEST(GlHandles, ReleaseAndWrapDoNotDelete) {
    GLuint id = 0;
    {
        Framebuffer framebuffer;
        id = framebuffer.release();
    }
    EXPECT_TRUE(glIsFramebuffer(id));
    { const Framebuffer wrapped = Framebuffer::wrap(id); }
    EXPECT_TRUE(glIsFramebuffer(id));
    glDeleteFramebuffers(1, &id);
    EXPECT_NO_GL_ERROR();
}

TEST(GlContext, IsOpenGl45CoreWithItsStringsRead) {
    const ContextInfo& info = test::glContext().info();
    EXPECT_FALSE(info.renderer.empty());
    EXPECT_GE(epoxy_gl_version(), 45);
    GLint profile = 0;
    glGetIntegerv(GL_CONTEXT_PROFILE_MASK, &profile);
    EXPECT_TRUE(profile & GL_CONTEXT_CORE_PROFILE_BIT);
    EXPECT_GE(info.maxTextureSize, 4096);
}

TEST(GlShaders, CompileErrorNamesTheProgramAndCarriesTheLog) {
    Result<Program> program =
        linkProgram("broken", "#version 450 core\nvoid main() { gl_Position = vec4(0); }",
                    "#version 450 core\nvoid main() { undefined_thing(); }");
    ASSERT_FALSE(program);
    EXPECT_NE(program.error().message.find("broken: fragment shader does not compile"),
              std::string::npos)
        << program.error().message;
    EXPECT_NO_GL_ERROR();
}

TEST(GlFramebuffer, IncompleteFramebufferIsReported) {
    Framebuffer empty;
    Status status = checkFramebuffer(empty, "empty");
    ASSERT_FALSE(status);
    EXPECT_EQ(status.error().message, "empty: framebuffer is not complete: it has no attachment");
    EXPECT_NO_GL_ERROR();
}

} // namespace
} // namespace vitrum::gl
