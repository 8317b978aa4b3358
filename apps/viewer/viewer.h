// `vitrum view`: a window onto a scene, flown through in real time, with a panel that tunes
// every setting of the renderer live. Built on the public API alone; GLFW and Dear ImGui live
// here and nowhere else.
#pragma once

#include "vitrum/camera_path.h"
#include "vitrum/error.h"
#include "vitrum/scene.h"
#include "vitrum/settings.h"

#include <optional>
#include <set>
#include <string>

namespace vitrum::viewer {

struct ViewerOptions {
    int frames = 0;         // stop after this many frames; 0: when the window is closed
    std::string screenshot; // a PNG of the window's last frame, or empty (P writes one too)
    bool panel = true;      // the settings and statistics panel (H toggles it)
    bool vsync = true;
    std::optional<CameraPath> play; // flown along this path first, then by hand
    std::string record;             // where R's recorded path goes (default vitrum-path.txt)
    std::set<std::string> open;     // the panel's sections open at first (Panel::kSections)
};

// Reads "tree,images" into sections to open; fails naming the unknown one.
Result<std::set<std::string>> parseSections(const std::string& text);

// Why no window can open here (no X11 or Wayland display named in the environment), or none.
std::optional<std::string> missingDisplay();

// Opens a window of settings.width × settings.height, and draws `scene` from `camera` until the
// window closes or `options.frames` are drawn. The scene is the viewer's: per-portal settings
// change in it. Prints a line of frame statistics at the end.
Status runViewer(Scene scene, const Camera& camera, RenderSettings settings,
                 const ViewerOptions& options);

} // namespace vitrum::viewer
