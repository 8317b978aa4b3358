// vitrum's GL object counts (vitrum/gl_objects.h): every handle is counted when made and when
// deleted, a renderer's objects are all given back when it goes, and a steady frame makes none.
#include "gl/gl_environment.h"
#include "gl/handles.h"
#include "vitrum/gl_objects.h"
#include "vitrum/renderer.h"
#include "vitrum/scene_io.h"

#include <glm/gtc/matrix_transform.hpp>

#include <filesystem>

namespace vitrum {
namespace {

std::int64_t created(GlObjectKind kind) { return glObjectCounts().created[static_cast<int>(kind)]; }
std::int64_t deleted(GlObjectKind kind) { return glObjectCounts().deleted[static_cast<int>(kind)]; }

TEST(GlObjects, AHandleCountsItsCreationAndItsDeletion) {
    const std::int64_t made = created(GlObjectKind::Buffer);
    const std::int64_t gone = deleted(GlObjectKind::Buffer);
    {
        const gl::Buffer buffer;
        EXPECT_EQ(created(GlObjectKind::Buffer), made + 1);
        EXPECT_EQ(deleted(GlObjectKind::Buffer), gone);
        // A handle that does not own its object counts nothing.
        const gl::Buffer wrapped = gl::Buffer::wrap(buffer.id());
    }
    EXPECT_EQ(created(GlObjectKind::Buffer), made + 1);
    EXPECT_EQ(deleted(GlObjectKind::Buffer), gone + 1);
    EXPECT_NO_GL_ERROR();
}

TEST(GlObjects, AReleasedObjectLeavesTheCountsWithItsNewOwner) {
    const std::int64_t live = glObjectCounts().live(GlObjectKind::Framebuffer);
    gl::Framebuffer framebuffer;
    EXPECT_EQ(glObjectCounts().live(GlObjectKind::Framebuffer), live + 1);
    GLuint id = framebuffer.release();
    EXPECT_EQ(glObjectCounts().live(GlObjectKind::Framebuffer), live);
    glDeleteFramebuffers(1, &id);
    EXPECT_NO_GL_ERROR();
}

TEST(GlObjects, DescribeNamesTheLiveKinds) {
    GlObjectCounts counts;
    counts.created[static_cast<int>(GlObjectKind::Texture)] = 3;
    counts.deleted[static_cast<int>(GlObjectKind::Texture)] = 1;
    counts.created[static_cast<int>(GlObjectKind::Program)] = 1;
    EXPECT_EQ(counts.live(), 3);
    EXPECT_EQ(counts.describe(), "3 live: 2 textures, 1 program");
    EXPECT_EQ(GlObjectCounts{}.describe(), "0 live");
}

// Frames that use every kind of object the renderer makes: portal targets from the pool,
// blurred (mipmapped) images, the cache's kept images, MSAA, world points, several passes.
std::vector<RenderSettings> demandingSettings() {
    std::vector<RenderSettings> list(3);
    for (RenderSettings& s : list) {
        s.width = 48;
        s.height = 32;
        s.portalResolution = 16;
        s.maxViews = 24;
    }
    list[0].textureUnits = 2;
    list[0].profile = true;
    list[1].cache = true;
    list[1].cutFallback = RenderSettings::CutFallback::LatestImage;
    list[1].msaaSamples = 4;
    list[2].writePoints = true;
    return list;
}

TEST(GlObjects, ARendererGivesBackEveryObjectWhenItGoesAndASteadyFrameMakesNone) {
    const std::filesystem::path scenes = std::filesystem::path(VITRUM_SOURCE_DIR) / "scenes";
    for (const char* file : {"", "layer_gallery.glb", "brushed_metal.glb"}) {
        SCOPED_TRACE(*file ? file : "default scene");
        Result<Scene> loaded = *file ? loadScene(scenes / file) : Result<Scene>(makeDefaultScene());
        ASSERT_TRUE(loaded) << loaded.error().message;
        const GlObjectCounts before = glObjectCounts();
        {
            Result<std::unique_ptr<Renderer>> renderer = Renderer::create(*loaded);
            ASSERT_TRUE(renderer) << renderer.error().message;
            const Camera camera = loaded->cameras.empty() ? Camera{} : loaded->cameras[0];
            for (const RenderSettings& settings : demandingSettings()) {
                GlObjectCounts previous;
                for (int frame = 0; frame < 3; ++frame) {
                    Result<FrameStats> stats = (*renderer)->renderFrame(camera, settings);
                    ASSERT_TRUE(stats) << stats.error().message;
                    EXPECT_GT(stats->glObjects.live(), before.live());
                    // The first frame of new settings may size targets and compile programs;
                    // the next ones reuse them.
                    if (frame == 2) {
                        EXPECT_EQ(stats->glObjects.created, previous.created)
                            << "a steady frame made GL objects: " << stats->glObjects.describe();
                    }
                    previous = stats->glObjects;
                }
            }
        }
        const GlObjectCounts after = glObjectCounts();
        for (int k = 0; k < kGlObjectKinds; ++k)
            EXPECT_EQ(after.live(static_cast<GlObjectKind>(k)),
                      before.live(static_cast<GlObjectKind>(k)))
                << glObjectKindName(static_cast<GlObjectKind>(k));
    }
    EXPECT_NO_GL_ERROR();
}

} // namespace
} // namespace vitrum
