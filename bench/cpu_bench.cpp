// CPU-side micro-benchmarks (Google Benchmark): planning a frame, the portal math, loading.
// Run: build/bench/vitrum_cpu_bench  (see BENCHMARKS.md)
#include "math/check.h"
#include "math/portal_math.h"
#include "plan/view_tree.h"
#include "vitrum/scene_io.h"
#include "vitrum/shapes.h"

#include <benchmark/benchmark.h>
#include <glm/gtc/matrix_transform.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>

namespace {

using namespace vitrum;

// A wall of `count` small mirrors (a 40-wide grid of 0.2 m quads) in front of the camera.
Scene mirrorWall(int count) {
    Scene scene;
    scene.source = "mirror wall";
    scene.materials.push_back(makeMirrorMaterial("mirror", glm::vec3(0.9f)));
    scene.meshes.push_back({"tile", {makeQuad(0.2f, 0.2f, 0)}});
    for (int i = 0; i < count; ++i) {
        const glm::vec3 at(0.25f * static_cast<float>(i % 40) - 5.0f,
                           0.25f * static_cast<float>(i / 40) - 3.0f, -6.0f);
        scene.instances.push_back({std::string("tile").append(std::to_string(i)),
                                   -1,
                                   0,
                                   glm::translate(glm::mat4(1.0f), at),
                                   0,
                                   {}});
    }
    VITRUM_CHECK_OK(finalizeScene(scene)); // made in code: within the contract
    return scene;
}

Camera cameraAt(glm::vec3 eye, glm::vec3 target) {
    Camera camera;
    camera.world = glm::inverse(glm::lookAt(eye, target, glm::vec3(0.0f, 1.0f, 0.0f)));
    camera.yfov = glm::radians(70.0f);
    camera.znear = 0.05f;
    camera.zfar = 100.0f;
    return camera;
}

void planThousandPortals(benchmark::State& state) {
    const Scene scene = mirrorWall(1000);
    const Camera camera = cameraAt({0.0f, 0.0f, 2.0f}, {0.0f, 0.0f, -6.0f});
    RenderSettings settings;
    settings.maxDepth = static_cast<int>(state.range(0));
    std::size_t views = 0;
    for (auto _ : state) {
        const ViewTree tree = planViews(scene, camera, settings);
        views = tree.views.size();
        benchmark::DoNotOptimize(tree.views.data());
    }
    state.counters["views"] = static_cast<double>(views);
}
BENCHMARK(planThousandPortals)->Arg(0)->Arg(1)->Arg(6)->Unit(benchmark::kMillisecond);

void planDefaultScene(benchmark::State& state) {
    const Scene scene = makeDefaultScene();
    const RenderSettings settings;
    for (auto _ : state)
        benchmark::DoNotOptimize(planViews(scene, scene.cameras[0], settings).views.size());
}
BENCHMARK(planDefaultScene)->Unit(benchmark::kMicrosecond);

void clipPolygonToFrustum(benchmark::State& state) {
    const std::vector<glm::vec3> square = {{-1, -1, -3}, {1, -1, -3}, {1, 1, -3}, {-1, 1, -3}};
    const std::vector<glm::vec4> planes = frustumPlanes(glm::perspective(1.0f, 1.5f, 0.1f, 10.0f));
    for (auto _ : state) {
        std::vector<glm::vec3> polygon = square;
        for (const glm::vec4& plane : planes)
            polygon = clipPolygon(polygon, plane);
        benchmark::DoNotOptimize(polygon.data());
    }
}
BENCHMARK(clipPolygonToFrustum);

void snellTransform(benchmark::State& state) {
    glm::vec3 eye(-1.0f, 1.5f, 0.3f);
    for (auto _ : state) {
        benchmark::DoNotOptimize(
            refractionTransform(eye, glm::vec3(0.0f), {0.0f, 1.0f, 0.0f}, 1.0f / 1.5f));
        eye.x += 1e-7f;
    }
}
BENCHMARK(snellTransform);

void mirrorTransform(benchmark::State& state) {
    Plane plane{glm::normalize(glm::vec3(0.3f, 1.0f, 0.2f)), -0.5f};
    for (auto _ : state) {
        benchmark::DoNotOptimize(mirrorMatrix(plane));
        plane.d += 1e-7f;
    }
}
BENCHMARK(mirrorTransform);

// Loading a glTF file with `copies` of the default room's meshes, validated and with its
// portals extracted.
void loadLargeScene(benchmark::State& state) {
    Scene scene = makeDefaultScene();
    const std::size_t instances = scene.instances.size();
    for (int copy = 1; copy < state.range(0); ++copy)
        for (std::size_t i = 0; i < instances; ++i) {
            Instance instance = scene.instances[i];
            instance.world =
                glm::translate(glm::mat4(1.0f), {10.0f * copy, 0.0f, 0.0f}) * instance.world;
            instance.name += '_';
            instance.name += std::to_string(copy);
            scene.instances.push_back(instance);
        }
    const std::filesystem::path path =
        std::filesystem::temp_directory_path() / "vitrum-bench-scene.glb";
    if (!saveSceneGlb(scene, path)) {
        state.SkipWithError("cannot write the scene");
        return;
    }
    std::size_t triangles = 0;
    for (auto _ : state) {
        Result<Scene> loaded = loadScene(path);
        if (!loaded) {
            state.SkipWithError(loaded.error().message.c_str());
            return;
        }
        triangles = loaded->triangleCount();
    }
    state.counters["triangles"] = static_cast<double>(triangles);
    state.counters["MB"] = static_cast<double>(std::filesystem::file_size(path)) / 1e6;
    std::filesystem::remove(path);
}
BENCHMARK(loadLargeScene)->Arg(1)->Arg(100)->Unit(benchmark::kMillisecond);

} // namespace

BENCHMARK_MAIN();
