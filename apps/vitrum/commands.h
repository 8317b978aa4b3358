// The subcommands of the vitrum program. Each returns the process exit code and prints its own
// messages; library errors become one line on stderr.
#pragma once

#include <optional>
#include <string>

namespace vitrum::app {

// Portal settings as typed on the command line, checked when parsed into RenderSettings.
struct PortalOptions {
    std::string refraction = "paper";
    std::string mapping = "projective";
    int portalResolution = 256;
    int maxDepth = 6;
    int maxViews = 128;
    std::string fresnel; // empty: the scene's
};

struct RenderOptions {
    std::string scene;  // empty: the built-in default scene
    std::string camera; // empty: the scene's first camera
    std::string size = "1280x720";
    std::string out = "out/render.png";
    int msaa = 0;
    int frames = 5;
    PortalOptions portals;
    std::string debugViews; // a folder for every view's image, or empty
};

struct InfoOptions {
    std::string scene;
    bool gl = false;
    bool views = false;
    std::string camera;
    std::string size = "1280x720";
    PortalOptions portals;
};

struct TraceOptions {
    std::string scene;
    std::string camera;
    std::string size = "1280x720";
    int spp = 1;
    int maxDepth = 16;
    std::string fresnel; // empty: the scene's
    int threads = 0;     // 0: all cores
    std::string out = "out/trace.png";
    std::string maskOut; // empty: none
};

int runRender(const RenderOptions& options);
int runTrace(const TraceOptions& options);
int runInfo(const InfoOptions& options);
int runExportDefault(const std::string& path);

} // namespace vitrum::app
