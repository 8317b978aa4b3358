// libFuzzer target: what loads goes on through vitrum's own work on a scene: the portals and
// cells the loader derived, then the view tree planned from each of the scene's cameras (and
// the first camera's default when it has none), as a frame would draw them.
#include "vitrum/frame_plan.h"
#include "vitrum/scene_io.h"

#include <cstddef>
#include <cstdint>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::vector<std::uint8_t> bytes(data, data + size);
    vitrum::Result<vitrum::Scene> scene =
        vitrum::loadSceneFromMemory(bytes, "fuzz.gltf", VITRUM_FUZZ_FOLDER);
    if (!scene)
        return 0;
    // A small frame and budget keep each input's planning short; the caps are what a frame
    // of any size is held to.
    vitrum::RenderSettings settings;
    settings.width = 64;
    settings.height = 48;
    std::vector<vitrum::Camera> cameras = scene->cameras;
    if (cameras.empty())
        cameras.push_back(vitrum::Camera{});
    for (const vitrum::Camera& camera : cameras)
        (void)vitrum::planFrame(*scene, camera, settings);
    return 0;
}
