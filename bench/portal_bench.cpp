// How the portal views cost: ms per frame for the default room with 0, 1, 6 and 12 portals in
// view, and for two facing mirrors against the recursion depth; planning timed apart from
// rendering. Prints Markdown tables (BENCHMARKS.md keeps them with the command and machine).
//
// Usage: vitrum_portal_bench [--frames N] [--size WxH]
#include "gl/context.h"
#include "plan/view_tree.h"
#include "scene/shapes.h"
#include "vitrum/renderer.h"
#include "vitrum/scene_io.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace {

using namespace vitrum;
using Clock = std::chrono::steady_clock;

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

struct Timing {
    double frameMs = 0.0; // plan + draw + glFinish, median
    double planMs = 0.0;  // planning alone, median
    std::size_t views = 0;
};

Timing timeFrames(const Scene& scene, const Camera& camera, const RenderSettings& settings,
                  int frames) {
    Result<std::unique_ptr<Renderer>> renderer = Renderer::create(scene);
    if (!renderer) {
        std::fprintf(stderr, "vitrum_portal_bench: %s\n", renderer.error().message.c_str());
        std::exit(1);
    }
    std::vector<double> frameMs, planMs;
    Timing timing;
    for (int i = 0; i < frames + 2; ++i) { // two warm-up frames
        const auto start = Clock::now();
        Result<FrameStats> stats = (*renderer)->renderFrame(camera, settings);
        (*renderer)->finish();
        const double ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
        if (!stats) {
            std::fprintf(stderr, "vitrum_portal_bench: %s\n", stats.error().message.c_str());
            std::exit(1);
        }
        if (i >= 2) {
            frameMs.push_back(ms);
            planMs.push_back(stats->planMilliseconds);
        }
        timing.views = stats->views;
    }
    timing.frameMs = median(frameMs);
    timing.planMs = median(planMs);
    return timing;
}

// The default room with `panes` thin glass panes (0.5 m × 0.7 m, one portal each) in a row
// across the overview camera's view, between it and the cube.
Scene roomWithPanes(int panes) {
    Scene scene = makeDefaultScene();
    // Without the cube and the mirror, so that the panes are the only portals.
    scene.instances.erase(std::remove_if(scene.instances.begin(), scene.instances.end(),
                                         [](const Instance& i) {
                                             return i.name == "glass_cube" ||
                                                    i.name == "wall_mirror";
                                         }),
                          scene.instances.end());
    scene.materials.push_back(makeGlassMaterial("pane", {0.95f, 1.0f, 0.97f}, 1.5f, 0.0f));
    const int material = static_cast<int>(scene.materials.size()) - 1;
    scene.meshes.push_back({"pane", {makeQuad(0.5f, 0.7f, material)}});
    const int mesh = static_cast<int>(scene.meshes.size()) - 1;
    const Camera& camera = *scene.findCamera("overview");
    for (int i = 0; i < panes; ++i) {
        // Two rows of six, 2 m in front of the camera, facing it.
        const float column = static_cast<float>(i % 6) - 2.5f, row = i < 6 ? 0.35f : -0.45f;
        const glm::mat4 world = glm::translate(camera.world, {0.6f * column, row, -2.2f});
        scene.instances.push_back({"pane" + std::to_string(i), -1, mesh, world, 0, {}});
    }
    (void)finalizeScene(scene);
    return scene;
}

Scene facingMirrors() {
    Scene scene;
    scene.source = "facing mirrors";
    scene.materials.push_back(makeMirrorMaterial("mirror", glm::vec3(0.95f)));
    Material wall;
    wall.kind = MaterialKind::Lit;
    wall.baseColorFactor = glm::vec4(0.6f, 0.5f, 0.4f, 1.0f);
    scene.materials.push_back(wall);
    scene.meshes.push_back({"mirror", {makeQuad(3.0f, 2.0f, 0)}});
    scene.meshes.push_back({"room", {makeBox({3.2f, 2.4f, 4.0f}, 1, true)}});
    scene.meshes.push_back({"ball", {makeSphere(0.3f, 32, 16, 1)}});
    const glm::vec3 up(0.0f, 1.0f, 0.0f);
    scene.instances.push_back(
        {"a", -1, 0, glm::translate(glm::mat4(1.0f), {0.0f, 0.0f, -1.9f}), 0, {}});
    scene.instances.push_back(
        {"b",
         -1,
         0,
         glm::rotate(glm::translate(glm::mat4(1.0f), {0.0f, 0.0f, 1.9f}), glm::radians(180.0f), up),
         0,
         {}});
    scene.instances.push_back({"room", -1, 1, glm::mat4(1.0f), 0, {}});
    scene.instances.push_back(
        {"ball", -1, 2, glm::translate(glm::mat4(1.0f), {0.4f, -0.3f, 0.0f}), 0, {}});
    Light light;
    light.type = LightType::Point;
    light.position = glm::vec3(0.0f, 1.0f, 0.0f);
    light.intensity = 2.0f;
    scene.lights.push_back(light);
    (void)finalizeScene(scene);
    return scene;
}

} // namespace

int main(int argc, char** argv) {
    int frames = 15, width = 1280, height = 720;
    for (int i = 1; i < argc; ++i) {
        if (!std::strcmp(argv[i], "--frames") && i + 1 < argc)
            frames = std::max(1, std::atoi(argv[++i]));
        else if (!std::strcmp(argv[i], "--size") && i + 1 < argc &&
                 std::sscanf(argv[++i], "%dx%d", &width, &height) == 2)
            continue;
        else {
            std::fprintf(stderr, "usage: vitrum_portal_bench [--frames N] [--size WxH]\n");
            return 2;
        }
    }
    Result<std::unique_ptr<gl::Context>> context = gl::createHeadlessContext({false});
    if (!context) {
        std::fprintf(stderr, "vitrum_portal_bench: %s\n", context.error().message.c_str());
        return 1;
    }
    std::printf("%s, %s; %dx%d, median of %d frames after 2 warm-up frames\n\n",
                (*context)->info().renderer.c_str(), (*context)->info().version.c_str(), width,
                height, frames);

    RenderSettings settings;
    settings.width = width;
    settings.height = height;
    settings.portalResolution = 256;
    settings.maxDepth = 1;
    settings.fresnel = FresnelMode::None; // one refraction view a pane
    std::printf(
        "| glass panes in view | views | ms per frame | planning ms |\n|---|---|---|---|\n");
    for (int panes : {0, 1, 6, 12}) {
        const Scene scene = roomWithPanes(panes);
        const Timing t = timeFrames(scene, *scene.findCamera("overview"), settings, frames);
        std::printf("| %d | %zu | %.2f | %.3f |\n", panes, t.views, t.frameMs, t.planMs);
    }

    const Scene mirrors = facingMirrors();
    Camera camera;
    camera.world = glm::inverse(glm::lookAt(
        glm::vec3(0.3f, 0.2f, 0.8f), glm::vec3(0.0f, 0.0f, -1.9f), glm::vec3(0.0f, 1.0f, 0.0f)));
    camera.yfov = glm::radians(60.0f);
    camera.znear = 0.05f;
    camera.zfar = 50.0f;
    settings.fresnel.reset();
    std::printf("\n| facing mirrors, depth | views | ms per frame | planning ms |\n"
                "|---|---|---|---|\n");
    for (int depth = 0; depth <= 8; ++depth) {
        settings.maxDepth = depth;
        const Timing t = timeFrames(mirrors, camera, settings, frames);
        std::printf("| %d | %zu | %.2f | %.3f |\n", depth, t.views, t.frameMs, t.planMs);
    }

    settings = RenderSettings{};
    settings.width = width;
    settings.height = height;
    const Scene room = makeDefaultScene();
    std::printf("\n| default scene, default settings | views | ms per frame | planning ms |\n"
                "|---|---|---|---|\n");
    for (const Camera& c : room.cameras) {
        const Timing t = timeFrames(room, c, settings, std::max(3, frames / 5));
        std::printf("| camera %s | %zu | %.2f | %.3f |\n", c.name.c_str(), t.views, t.frameMs,
                    t.planMs);
    }
    return 0;
}
