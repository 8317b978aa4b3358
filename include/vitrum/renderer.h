// The OpenGL renderer. It draws through whatever GL 4.5 core context is current (headless EGL
// or a window); it never creates one itself.
#pragma once

#include "vitrum/error.h"
#include "vitrum/gl_objects.h"
#include "vitrum/image.h"
#include "vitrum/scene.h"
#include "vitrum/settings.h"

#include <cstddef>
#include <cstdint>
#include <memory>

namespace vitrum {

struct FrameStats {
    std::size_t trianglesDrawn = 0; // over every view
    std::size_t drawCalls = 0;
    std::size_t views = 0;         // the root and every portal view
    std::int64_t portalPixels = 0; // of every portal view's image together
    double planMilliseconds = 0.0; // CPU time spent planning the view tree
    // GL programs compiled and linked for this frame (the first frame that needs a pass of a
    // material's layer expression, a view geometry or an output builds it; later ones reuse
    // it), and the CPU time that took.
    std::size_t programsCompiled = 0;
    double compileMilliseconds = 0.0;
    // The image cache (RenderSettings::cache, cutFallback), this frame: views not drawn because
    // a kept image stood for them, views drawn fresh and kept, kept images evicted, cut paths
    // that showed a latest image; and what it holds after the frame.
    std::size_t cacheHits = 0, cacheMisses = 0, cacheEvictions = 0, cacheFallbacks = 0;
    std::size_t cacheImages = 0;
    double cacheMiB = 0.0;
    // vitrum's GL objects after the frame (glObjectCounts()): a steady frame creates none.
    GlObjectCounts glObjects;
};

// One view's image, kept when asked for (RenderSettings::keepViewImages).
struct ViewImage {
    std::string name; // "view-3-refraction-glass_cube#2-d1": letters, digits, #, _ and -
    LinearImage image;
};

// Where the time of one view went, in milliseconds from the start of renderFrame (CPU clock;
// GPU timestamps are moved onto it by one reading of both clocks at the frame's start).
struct ViewProfile {
    int view = 0; // index in the frame's view tree; 0 is the root
    int parent = -1;
    std::string label; // "root", or the view's kind, portal and depth
    int width = 0, height = 0;
    double cpuBegin = 0.0, cpuEnd = 0.0; // submitting the view's commands
    // On the GPU: clearing the view's target, drawing its portals with their children's
    // images (the composition), then the rest of its geometry.
    double gpuBegin = 0.0, gpuCleared = 0.0, gpuPortalsEnd = 0.0, gpuEnd = 0.0;
};

struct FrameProfile {
    double planMilliseconds = 0.0;
    double submitEnd = 0.0;         // when renderFrame returned (CPU)
    std::vector<ViewProfile> views; // in drawing order: children before their parents
};

// With RenderSettings::writePoints: each pixel's world point (NaN where it shows no surface)
// and the mask of pixels whose colour came through a mirror or glass (255, else 0).
struct FramePoints {
    PointImage points;
    Image8 mask;
};

class Renderer {
public:
    // Uploads the scene's meshes, textures and lights; the scene must outlive the renderer.
    // Needs a current OpenGL 4.5 core context. Fails with a message on driver errors.
    static Result<std::unique_ptr<Renderer>> create(const Scene& scene);
    ~Renderer();

    // Plans and draws one frame seen by `camera`: every portal view first, into pooled
    // targets, then the frame itself, into the renderer's own target resized to the settings.
    // Returns without waiting for the GPU. Refuses settings out of range or beyond this GL
    // (sizes, sample counts, portal resolutions), naming the value and the limit.
    Result<FrameStats> renderFrame(const Camera& camera, const RenderSettings& settings);

    // The portal views of the last frame, when it was rendered with keepViewImages.
    const std::vector<ViewImage>& viewImages() const;

    // Waits until the GPU has finished every frame submitted so far (for timing).
    void finish();

    // The timings of the last frame rendered with RenderSettings::profile; waits for the GPU.
    FrameProfile lastProfile();

    // For the benchmarks' cost model: draws only view `index` of the tree the frame would
    // plan, at its resolution, as if it were the whole frame: its geometry and its portals,
    // with none of its children's images. Returns without waiting for the GPU.
    Status drawViewAlone(const Camera& camera, const RenderSettings& settings, int index);

    // The last frame's points and portal mask, when it was rendered with writePoints.
    Result<FramePoints> readPoints();

    // Waits for the last frame and reads it back, linear RGB with alpha 1, row 0 at the top.
    LinearImage readFrame();

    // For a host that draws the frame itself: the last frame as a texture of the current
    // context (GL_TEXTURE_2D, GL_RGBA16F, linear RGB, the settings' size, row 0 at the bottom,
    // as GL has it); 0 before the first frame. The renderer owns it; a renderFrame at another
    // size (or sample count, or with points) replaces it.
    unsigned frameTexture() const;

    // Draws the last frame into the host's framebuffer `framebuffer` (0: the window's default
    // one) over its rectangle at (x, y), width × height pixels (scaled with linear filtering),
    // encoded to sRGB as readFrame's pixels would be by toSrgb8, whatever that framebuffer's
    // format. Leaves that framebuffer bound as the draw framebuffer, the viewport set to the
    // rectangle, its own program current, texture unit 7 bound to the frame, no vertex array
    // bound, and depth test, blending, face culling, scissor test, clip distances 0 and 1 and
    // GL_FRAMEBUFFER_SRGB off. Fails, drawing nothing, before the first frame, for an empty
    // rectangle, or a framebuffer that is not one or is not complete (0 in a context without
    // a window). renderFrame sets the state it draws with itself, whatever the host left.
    Status drawFrameInto(unsigned framebuffer, int x, int y, int width, int height);

private:
    struct Impl;
    explicit Renderer(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
};

} // namespace vitrum
