// The subcommands of the vitrum program. Each returns the process exit code and prints its own
// messages; library errors become one line on stderr.
#pragma once

#include <optional>
#include <string>

namespace vitrum::app {

struct RenderOptions {
    std::string scene;   // empty: the built-in default scene
    std::string camera;  // empty: the scene's first camera
    std::string size = "1280x720";
    std::string out = "out/render.png";
    int msaa = 0;
    int frames = 5;
};

struct InfoOptions {
    std::string scene;
    bool gl = false;
};

int runRender(const RenderOptions& options);
int runInfo(const InfoOptions& options);
int runExportDefault(const std::string& path);

} // namespace vitrum::app
