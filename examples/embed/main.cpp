// The smallest host program: open a glTF scene (or the built-in one), render one frame
// headless with mirrors and glass, and write it as a PNG. Built against an installed vitrum:
//   cmake -S examples/embed -B build-embed -DCMAKE_PREFIX_PATH=<prefix>
//   cmake --build build-embed
//   build-embed/vitrum_embed [scene.glb] out.png
#include <vitrum/context.h>
#include <vitrum/renderer.h>
#include <vitrum/scene_io.h>

#include <cstdio>

int main(int argc, char** argv) {
    if (argc < 2 || argc > 3) {
        std::fprintf(stderr, "usage: %s [scene.gltf|scene.glb] out.png\n", argv[0]);
        return 2;
    }
    const char* output = argv[argc - 1];
    auto fail = [](const vitrum::Error& error) {
        std::fprintf(stderr, "vitrum_embed: error: %s\n", error.message.c_str());
        return 1;
    };

    // The scene, and its first camera (or one that frames it).
    vitrum::Result<vitrum::Scene> scene =
        argc == 3 ? vitrum::loadScene(argv[1]) : vitrum::Result(vitrum::makeDefaultScene());
    if (!scene)
        return fail(scene.error());
    const vitrum::Camera camera =
        scene->cameras.empty() ? vitrum::framingCamera(*scene) : scene->cameras.front();

    // A GL context without a window, then the renderer, which draws into it.
    vitrum::Result<std::unique_ptr<vitrum::Context>> context = vitrum::createHeadlessContext();
    if (!context)
        return fail(context.error());
    vitrum::Result<std::unique_ptr<vitrum::Renderer>> renderer = vitrum::Renderer::create(*scene);
    if (!renderer)
        return fail(renderer.error());

    vitrum::RenderSettings settings; // 1280x720, adaptive portal images, depth 6
    vitrum::Result<vitrum::FrameStats> stats = (*renderer)->renderFrame(camera, settings);
    if (!stats)
        return fail(stats.error());
    const vitrum::LinearImage frame = (*renderer)->readFrame();
    if (vitrum::Status written = vitrum::writePng(output, vitrum::toSrgb8(frame)); !written)
        return fail(written.error());
    std::printf("%s: %zu views, %dx%d -> %s\n", scene->source.c_str(), stats->views, frame.width,
                frame.height, output);
    return 0;
}
