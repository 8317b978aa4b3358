#include "commands.h"

#include "vitrum/context.h"
#include "vitrum/frame_plan.h"
#include "vitrum/limits.h"
#include "vitrum/metrics.h"
#include "vitrum/pfm.h"
#include "vitrum/renderer.h"
#include "vitrum/scene_io.h"
#include "vitrum/tracer.h"

#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <string_view>
#include <system_error>
#include <tuple>
#include <vector>

#include <unistd.h>

namespace vitrum::app {

std::string commandLineError(const std::string& message) {
    std::string line;
    for (const char c : message)
        if (c == '\n') {
            if (!line.empty() && line.back() != ' ')
                line += "; ";
        } else {
            line += c;
        }
    while (!line.empty() && (line.back() == ' ' || line.back() == ';'))
        line.pop_back();
    return line + " (vitrum --help lists the commands, vitrum COMMAND --help their options)";
}

int fail(const std::string& message) {
    std::fprintf(stderr, "vitrum: error: %s\n", message.c_str());
    return 1;
}

namespace {
LoadLimits loadLimits;
} // namespace

Status setLoadLimits(double imageMiB, double geometryMiB) {
    constexpr double kMiB = 1024.0 * 1024.0, kMaxMiB = 1024.0 * 1024.0;
    for (const auto& [option, value] :
         {std::pair{"--max-image-mib", imageMiB}, std::pair{"--max-geometry-mib", geometryMiB}})
        if (!(value >= 1.0 && value <= kMaxMiB))
            return Error{std::string(option) + " " + formatNumber(value) +
                         ": must be 1 to 1048576 (MiB)"};
    loadLimits.imageBytes = static_cast<std::uint64_t>(imageMiB * kMiB);
    loadLimits.geometryBytes = static_cast<std::uint64_t>(geometryMiB * kMiB);
    return {};
}

Result<Scene> openScene(const std::string& path) {
    if (path.empty())
        return makeDefaultScene();
    return loadScene(path, loadLimits);
}

// "WIDTHxHEIGHT" as two numbers; their range is the library's to check (findProblem).
Result<std::pair<int, int>> parseSize(const std::string& text) {
    const size_t x = text.find('x');
    auto digits = [](std::string_view s) {
        return !s.empty() && s.size() <= 6 &&
               std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
    };
    if (x == std::string::npos || !digits(std::string_view(text).substr(0, x)) ||
        !digits(std::string_view(text).substr(x + 1)))
        return Error{"--size '" + text + "': expected WIDTHxHEIGHT, for example 1280x720"};
    return std::pair{std::stoi(text.substr(0, x)), std::stoi(text.substr(x + 1))};
}

Result<std::pair<int, int>> frameSize(const std::string& text) {
    Result<std::pair<int, int>> size = parseSize(text);
    if (!size)
        return size;
    RenderSettings settings;
    settings.width = size->first;
    settings.height = size->second;
    if (const std::optional<SettingProblem> problem = findProblem(settings))
        return Error{optionProblem(*problem, text)};
    return size;
}

std::string optionProblem(const SettingProblem& problem, const std::string& typed) {
    // The options that set each member the library checks, and what the command line adds.
    struct Option {
        const char* setting;
        const char* option;
        const char* hint;
    };
    static constexpr Option options[] = {
        {"size", "--size", ""},
        {"msaaSamples", "--msaa", ""},
        {"samplesPerPixel", "--spp", ""},
        {"threads", "--threads", ""},
        {"portalResolution", "--portal-res", ""},
        {"portalTexelsPerPixel", "--texels-per-pixel", ""},
        {"maxPortalPixels", "--max-portal-pixels", ""},
        {"vertexMinWorth", "--vertex-min-worth", ""},
        {"exactReflectionMinWorth", "--exact-reflection-min-worth", ""},
        {"cacheMaxErrorPixels", "--cache-error", ""},
        {"cacheMemoryMiB", "--cache-mib", ""},
        {"fadeSeconds", "--fade", ""},
        {"portalRange", "--range", " (0: no range)"},
        {"maxDepth", "--max-depth", ""},
        {"maxViews", "--max-views", ""},
        {"textureUnits", "--texture-units", ""},
        {"mapping", "--mapping", ""},
        {"searchRadius", "--search", ""},
    };
    for (const Option& o : options)
        if (problem.setting == o.setting)
            return std::string(o.option) + " " +
                   (typed.empty() ? problem.value : "'" + typed + "'") + ": " + problem.reason +
                   o.hint;
    return describe(problem);
}

namespace {

// "--fresnel": schlick, exact or none; empty leaves `mode` alone (the scene's).
Status parseFresnel(const std::string& text, std::optional<FresnelMode>& mode) {
    if (text == "schlick")
        mode = FresnelMode::Schlick;
    else if (text == "exact")
        mode = FresnelMode::Exact;
    else if (text == "none")
        mode = FresnelMode::None;
    else if (!text.empty())
        return Error{"--fresnel '" + text + "': expected schlick, exact or none"};
    return {};
}

// A number typed as a double, as a setting's float: beyond float's range infinite (the
// library then refuses it by name), not undefined behaviour.
float toFloat(double value) {
    constexpr double kLargest = std::numeric_limits<float>::max();
    if (value > kLargest)
        return std::numeric_limits<float>::infinity();
    if (value < -kLargest)
        return -std::numeric_limits<float>::infinity();
    return static_cast<float>(value);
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
        if (options.mapping.rfind(prefix, 0) != 0 || !digits)
            return Error{"--mapping '" + options.mapping + "': expected projective or grid:N"};
        settings.mapping = {Mapping::Kind::Grid, std::stoi(n)};
    }
    if (options.portalResolution == "adaptive") {
        settings.portalResolution.reset();
    } else {
        const std::string& n = options.portalResolution;
        const bool digits =
            !n.empty() && n.size() <= 5 &&
            std::all_of(n.begin(), n.end(), [](char c) { return c >= '0' && c <= '9'; });
        if (!digits)
            return Error{"--portal-res '" + n + "': expected adaptive or a number N (N x N)"};
        settings.portalResolution = std::stoi(n);
    }
    settings.portalTexelsPerPixel = toFloat(options.texelsPerPixel);
    settings.vertexMinWorth = toFloat(options.vertexMinWorth);
    settings.exactReflectionMinWorth = toFloat(options.exactReflectionMinWorth);
    settings.maxPortalPixels = options.maxPortalPixels;
    settings.cache = options.cache;
    settings.cacheMaxErrorPixels = toFloat(options.cacheErrorPixels);
    settings.cacheMemoryMiB = options.cacheMiB;
    if (options.cutFallback == "black")
        settings.cutFallback = RenderSettings::CutFallback::Black;
    else if (options.cutFallback == "latest")
        settings.cutFallback = RenderSettings::CutFallback::LatestImage;
    else if (options.cutFallback == "nearest")
        settings.cutFallback = RenderSettings::CutFallback::Nearest;
    else
        return Error{"--cut-fallback '" + options.cutFallback +
                     "': expected black, nearest or latest"};
    if (options.range != 0.0) // 0: no range
        settings.portalRange = toFloat(options.range);
    settings.fadeSeconds = toFloat(options.fadeSeconds);
    if (options.rangeFallback == "latest")
        settings.rangeFallback = RenderSettings::RangeFallback::LatestImage;
    else if (options.rangeFallback == "transparent")
        settings.rangeFallback = RenderSettings::RangeFallback::Transparent;
    else
        return Error{"--range-fallback '" + options.rangeFallback +
                     "': expected latest or transparent"};
    settings.warpReflections = options.warpReflections;
    settings.maxDepth = options.maxDepth;
    settings.maxViews = options.maxViews;
    settings.textureUnits = options.textureUnits;
    return parseFresnel(options.fresnel, settings.fresnel);
}

} // namespace

// The frame size and portal options as typed, as RenderSettings.
Result<RenderSettings> renderSettings(const std::string& sizeText, const PortalOptions& portals) {
    Result<std::pair<int, int>> size = frameSize(sizeText);
    if (!size)
        return size.error();
    RenderSettings settings;
    settings.width = size->first;
    settings.height = size->second;
    if (Status applied = applyPortalOptions(portals, settings); !applied)
        return applied.error();
    // The ranges are the library's; the message names the option as the user typed it.
    if (const std::optional<SettingProblem> problem = findProblem(settings))
        return Error{optionProblem(*problem, problem->setting == "size"      ? sizeText
                                             : problem->setting == "mapping" ? portals.mapping
                                             : problem->setting == "portalResolution"
                                                 ? portals.portalResolution
                                                 : "")};
    return settings;
}

namespace {

// Points on the command line lie within this many metres of the origin, so that the
// direction between two of them is a finite float.
constexpr float kMaxPointMetres = 1e6f;

// "X,Y,Z": three finite numbers.
Result<glm::vec3> parsePoint(const std::string& option, const std::string& text) {
    glm::vec3 p(0.0f);
    char end = 0;
    if (std::sscanf(text.c_str(), "%f,%f,%f%c", &p.x, &p.y, &p.z, &end) != 3 ||
        !std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
        return Error{option + " '" + text + "': expected X,Y,Z in metres, for example 0,1.5,3"};
    if (glm::any(glm::greaterThan(glm::abs(p), glm::vec3(kMaxPointMetres))))
        return Error{option + " '" + text + "': each coordinate must be within " +
                     std::to_string(static_cast<int>(kMaxPointMetres / 1000.0f)) +
                     " km of the origin"};
    return p;
}

} // namespace

// The camera named on the command line, the scene's first, or a framing one; then moved to
// --eye looking at --target, with --fov.
Result<Camera> chooseCamera(const Scene& scene, const CameraOptions& options) {
    Camera camera;
    if (!options.name.empty()) {
        const Camera* named = scene.findCamera(options.name);
        if (!named) {
            std::string known;
            for (const Camera& c : scene.cameras)
                known += (known.empty() ? "" : ", ") + c.name;
            return Error{scene.source + ": --camera '" + options.name + "': no such camera" +
                         (known.empty() ? " (the scene has none)" : " (cameras: " + known + ")")};
        }
        camera = *named;
    } else {
        camera = scene.cameras.empty() ? framingCamera(scene) : scene.cameras.front();
    }
    if (options.eye.empty() != options.target.empty())
        return Error{"--eye and --target: give both, or neither"};
    if (!options.eye.empty()) {
        Result<glm::vec3> eye = parsePoint("--eye", options.eye);
        if (!eye)
            return eye.error();
        Result<glm::vec3> target = parsePoint("--target", options.target);
        if (!target)
            return target.error();
        const glm::vec3 forward = *target - *eye;
        const float length = glm::length(forward);
        if (length < 1e-6f || glm::length(glm::cross(forward / length, glm::vec3(0, 1, 0))) < 1e-4f)
            return Error{"--eye '" + options.eye + "' --target '" + options.target +
                         "': the target must differ from the eye and not lie straight above or "
                         "below it (+Y stays up)"};
        camera.name = "eye " + options.eye;
        camera.world = glm::inverse(glm::lookAt(*eye, *target, glm::vec3(0.0f, 1.0f, 0.0f)));
    }
    if (options.fovDegrees) {
        const double fov = *options.fovDegrees;
        if (!(fov > 0.0 && fov < 180.0))
            return Error{"--fov " + formatNumber(fov) +
                         ": must be more than 0 and less than 180 degrees"};
        camera.yfov = glm::radians(static_cast<float>(fov));
    }
    return camera;
}

Result<std::unique_ptr<DrawingSession>>
openSession(const std::string& path, const CameraOptions& options, bool withRenderer,
            const std::function<Status(const Scene&, const Camera&)>& check) {
    Result<SceneAndCamera> opened = openSceneAndCamera(path, options);
    if (!opened)
        return opened.error();
    if (check)
        if (Status checked = check(opened->scene, opened->camera); !checked)
            return checked.error();
    auto session = std::make_unique<DrawingSession>();
    session->scene = std::move(opened->scene);
    session->camera = std::move(opened->camera);
    Result<std::unique_ptr<Context>> context = createHeadlessContext();
    if (!context)
        return context.error();
    session->context = std::move(context).value();
    if (withRenderer) {
        Result<std::unique_ptr<Renderer>> renderer = Renderer::create(session->scene);
        if (!renderer)
            return renderer.error();
        session->renderer = std::move(renderer).value();
    }
    return session;
}

Result<SceneAndCamera> openSceneAndCamera(const std::string& path, const CameraOptions& options) {
    Result<Scene> scene = openScene(path);
    if (!scene)
        return scene.error();
    Result<Camera> camera = chooseCamera(*scene, options);
    if (!camera)
        return camera.error();
    return SceneAndCamera{std::move(scene).value(), camera.value()};
}

double median(std::vector<double> values) {
    std::sort(values.begin(), values.end());
    const size_t n = values.size();
    return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

double percentile(std::vector<double> values, double q) {
    std::sort(values.begin(), values.end());
    return values.empty() ? 0.0
                          : values[static_cast<size_t>(
                                std::lround(q * static_cast<double>(values.size() - 1)))];
}

std::string portalSummary(const Scene& scene) {
    size_t mirrors = 0, glass = 0;
    for (const Portal& portal : scene.portals)
        (portal.kind == PortalKind::Mirror ? mirrors : glass)++;
    return std::to_string(scene.portals.size()) + " portals found (" + std::to_string(mirrors) +
           " mirror, " + std::to_string(glass) + " glass)";
}

std::string describePortalImages(const RenderSettings& settings, const FrameStats& stats) {
    char total[64];
    std::snprintf(total, sizeof total, "%.2f Mpx", static_cast<double>(stats.portalPixels) * 1e-6);
    if (settings.portalResolution)
        return "portal images " + std::to_string(*settings.portalResolution) + "², " + total;
    return std::string("adaptive portal images, ") + total;
}

namespace {

// A metric as printed: "inf" for an infinite PSNR, "n/a" where nothing was measured.
std::string formatMetric(double value, int decimals) {
    if (std::isnan(value))
        return "n/a";
    if (std::isinf(value))
        return value > 0 ? "inf" : "-inf";
    char text[64];
    std::snprintf(text, sizeof text, "%.*f", decimals, value);
    return text;
}

// JSON has no infinity or NaN: both become null (an mse of 0 tells an infinite PSNR apart).
nlohmann::json jsonNumber(double value) {
    return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

nlohmann::json toJson(const ImageMetrics& m) {
    return {{"pixels", m.pixels},
            {"mse", jsonNumber(m.mse)},
            {"psnr", jsonNumber(m.psnr)},
            {"ssim", jsonNumber(m.ssim)},
            {"ssimPixels", m.ssimPixels},
            {"meanAbsError", jsonNumber(m.meanAbsError)},
            {"maxAbsError", jsonNumber(m.maxAbsError)}};
}

void printMetricsRow(const char* region, const ImageMetrics& m) {
    std::printf("  %-6s %8zu %8s %7s %8zu %7s %5s\n", region, m.pixels,
                formatMetric(m.psnr, 2).c_str(), formatMetric(m.ssim, 4).c_str(), m.ssimPixels,
                formatMetric(m.meanAbsError, 3).c_str(), formatMetric(m.maxAbsError, 0).c_str());
}

} // namespace

namespace {

// Where a rendered or traced frame goes: the image, and optionally the portal mask (PNG) and
// the world points (PFM).
struct FrameFiles {
    std::string image, mask, points;
};

// Writes each file that has a path, each whole or not at all, making missing folders.
// Checks, before any work, that `path` (given as `option`; a folder when `folder`) can be
// written: it names something, its folder exists or is made now, it is not a folder itself
// (or is one, for a folder), and this user may write there.
Status checkOutput(const std::string& option, const std::string& path, bool folder = false) {
    namespace fs = std::filesystem;
    if (path.empty())
        return Error{option + " '': names no " + (folder ? "folder" : "file")};
    const fs::path target(path);
    const fs::path parent = folder                     ? target
                            : target.has_parent_path() ? target.parent_path()
                                                       : fs::path(".");
    std::error_code error;
    fs::create_directories(parent, error);
    if (error || !fs::is_directory(parent))
        return Error{option + " " + path + ": cannot make the folder " + parent.string() + " (" +
                     (error ? error.message() : "a file of that name is in the way") + ")"};
    if (!folder && fs::is_directory(target))
        return Error{option + " " + path + ": is a folder, not a file"};
    if (::access(parent.c_str(), W_OK) != 0)
        return Error{option + " " + path + ": cannot write in " + parent.string() + " (" +
                     std::strerror(errno) + ")"};
    return {};
}

// checkOutput for each file of a frame that is asked for (the image unless `withImage` is
// false: a camera path's statistics alone).
Status checkFrameFiles(const FrameFiles& files, bool withImage = true) {
    for (const auto& [option, path, asked] :
         {std::tuple{"--out", files.image, withImage}, std::tuple{"--mask-out", files.mask, false},
          std::tuple{"--points-out", files.points, false}})
        if (asked || !path.empty())
            if (Status ok = checkOutput(option, path); !ok)
                return ok;
    return {};
}

// Writes the frame's files (each atomically: whole or not at all); when one fails, those
// already written go too, so that no half set of outputs is left.
Status writeFrameFiles(const FrameFiles& files, const Image8& image, const Image8* mask,
                       const PointImage* points) {
    std::vector<std::string> written;
    const auto keep = [&](const std::string& path, Status status) {
        if (status)
            written.push_back(path);
        else
            for (const std::string& done : written)
                std::remove(done.c_str());
        return status;
    };
    if (Status ok = keep(files.image, writePng(files.image, image)); !ok)
        return ok;
    if (!files.mask.empty() && mask)
        if (Status ok = keep(files.mask, writePng(files.mask, *mask)); !ok)
            return ok;
    if (!files.points.empty() && points)
        if (Status ok = keep(files.points, writePfm(files.points, *points)); !ok)
            return ok;
    return {};
}

void printFrameFiles(const FrameFiles& files) {
    if (!files.mask.empty())
        std::printf("  mirror and glass mask -> %s\n", files.mask.c_str());
    if (!files.points.empty())
        std::printf("  world points -> %s\n", files.points.c_str());
}

} // namespace

Result<PathFrames> openPath(const PathOptions& options, const Scene& scene, const Camera& lens) {
    if (!(options.fps >= 0.01 && options.fps <= 1000.0))
        return Error{"--fps " + formatNumber(options.fps) + ": must be 0.01 to 1000"};
    Result<CameraPath> path = options.path == "walkthrough"
                                  ? Result<CameraPath>(defaultWalkthrough())
                                  : loadCameraPath(options.path);
    if (!path)
        return path.error();
    Result<Camera> chosen = pathLens(*path, scene, lens);
    if (!chosen)
        return chosen.error();
    PathFrames frames{std::move(path).value(), chosen.value(), {}};
    const double duration = frames.path.duration();
    const auto count = static_cast<size_t>(std::floor(duration * options.fps + 1e-9)) + 1;
    constexpr size_t kMaxFrames = 100000;
    if (count > kMaxFrames)
        return Error{frames.path.source + ": " + std::to_string(count) + " frames at " +
                     formatNumber(options.fps) + " fps: at most " + std::to_string(kMaxFrames)};
    for (size_t i = 0; i < count; ++i)
        frames.times.push_back(static_cast<double>(i) / options.fps);
    return frames;
}

namespace {

// "out/walk.png" -> "out/walk-0007.png".
std::string numberedFile(const std::string& file, size_t index) {
    const std::filesystem::path path(file);
    char number[16];
    std::snprintf(number, sizeof number, "-%04zu", index);
    return (path.parent_path() / (path.stem().string() + number + path.extension().string()))
        .string();
}

// `render --path`: every frame of the path, written as numbered PNGs unless --no-images.
int renderPath(const RenderOptions& options, const Scene& scene, const Camera& lens,
               const RenderSettings& settings, const std::string& rendererName,
               Renderer& renderer) {
    Result<PathFrames> frames = openPath(options.path, scene, lens);
    if (!frames)
        return fail(frames.error().message);
    if (const std::filesystem::path folder = std::filesystem::path(options.out).parent_path();
        !options.noImages && !folder.empty()) {
        std::error_code ignored; // a folder that cannot be made fails the first write, by name
        std::filesystem::create_directories(folder, ignored);
    }
    std::vector<double> milliseconds, views, pixels;
    for (size_t i = 0; i < frames->times.size(); ++i) {
        const Camera camera = cameraOnPath(frames->path, frames->lens, frames->times[i]);
        RenderSettings atTime = settings;
        atTime.time = frames->times[i]; // fades follow the path's clock
        const auto start = std::chrono::steady_clock::now();
        Result<FrameStats> drawn = renderer.renderFrame(camera, atTime);
        if (!drawn)
            return fail(drawn.error().message);
        renderer.finish();
        milliseconds.push_back(
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                .count());
        views.push_back(static_cast<double>(drawn->views));
        pixels.push_back(static_cast<double>(drawn->portalPixels));
        if (!options.noImages)
            if (Status written =
                    writePng(numberedFile(options.out, i), toSrgb8(renderer.readFrame()));
                !written)
                return fail(written.error().message);
        if (isatty(STDERR_FILENO))
            std::fprintf(stderr, "\r\033[Kframe %zu of %zu", i + 1, frames->times.size());
    }
    if (isatty(STDERR_FILENO))
        std::fprintf(stderr, "\r\033[K");
    std::printf("rendered %s along %s (%.2f s at %s fps, %zu frames), %dx%d%s\n",
                scene.source.c_str(), frames->path.source.c_str(), frames->path.duration(),
                formatNumber(options.path.fps).c_str(), frames->times.size(), settings.width,
                settings.height,
                options.noImages ? "" : (" -> " + numberedFile(options.out, 0) + " ...").c_str());
    std::printf("  ms per frame: median %.2f, 95th percentile %.2f, max %.2f (%s)\n",
                median(milliseconds), percentile(milliseconds, 0.95), percentile(milliseconds, 1.0),
                rendererName.c_str());
    std::printf("  views a frame: median %.0f, max %.0f; portal pixels a frame: median %.3f Mpx, "
                "max %.3f Mpx\n",
                median(views), percentile(views, 1.0), median(pixels) * 1e-6,
                percentile(pixels, 1.0) * 1e-6);
    return 0;
}

} // namespace

int runRender(const RenderOptions& options) {
    Result<RenderSettings> parsed = renderSettings(options.size, options.portals);
    if (!parsed)
        return fail(parsed.error().message);
    RenderSettings settings = parsed.value();
    settings.msaaSamples = options.msaa;
    settings.keepViewImages = !options.debugViews.empty();
    settings.writePoints = !options.maskOut.empty() || !options.pointsOut.empty();
    if (const std::optional<SettingProblem> problem = findProblem(settings))
        return fail(optionProblem(*problem));
    // Where the outputs go is checked before the scene is read.
    const bool withImage = options.path.path.empty() || !options.noImages;
    if (Status writable = checkFrameFiles(
            {withImage ? options.out : "", options.maskOut, options.pointsOut}, withImage);
        !writable)
        return fail(writable.error().message);
    if (!options.debugViews.empty())
        if (Status writable = checkOutput("--debug-views", options.debugViews, true); !writable)
            return fail(writable.error().message);
    Result<std::unique_ptr<DrawingSession>> session = openSession(options.scene, options.camera);
    if (!session)
        return fail(session.error().message);
    const Scene* scene = &(*session)->scene;
    const Camera* camera = &(*session)->camera;
    const std::unique_ptr<Context>& context = (*session)->context;
    const std::unique_ptr<Renderer>& renderer = (*session)->renderer;
    if (!options.path.path.empty()) {
        if (!options.maskOut.empty() || !options.pointsOut.empty() || !options.debugViews.empty())
            return fail("--path writes frames only: no --mask-out, --points-out or --debug-views");
        return renderPath(options, *scene, *camera, settings, context->info().renderer, *renderer);
    }

    if (!(options.time >= 0.0 && options.time <= 1e6))
        return fail("--time " + formatNumber(options.time) + ": must be 0 to 1000000 seconds");
    settings.time = options.time; // the same picture every frame, and every run
    std::vector<double> milliseconds, planMilliseconds;
    FrameStats stats;
    std::size_t programsCompiled = 0;
    double compileMilliseconds = 0.0;
    for (int frame = 0; frame < options.frames; ++frame) {
        const auto start = std::chrono::steady_clock::now();
        Result<FrameStats> drawn = renderer->renderFrame(*camera, settings);
        if (!drawn)
            return fail(drawn.error().message);
        renderer->finish();
        const auto end = std::chrono::steady_clock::now();
        milliseconds.push_back(std::chrono::duration<double, std::milli>(end - start).count());
        stats = drawn.value();
        planMilliseconds.push_back(stats.planMilliseconds);
        programsCompiled += stats.programsCompiled;
        compileMilliseconds += stats.compileMilliseconds;
    }
    const Image8 image = toSrgb8(renderer->readFrame());
    std::optional<FramePoints> points;
    if (settings.writePoints) {
        Result<FramePoints> read = renderer->readPoints();
        if (!read)
            return fail(read.error().message);
        points = std::move(read).value();
    }
    if (Status written =
            writeFrameFiles({options.out, options.maskOut, options.pointsOut}, image,
                            points ? &points->mask : nullptr, points ? &points->points : nullptr);
        !written)
        return fail(written.error().message);
    if (!options.debugViews.empty()) {
        for (const ViewImage& view : renderer->viewImages())
            if (Status written =
                    writePng(std::filesystem::path(options.debugViews) / (view.name + ".png"),
                             toSrgb8(view.image));
                !written)
                return fail(written.error().message);
    }

    std::printf("rendered %s, camera '%s', %dx%d -> %s\n", scene->source.c_str(),
                camera->name.c_str(), settings.width, settings.height, options.out.c_str());
    std::printf("  %.2f ms per frame (median of %d, %s), planning %.3f ms of it\n",
                median(milliseconds), options.frames, context->info().renderer.c_str(),
                median(planMilliseconds));
    std::printf("  %zu views (%s refraction, %s mapping, %s, depth <= %d)\n", stats.views,
                options.portals.refraction.c_str(), options.portals.mapping.c_str(),
                describePortalImages(settings, stats).c_str(), settings.maxDepth);
    std::printf("  %zu triangles drawn in %zu draw calls; %s\n", stats.trianglesDrawn,
                stats.drawCalls, portalSummary(*scene).c_str());
    // llvmpipe finishes a program's code when a draw first needs it, so the first frame is
    // where a new user waits: say how long, not only what glLinkProgram took.
    std::printf("  %zu GL programs compiled in %.0f ms, the first frame drawn in %.0f ms (the "
                "driver compiles what a frame first draws; kept for the rest, and in Mesa's "
                "shader cache for later runs)\n",
                programsCompiled, compileMilliseconds, milliseconds.front());
    std::printf("  GL objects: %s\n", stats.glObjects.describe().c_str());
    printFrameFiles({options.out, options.maskOut, options.pointsOut});
    if (!options.debugViews.empty())
        std::printf("  wrote %zu view images to %s\n", renderer->viewImages().size(),
                    options.debugViews.c_str());
    return 0;
}

int runTrace(const TraceOptions& options) {
    // Every value is checked before the scene is read or anything is written.
    TraceSettings settings;
    Result<std::pair<int, int>> size = parseSize(options.size);
    if (!size)
        return fail(size.error().message);
    settings.width = size->first;
    settings.height = size->second;
    settings.samplesPerPixel = options.spp;
    settings.maxDepth = options.maxDepth;
    settings.threads = options.threads;
    if (const std::optional<SettingProblem> problem = findProblem(settings))
        return fail(optionProblem(*problem, problem->setting == "size" ? options.size : ""));
    if (Status parsed = parseFresnel(options.fresnel, settings.fresnel); !parsed)
        return fail(parsed.error().message);
    if (Status writable = checkFrameFiles({options.out, options.maskOut, options.pointsOut});
        !writable)
        return fail(writable.error().message);
    Result<SceneAndCamera> opened = openSceneAndCamera(options.scene, options.camera);
    if (!opened)
        return fail(opened.error().message);
    const Scene* scene = &opened->scene;
    const Camera* camera = &opened->camera;

    // A progress bar once the frame has taken a second.
    const auto start = std::chrono::steady_clock::now();
    bool drawing = false;
    int lastPercent = -1;
    auto progress = [&](int rowsDone, int rows) {
        const double elapsed =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        const int percent = 100 * rowsDone / rows;
        if ((elapsed < 1.0 && !drawing) || percent == lastPercent)
            return;
        drawing = true;
        lastPercent = percent;
        const int filled = percent * 40 / 100;
        std::fprintf(stderr, "\rtracing [%s%s] %3d%% %.0f s", std::string(filled, '#').c_str(),
                     std::string(40 - filled, '.').c_str(), percent, elapsed);
        std::fflush(stderr);
    };
    Result<TraceResult> traced = traceFrame(*scene, *camera, settings, progress);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (drawing)
        std::fprintf(stderr, "\n");
    if (!traced)
        return fail(traced.error().message);

    if (Status written = writeFrameFiles({options.out, options.maskOut, options.pointsOut},
                                         toSrgb8(traced->colour), &traced->mask, &traced->points);
        !written)
        return fail(written.error().message);

    std::printf("traced %s, camera '%s', %dx%d -> %s\n", scene->source.c_str(),
                camera->name.c_str(), settings.width, settings.height, options.out.c_str());
    std::printf("  %.3f s, %llu rays (%.2f Mrays/s), %d spp, depth <= %d, %s threads\n", seconds,
                static_cast<unsigned long long>(traced->rays),
                static_cast<double>(traced->rays) / std::max(seconds, 1e-9) * 1e-6,
                settings.samplesPerPixel, settings.maxDepth,
                settings.threads > 0 ? std::to_string(settings.threads).c_str() : "all");
    printFrameFiles({options.out, options.maskOut, options.pointsOut});
    return 0;
}

int runInfo(const InfoOptions& options) {
    if (options.gl) {
        Result<std::unique_ptr<Context>> context = createHeadlessContext();
        if (!context)
            return fail(context.error().message);
        const ContextInfo& info = (*context)->info();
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
        const FramePlan plan = planFrame(s, *camera, *settings);
        std::printf("view tree of %s from camera '%s' at %dx%d: %zu views\n%s", s.source.c_str(),
                    camera->name.c_str(), settings->width, settings->height, plan.views.size(),
                    plan.description.c_str());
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
    if (Status writable = checkOutput("export-default", path); !writable)
        return fail(writable.error().message);
    const Scene scene = makeDefaultScene();
    if (Status written = saveSceneGlb(scene, path); !written)
        return fail(written.error().message);
    std::printf("wrote the default scene to %s (%zu triangles, %s)\n", path.c_str(),
                scene.triangleCount(), portalSummary(scene).c_str());
    return 0;
}

int runCompare(const CompareOptions& options) {
    // The search radius is checked before any file is read.
    if (const std::optional<SettingProblem> problem = findSearchRadiusProblem(options.search))
        return fail(optionProblem(*problem));
    if (!options.points.empty() && options.points.size() != 2)
        return fail("--points: expected two files, DRAWN.pfm TRUTH.pfm");

    // Everything is read and measured before the heat map is written, so that bad input leaves
    // no output behind. The files' sizes are compared from their headers, before any of them
    // is decoded (two small files may each claim a gigabyte of pixels).
    const std::vector<std::string> paths = options.mask.empty()
                                               ? std::vector<std::string>{options.a, options.b}
                                               : std::vector{options.a, options.b, options.mask};
    std::vector<std::vector<std::uint8_t>> files;
    std::vector<ImageSize> sizes;
    for (const std::string& path : paths) {
        Result<std::vector<std::uint8_t>> bytes = readRegularFile(path, kMaxImageFileBytes);
        if (!bytes)
            return fail(bytes.error().message);
        Result<ImageSize> size = imageSize(*bytes, path);
        if (!size)
            return fail(size.error().message);
        files.push_back(std::move(bytes).value());
        sizes.push_back(*size);
    }
    const ImageNames names{options.a, options.b, options.mask};
    if (Status same =
            checkImageSizes(sizes[0], sizes[1], sizes.size() > 2 ? &sizes[2] : nullptr, names);
        !same)
        return fail(same.error().message);
    std::vector<Image8> images;
    for (size_t i = 0; i < files.size(); ++i) {
        Result<Image8> decoded = decodeImage(files[i], paths[i]);
        if (!decoded)
            return fail(decoded.error().message);
        images.push_back(std::move(decoded).value());
        files[i] = {};
    }
    const Image8* a = &images[0];
    const Image8* b = &images[1];
    const Image8* maskImage = images.size() > 2 ? &images[2] : nullptr;

    Result<ImageMetrics> whole = compareImages(*a, *b, nullptr, names);
    if (!whole)
        return fail(whole.error().message);
    std::optional<ImageMetrics> masked;
    if (maskImage) {
        Result<ImageMetrics> measured = compareImages(*a, *b, maskImage, names);
        if (!measured)
            return fail(measured.error().message);
        masked = *measured;
    }
    std::optional<GeometricError> geometric;
    if (!options.points.empty()) {
        Result<PointImage> drawn = readPfm(options.points[0]);
        if (!drawn)
            return fail(drawn.error().message);
        Result<PointImage> truth = readPfm(options.points[1]);
        if (!truth)
            return fail(truth.error().message);
        Result<GeometricError> measured =
            geometricError(*drawn, *truth, maskImage, options.search,
                           {options.points[0], options.points[1], options.mask});
        if (!measured)
            return fail(measured.error().message);
        geometric = *measured;
    }
    if (!options.diff.empty()) {
        Result<Image8> heat = diffHeatMap(*a, *b, maskImage, names);
        if (!heat)
            return fail(heat.error().message);
        if (Status written = writePng(options.diff, *heat); !written)
            return fail(written.error().message);
    }

    if (options.json) {
        nlohmann::json out = {{"a", options.a},
                              {"b", options.b},
                              {"width", a->width},
                              {"height", a->height},
                              {"whole", toJson(*whole)}};
        if (masked) {
            out["mask"] = options.mask;
            out["masked"] = toJson(*masked);
        }
        if (!options.diff.empty())
            out["diff"] = options.diff;
        if (geometric)
            out["points"] = {
                {"drawn", options.points[0]},          {"truth", options.points[1]},
                {"searchRadius", options.search},      {"measured", geometric->measured},
                {"unmatched", geometric->unmatched},   {"missing", geometric->missing},
                {"mean", jsonNumber(geometric->mean)}, {"p95", jsonNumber(geometric->p95)},
                {"max", jsonNumber(geometric->max)}};
        std::printf("%s\n", out.dump(2).c_str());
        return 0;
    }
    std::printf("compare %s against %s, %dx%d\n", options.b.c_str(), options.a.c_str(), a->width,
                a->height);
    std::printf("  %-6s %8s %8s %7s %8s %7s %5s\n", "", "pixels", "PSNR dB", "SSIM", "SSIM px",
                "MAE", "max");
    printMetricsRow("whole", *whole);
    if (masked)
        printMetricsRow("mask", *masked);
    std::printf("  (PSNR over RGB, SSIM on Rec. 709 luma, MAE and max in 8-bit codes%s)\n",
                masked ? "; SSIM in the mask eroded by its 11x11 window" : "");
    if (geometric)
        std::printf("geometric error of %s against %s (search %d px): %zu measured, %zu "
                    "unmatched, %zu missing\n  mean %s px, p95 %s px, max %s px\n",
                    options.points[0].c_str(), options.points[1].c_str(), options.search,
                    geometric->measured, geometric->unmatched, geometric->missing,
                    formatMetric(geometric->mean, 3).c_str(),
                    formatMetric(geometric->p95, 3).c_str(),
                    formatMetric(geometric->max, 3).c_str());
    if (!options.diff.empty())
        std::printf("wrote the difference heat map to %s (black 0 to pale yellow %d codes)\n",
                    options.diff.c_str(), kHeatMapFullScale);
    return 0;
}

} // namespace vitrum::app
