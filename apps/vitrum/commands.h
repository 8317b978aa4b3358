// The subcommands of the vitrum program. Each returns the process exit code and prints its own
// messages; library errors become one line on stderr.
#pragma once

#include "vitrum/camera_path.h"
#include "vitrum/context.h"
#include "vitrum/error.h"
#include "vitrum/renderer.h"
#include "vitrum/scene.h"
#include "vitrum/settings.h"

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace vitrum::app {

// Portal settings as typed on the command line, checked when parsed into RenderSettings.
struct PortalOptions {
    std::string refraction = "vertex";
    std::string mapping = "projective";
    std::string portalResolution = "adaptive"; // or N for N x N
    double texelsPerPixel = 2.0;
    double vertexMinWorth = kDefaultVertexMinWorth;
    double exactReflectionMinWorth = kDefaultExactReflectionMinWorth;
    int maxDepth = 6;
    int maxViews = 128;
    int textureUnits = 0; // 0: all this GL has
    std::int64_t maxPortalPixels = kDefaultMaxPortalPixels;
    std::string fresnel; // empty: the scene's
    bool warpReflections = vitrum::RenderSettings{}.warpReflections;
    bool cache = false;
    double cacheErrorPixels = 0.5;
    double cacheMiB = 64.0;
    std::string cutFallback = "black";
    double range = 0.0; // metres; 0: none
    double fadeSeconds = 0.25;
    std::string rangeFallback = "latest";
};

// The camera as typed: a scene camera by name, optionally moved to --eye looking at --target.
struct CameraOptions {
    std::string name;   // empty: the scene's first camera (a framing one when it has none)
    std::string eye;    // "X,Y,Z" in metres, with target; empty: where the camera is
    std::string target; // "X,Y,Z", the point looked at (+Y stays up)
    std::optional<double> fovDegrees; // vertical field of view; none: the camera's own
};

// A camera path as typed: "walkthrough" (the built-in scene's) or a path file, sampled at fps.
struct PathOptions {
    std::string path; // empty: none
    double fps = 30.0;
};

struct RenderOptions {
    std::string scene; // empty: the built-in default scene
    CameraOptions camera;
    std::string size = "1280x720";
    std::string out = "out/render.png";
    int msaa = 0;
    int frames = 5;
    double time = 0.0; // s: the scene's clock for every frame of a still render
    PortalOptions portals;
    std::string debugViews; // a folder for every view's image, or empty
    std::string maskOut;    // the PNG of pixels seen through mirrors and glass, or empty
    std::string pointsOut;  // the PFM of each pixel's world point, or empty
    PathOptions path;       // frames along a camera path instead of --frames of one camera
    bool noImages = false;  // with a path: statistics only
};

struct InfoOptions {
    std::string scene;
    bool gl = false;
    bool views = false;
    CameraOptions camera;
    std::string size = "1280x720";
    PortalOptions portals;
};

// Shared by the commands. Errors name the option and the value as typed.
int fail(const std::string& message); // prints "vitrum: error: ..." and returns 1
// A library's setting problem in the command line's words: the option that set it, the value
// as typed where `typed` is given (text the user wrote: a size, a mode), else as read.
std::string optionProblem(const SettingProblem& problem, const std::string& typed = {});
// A command-line parser's message as one line, with where to look for the options.
std::string commandLineError(const std::string& message);
// --max-image-mib and --max-geometry-mib, for every scene openScene loads after: 1 MiB to
// 1 TiB each.
Status setLoadLimits(double imageMiB, double geometryMiB);
Result<Scene> openScene(const std::string& path); // empty: the built-in default scene
// "WIDTHxHEIGHT": parseSize reads the two numbers, frameSize also checks them against the
// library's range for a frame (the message names --size as typed).
Result<std::pair<int, int>> parseSize(const std::string& text);
Result<std::pair<int, int>> frameSize(const std::string& text);
Result<RenderSettings> renderSettings(const std::string& sizeText, const PortalOptions& portals);
Result<Camera> chooseCamera(const Scene& scene, const CameraOptions& options);
// What every drawing command opens first: the scene (a file, or the built-in one when `path`
// is empty) and the camera chosen by the camera options.
struct SceneAndCamera {
    Scene scene;
    Camera camera;
};
Result<SceneAndCamera> openSceneAndCamera(const std::string& path, const CameraOptions& options);
// What the commands that draw open, in this order, each failing with its message: the scene
// and camera (openSceneAndCamera), a headless GL context and, with `withRenderer`, a renderer
// of the scene. Held together because the renderer refers to the scene and needs the context.
struct DrawingSession {
    Scene scene;
    Camera camera;
    std::unique_ptr<Context> context;
    std::unique_ptr<Renderer> renderer; // null without withRenderer
};
// `check` (optional) runs on the scene and camera before the context is made: the command's
// own checks of what it read, so that bad input is refused before GL is touched.
Result<std::unique_ptr<DrawingSession>>
openSession(const std::string& path, const CameraOptions& options, bool withRenderer = true,
            const std::function<Status(const Scene&, const Camera&)>& check = {});
double median(std::vector<double> values);
double percentile(std::vector<double> values, double q); // q in [0, 1], nearest rank
std::string portalSummary(const Scene& scene);
// The frames of a path: its camera at 0, 1/fps, 2/fps, ... seconds up to its end.
struct PathFrames {
    CameraPath path;
    Camera lens;
    std::vector<double> times;
};
Result<PathFrames> openPath(const PathOptions& options, const Scene& scene, const Camera& lens);

// "portal images 256²", or "adaptive portal images (0.41 Mpx)" with the frame's total.
std::string describePortalImages(const RenderSettings& settings, const FrameStats& stats);

// Image B against image A, as `vitrum compare` prints them (README.md lists the JSON keys).
struct CompareOptions {
    std::string a;
    std::string b;
    std::string mask; // a PNG, red >= 128 in the mask; empty: none
    std::string diff; // the heat map PNG to write; empty: none
    bool json = false;
    std::vector<std::string> points; // empty, or the drawn and the true point PFMs
    int search = 16;                 // the geometric error's search radius, pixels
};

struct TraceOptions {
    std::string scene;
    CameraOptions camera;
    std::string size = "1280x720";
    int spp = 1;
    int maxDepth = 16;
    std::string fresnel; // empty: the scene's
    int threads = 0;     // 0: all cores
    std::string out = "out/trace.png";
    std::string maskOut;   // empty: none
    std::string pointsOut; // empty: none
};

// `vitrum view`: the viewer's window (apps/viewer), started with what the command line set.
struct ViewOptions {
    std::string scene; // empty: the built-in default scene
    CameraOptions camera;
    std::string size = "1280x720"; // the window's at first
    PortalOptions portals;
    int frames = 0;         // 0: until the window is closed
    std::string screenshot; // the PNG of the last frame (with --frames), or P's file
    bool noPanel = false;
    bool noVsync = false;
    std::string play;   // a path file or "walkthrough", flown first; empty: none
    std::string record; // where R writes the recorded path; empty: vitrum-path.txt
    std::string open;   // the panel's sections open at first, "tree,images"; empty: settings
};

int runRender(const RenderOptions& options);
int runView(const ViewOptions& options);
int runTrace(const TraceOptions& options);
int runInfo(const InfoOptions& options);
int runExportDefault(const std::string& path);
int runCompare(const CompareOptions& options);

} // namespace vitrum::app
