// Camera paths: a camera moved through a scene over time, for walk-throughs and their
// benchmarks (`vitrum render --path`, `vitrum bench path`).
//
// The text format, one key a line, `#` to the end of a line a comment:
//
//     camera overview                  # optional, first: the lens (field of view, near and
//                                      # far planes) of this camera node; else the one chosen
//                                      # on the command line
//     TIME  EX EY EZ  TX TY TZ  [FOV]  # seconds; eye and target in metres (+Y up); optional
//                                      # vertical field of view in degrees
//
// At least two keys, times rising. Between keys the eye, the target and the field of view
// move linearly.
#pragma once

#include "vitrum/error.h"
#include "vitrum/scene.h"

#include <glm/glm.hpp>

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace vitrum {

struct CameraKey {
    double time = 0.0; // seconds
    glm::vec3 eye{0.0f};
    glm::vec3 target{0.0f, 0.0f, -1.0f};
    std::optional<float> yfov; // radians; absent: the lens's
};

struct CameraPath {
    std::string source; // the file, or "<walkthrough>"
    std::string camera; // the camera node whose lens it uses; empty: the caller's choice
    std::vector<CameraKey> keys;

    double duration() const { return keys.empty() ? 0.0 : keys.back().time - keys.front().time; }
};

// Parses the text format; `source` names the text in messages ("FILE:LINE: reason").
Result<CameraPath> parseCameraPath(std::string_view text, const std::string& source);
// Reads and parses a path file (a regular file of at most 1 MiB).
Result<CameraPath> loadCameraPath(const std::filesystem::path& file);

// The lens of the path: its `camera` line's node of `scene`, else `fallback`. Fails naming the
// path and the camera when the scene has no such node.
Result<Camera> pathLens(const CameraPath& path, const Scene& scene, const Camera& fallback);

// The camera at `time` seconds from the path's first key (clamped to the path): `lens` with
// the path's pose and field of view.
Camera cameraOnPath(const CameraPath& path, const Camera& lens, double time);

// The built-in scene's walk-through: ten seconds from the overview to the glass cube, around
// its pedestal and on to the wall mirror.
CameraPath defaultWalkthrough();

} // namespace vitrum
