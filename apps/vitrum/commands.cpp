#include "commands.h"

#include "gl/context.h"
#include "vitrum/renderer.h"
#include "vitrum/scene_io.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string_view>
#include <system_error>
#include <vector>

namespace vitrum::app {
namespace {

int fail(const std::string& message) {
    std::fprintf(stderr, "vitrum: error: %s\n", message.c_str());
    return 1;
}

Result<Scene> openScene(const std::string& path) {
    if (path.empty())
        return makeDefaultScene();
    return loadScene(path);
}

// "WIDTHxHEIGHT", each 1 to 16384 (GL limits are checked again when rendering).
Result<std::pair<int, int>> parseSize(const std::string& text) {
    const size_t x = text.find('x');
    auto digits = [](std::string_view s) {
        return !s.empty() && s.size() <= 6 &&
               std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
    };
    if (x == std::string::npos || !digits(std::string_view(text).substr(0, x)) ||
        !digits(std::string_view(text).substr(x + 1)))
        return Error{"--size '" + text + "': expected WIDTHxHEIGHT, for example 1280x720"};
    const int width = std::stoi(text.substr(0, x)), height = std::stoi(text.substr(x + 1));
    constexpr int kMax = 16384;
    if (width < 1 || height < 1 || width > kMax || height > kMax)
        return Error{"--size '" + text + "': width and height must be 1 to " +
                     std::to_string(kMax)};
    return std::pair{width, height};
}

double median(std::vector<double> values) {
    std::sort(values.begin(), values.end());
    const size_t n = values.size();
    return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

std::string portalSummary(const Scene& scene) {
    size_t mirrors = 0, glass = 0;
    for (const Portal& portal : scene.portals)
        (portal.kind == PortalKind::Mirror ? mirrors : glass)++;
    return std::to_string(scene.portals.size()) + " portals found (" + std::to_string(mirrors) +
           " mirror, " + std::to_string(glass) + " glass)";
}

std::string vec3Text(const glm::vec3& v) {
    char text[96];
    std::snprintf(text, sizeof text, "(%.3f, %.3f, %.3f)", v.x, v.y, v.z);
    return text;
}

} // namespace

int runRender(const RenderOptions& options) {
    Result<std::pair<int, int>> size = parseSize(options.size);
    if (!size)
        return fail(size.error().message);
    Result<Scene> scene = openScene(options.scene);
    if (!scene)
        return fail(scene.error().message);
    const Camera* camera = nullptr;
    Camera framing;
    if (!options.camera.empty()) {
        camera = scene->findCamera(options.camera);
        if (!camera) {
            std::string known;
            for (const Camera& c : scene->cameras)
                known += (known.empty() ? "" : ", ") + c.name;
            return fail(scene->source + ": --camera '" + options.camera + "': no such camera" +
                        (known.empty() ? " (the scene has none)" : " (cameras: " + known + ")"));
        }
    } else if (!scene->cameras.empty()) {
        camera = &scene->cameras.front();
    } else {
        framing = framingCamera(*scene);
        camera = &framing;
    }

    Result<std::unique_ptr<gl::Context>> context = gl::createHeadlessContext();
    if (!context)
        return fail(context.error().message);
    Result<std::unique_ptr<Renderer>> renderer = Renderer::create(*scene);
    if (!renderer)
        return fail(renderer.error().message);

    const RenderSettings settings{size->first, size->second, options.msaa};
    std::vector<double> milliseconds;
    FrameStats stats;
    for (int frame = 0; frame < options.frames; ++frame) {
        const auto start = std::chrono::steady_clock::now();
        Result<FrameStats> drawn = (*renderer)->renderFrame(*camera, settings);
        if (!drawn)
            return fail(drawn.error().message);
        (*renderer)->finish();
        const auto end = std::chrono::steady_clock::now();
        milliseconds.push_back(std::chrono::duration<double, std::milli>(end - start).count());
        stats = drawn.value();
    }
    const Image8 image = toSrgb8((*renderer)->readFrame());

    const std::filesystem::path out(options.out);
    if (out.has_parent_path()) {
        std::error_code ignored;
        std::filesystem::create_directories(out.parent_path(), ignored);
    }
    if (Status written = writePng(out, image); !written)
        return fail(written.error().message);

    std::printf("rendered %s, camera '%s', %dx%d -> %s\n", scene->source.c_str(),
                camera->name.c_str(), settings.width, settings.height, options.out.c_str());
    std::printf("  %.2f ms per frame (median of %d, %s)\n", median(milliseconds), options.frames,
                (*context)->info().renderer.c_str());
    std::printf("  %zu triangles drawn in %zu draw calls; %s\n", stats.trianglesDrawn,
                stats.drawCalls, portalSummary(*scene).c_str());
    return 0;
}

int runInfo(const InfoOptions& options) {
    if (options.gl) {
        Result<std::unique_ptr<gl::Context>> context = gl::createHeadlessContext();
        if (!context)
            return fail(context.error().message);
        const gl::ContextInfo& info = (*context)->info();
        std::printf("platform:  %s\nvendor:    %s\nrenderer:  %s\nversion:   %s\nGLSL:      %s\n"
                    "max texture size %d, max renderbuffer size %d, max samples %d\n",
                    info.platform.c_str(), info.vendor.c_str(), info.renderer.c_str(),
                    info.version.c_str(), info.shadingLanguage.c_str(), info.maxTextureSize,
                    info.maxRenderbufferSize, info.maxSamples);
        return 0;
    }
    Result<Scene> scene = openScene(options.scene);
    if (!scene)
        return fail(scene.error().message);
    const Scene& s = scene.value();
    std::printf("scene %s\n", s.source.c_str());
    const Bounds b = s.bounds();
    if (!b.empty())
        std::printf("bounds %s to %s (extent %.3f m)\n", vec3Text(b.min).c_str(),
                    vec3Text(b.max).c_str(), b.extent());
    std::printf("cameras: %zu\n", s.cameras.size());
    for (const Camera& c : s.cameras)
        std::printf("  %-16s at %s looking %s, yfov %.1f deg\n", c.name.c_str(),
                    vec3Text(c.position()).c_str(), vec3Text(c.forward()).c_str(),
                    glm::degrees(c.yfov));
    std::printf("meshes: %zu, instances: %zu, triangles: %zu\n", s.meshes.size(),
                s.instances.size(), s.triangleCount());
    std::map<MaterialKind, int> kinds;
    for (const Material& m : s.materials)
        ++kinds[m.kind];
    std::printf("materials: %zu (%d unlit, %d lit, %d mirror, %d glass)\n", s.materials.size(),
                kinds[MaterialKind::Unlit], kinds[MaterialKind::Lit], kinds[MaterialKind::Mirror],
                kinds[MaterialKind::Glass]);
    std::printf("lights: %zu\n", s.lights.size());
    std::printf("%s\n", portalSummary(s).c_str());
    for (const Portal& p : s.portals)
        std::printf("  %-20s %-6s plane n=%s d=%.4f, area %.4f m2, %zu corners%s\n",
                    p.name.c_str(), toString(p.kind), vec3Text(p.plane.normal).c_str(),
                    p.plane.d, p.area, p.outline.size(),
                    p.volume ? (", volume n=" + std::to_string(p.ior).substr(0, 5)).c_str() : "");
    std::printf("cells: %zu%s\n", s.cells.size(),
                s.cells.size() == 1 && s.cells[0].name.empty() ? " (the whole scene)" : "");
    for (const Cell& c : s.cells)
        if (!c.name.empty())
            std::printf("  %-16s %s to %s\n", c.name.c_str(), vec3Text(c.bounds.min).c_str(),
                        vec3Text(c.bounds.max).c_str());
    for (const CellPortal& p : s.cellPortals)
        std::printf("  portal %-12s joins %s and %s\n", p.name.c_str(),
                    s.cells[p.cells[0]].name.c_str(), s.cells[p.cells[1]].name.c_str());
    return 0;
}

int runExportDefault(const std::string& path) {
    const Scene scene = makeDefaultScene();
    if (Status written = saveSceneGlb(scene, path); !written)
        return fail(written.error().message);
    std::printf("wrote the default scene to %s (%zu triangles, %s)\n", path.c_str(),
                scene.triangleCount(), portalSummary(scene).c_str());
    return 0;
}

} // namespace vitrum::app
