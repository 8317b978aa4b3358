// The OpenGL renderer. It draws through whatever GL 4.5 core context is current (headless EGL
// or a window); it never creates one itself.
#pragma once

#include "vitrum/error.h"
#include "vitrum/image.h"
#include "vitrum/scene.h"

#include <cstddef>
#include <memory>

namespace vitrum {

struct RenderSettings {
    int width = 1280;
    int height = 720;
    int msaaSamples = 0;  // 0: one sample a pixel, at its centre (SCENES.md's convention)
};

struct FrameStats {
    std::size_t trianglesDrawn = 0;
    std::size_t drawCalls = 0;
};

class Renderer {
public:
    // Uploads the scene's meshes, textures and lights; the scene must outlive the renderer.
    // Needs a current OpenGL 4.5 core context. Fails with a message on driver errors.
    static Result<std::unique_ptr<Renderer>> create(const Scene& scene);
    ~Renderer();

    // Draws one frame seen by `camera` into the renderer's own target, resizing it to the
    // settings; returns without waiting for the GPU. Refuses sizes or sample counts that this
    // GL cannot provide, naming the value and the limit.
    Result<FrameStats> renderFrame(const Camera& camera, const RenderSettings& settings);

    // Waits until the GPU has finished every frame submitted so far (for timing).
    void finish();

    // Waits for the last frame and reads it back, linear RGB with alpha 1, row 0 at the top.
    LinearImage readFrame();

private:
    struct Impl;
    explicit Renderer(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
};

// A camera for scenes that have none: looking at the scene's bounds along -Z from far enough
// that they fit a 45° vertical field of view.
Camera framingCamera(const Scene& scene);

} // namespace vitrum
