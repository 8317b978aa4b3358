#include "commands.h"

#include "gl/context.h"
#include "plan/view_tree.h"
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

// The portal options as RenderSettings; the message names the option and the value.
Status applyPortalOptions(const PortalOptions& options, RenderSettings& settings) {
    if (!parseRefractionMode(options.refraction, settings.refraction))
        return Error{"--refraction '" + options.refraction +
                     "': expected paper, paper-center, axis, apparent-depth, vertex or none"};
    if (options.mapping == "projective") {
        settings.mapping = {Mapping::Kind::Projective, 1};
    } else {
        const std::string prefix = "grid:";
        const std::string n =
            options.mapping.substr(std::min(prefix.size(), options.mapping.size()));
        const bool digits =
            !n.empty() && n.size() <= 3 &&
            std::all_of(n.begin(), n.end(), [](char c) { return c >= '0' && c <= '9'; });
        if (options.mapping.rfind(prefix, 0) != 0 || !digits || std::stoi(n) < 1 ||
            std::stoi(n) > 64)
            return Error{"--mapping '" + options.mapping +
                         "': expected projective or grid:N with N from 1 to 64"};
        settings.mapping = {Mapping::Kind::Grid, std::stoi(n)};
    }
    if (options.portalResolution < 1 || options.portalResolution > 16384)
        return Error{"--portal-res " + std::to_string(options.portalResolution) +
                     ": must be 1 to 16384"};
    settings.portalResolution = options.portalResolution;
    if (options.maxDepth < 0 || options.maxDepth > 64)
        return Error{"--max-depth " + std::to_string(options.maxDepth) + ": must be 0 to 64"};
    settings.maxDepth = options.maxDepth;
    if (options.maxViews < 0 || options.maxViews > 100000)
        return Error{"--max-views " + std::to_string(options.maxViews) + ": must be 0 to 100000"};
    settings.maxViews = options.maxViews;
    if (options.fresnel == "schlick")
        settings.fresnel = FresnelMode::Schlick;
    else if (options.fresnel == "exact")
        settings.fresnel = FresnelMode::Exact;
    else if (options.fresnel == "none")
        settings.fresnel = FresnelMode::None;
    else if (!options.fresnel.empty())
        return Error{"--fresnel '" + options.fresnel + "': expected schlick, exact or none"};
    return {};
}

// The frame size and portal options as typed, as RenderSettings.
Result<RenderSettings> renderSettings(const std::string& sizeText, const PortalOptions& portals) {
    Result<std::pair<int, int>> size = parseSize(sizeText);
    if (!size)
        return size.error();
    RenderSettings settings;
    settings.width = size->first;
    settings.height = size->second;
    if (Status applied = applyPortalOptions(portals, settings); !applied)
        return applied.error();
    return settings;
}

// The camera named on the command line, the scene's first, or a framing one.
Result<Camera> chooseCamera(const Scene& scene, const std::string& name) {
    if (!name.empty()) {
        if (const Camera* camera = scene.findCamera(name))
            return *camera;
        std::string known;
        for (const Camera& c : scene.cameras)
            known += (known.empty() ? "" : ", ") + c.name;
        return Error{scene.source + ": --camera '" + name + "': no such camera" +
                     (known.empty() ? " (the scene has none)" : " (cameras: " + known + ")")};
    }
    return scene.cameras.empty() ? framingCamera(scene) : scene.cameras.front();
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

} // namespace

int runRender(const RenderOptions& options) {
    Result<RenderSettings> parsed = renderSettings(options.size, options.portals);
    if (!parsed)
        return fail(parsed.error().message);
    RenderSettings settings = parsed.value();
    settings.msaaSamples = options.msaa;
    settings.keepViewImages = !options.debugViews.empty();
    Result<Scene> scene = openScene(options.scene);
    if (!scene)
        return fail(scene.error().message);
    Result<Camera> chosen = chooseCamera(*scene, options.camera);
    if (!chosen)
        return fail(chosen.error().message);
    const Camera* camera = &chosen.value();

    Result<std::unique_ptr<gl::Context>> context = gl::createHeadlessContext();
    if (!context)
        return fail(context.error().message);
    Result<std::unique_ptr<Renderer>> renderer = Renderer::create(*scene);
    if (!renderer)
        return fail(renderer.error().message);

    std::vector<double> milliseconds, planMilliseconds;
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
        planMilliseconds.push_back(stats.planMilliseconds);
    }
    const Image8 image = toSrgb8((*renderer)->readFrame());

    const std::filesystem::path out(options.out);
    if (out.has_parent_path()) {
        std::error_code ignored;
        std::filesystem::create_directories(out.parent_path(), ignored);
    }
    if (Status written = writePng(out, image); !written)
        return fail(written.error().message);
    if (!options.debugViews.empty()) {
        std::error_code ignored;
        std::filesystem::create_directories(options.debugViews, ignored);
        for (const ViewImage& view : (*renderer)->viewImages())
            if (Status written =
                    writePng(std::filesystem::path(options.debugViews) / (view.name + ".png"),
                             toSrgb8(view.image));
                !written)
                return fail(written.error().message);
    }

    std::printf("rendered %s, camera '%s', %dx%d -> %s\n", scene->source.c_str(),
                camera->name.c_str(), settings.width, settings.height, options.out.c_str());
    std::printf("  %.2f ms per frame (median of %d, %s), planning %.3f ms of it\n",
                median(milliseconds), options.frames, (*context)->info().renderer.c_str(),
                median(planMilliseconds));
    std::printf("  %zu views (%s refraction, %s mapping, portal images %d², depth <= %d)\n",
                stats.views, options.portals.refraction.c_str(), options.portals.mapping.c_str(),
                settings.portalResolution, settings.maxDepth);
    std::printf("  %zu triangles drawn in %zu draw calls; %s\n", stats.trianglesDrawn,
                stats.drawCalls, portalSummary(*scene).c_str());
    if (!options.debugViews.empty())
        std::printf("  wrote %zu view images to %s\n", (*renderer)->viewImages().size(),
                    options.debugViews.c_str());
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
    if (options.views) {
        Result<RenderSettings> settings = renderSettings(options.size, options.portals);
        if (!settings)
            return fail(settings.error().message);
        Result<Camera> camera = chooseCamera(s, options.camera);
        if (!camera)
            return fail(camera.error().message);
        const ViewTree tree = planViews(s, *camera, *settings);
        std::printf("view tree of %s from camera '%s' at %dx%d: %zu views\n%s", s.source.c_str(),
                    camera->name.c_str(), settings->width, settings->height, tree.views.size(),
                    describe(tree, s).c_str());
        return 0;
    }
    std::printf("scene %s\n", s.source.c_str());
    const Bounds b = s.bounds();
    if (!b.empty())
        std::printf("bounds %s to %s (extent %.3f m)\n", formatVec3(b.min).c_str(),
                    formatVec3(b.max).c_str(), b.extent());
    std::printf("cameras: %zu\n", s.cameras.size());
    for (const Camera& c : s.cameras)
        std::printf("  %-16s at %s looking %s, yfov %.1f deg\n", c.name.c_str(),
                    formatVec3(c.position()).c_str(), formatVec3(c.forward()).c_str(),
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
        std::printf("  %-20s %-6s plane n=%s d=%.4f, area %.4f m2, %zu corners%s\n", p.name.c_str(),
                    toString(p.kind), formatVec3(p.plane.normal).c_str(), p.plane.d, p.area,
                    p.outline.size(),
                    p.volume ? (", volume n=" + std::to_string(p.ior).substr(0, 5)).c_str() : "");
    std::printf("cells: %zu%s\n", s.cells.size(),
                s.cells.size() == 1 && s.cells[0].name.empty() ? " (the whole scene)" : "");
    for (const Cell& c : s.cells)
        if (!c.name.empty())
            std::printf("  %-16s %s to %s\n", c.name.c_str(), formatVec3(c.bounds.min).c_str(),
                        formatVec3(c.bounds.max).c_str());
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
