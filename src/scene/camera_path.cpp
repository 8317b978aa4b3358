#include "vitrum/camera_path.h"

#include "vitrum/image.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace vitrum {
namespace {

constexpr std::uintmax_t kMaxPathBytes = 1u << 20;
constexpr size_t kMaxKeys = 100000;

// +Y stays up: a target straight above or below the eye leaves no heading.
bool validPose(const glm::vec3& eye, const glm::vec3& target) {
    const glm::vec3 forward = target - eye;
    const float length = glm::length(forward);
    return length >= 1e-6f &&
           glm::length(glm::cross(forward / length, glm::vec3(0.0f, 1.0f, 0.0f))) >= 1e-4f;
}

} // namespace

Result<CameraPath> parseCameraPath(std::string_view text, const std::string& source) {
    CameraPath path;
    path.source = source;
    std::istringstream lines{std::string(text)};
    std::string line;
    for (int number = 1; std::getline(lines, line); ++number) {
        const std::string where = source + ":" + std::to_string(number) + ": ";
        line = line.substr(0, line.find('#'));
        std::istringstream words(line);
        std::string first;
        if (!(words >> first))
            continue; // blank or a comment
        if (first == "camera") {
            if (!path.keys.empty() || !path.camera.empty())
                return Error{where + "'camera' must come once, before the keys"};
            if (!(words >> path.camera))
                return Error{where + "'camera' needs the name of a camera node"};
            std::string extra;
            if (words >> extra)
                return Error{where + "unexpected '" + extra + "' after the camera's name"};
            continue;
        }
        std::vector<double> values;
        std::istringstream numbers(line);
        for (std::string word; numbers >> word;) {
            char* end = nullptr;
            const double value = std::strtod(word.c_str(), &end);
            if (end == word.c_str() || *end != '\0' || !std::isfinite(value))
                return Error{where + "'" + word + "' is not a finite number"};
            values.push_back(value);
        }
        if (values.size() != 7 && values.size() != 8)
            return Error{where + "expected TIME EX EY EZ TX TY TZ [FOV], got " +
                         std::to_string(values.size()) + " numbers"};
        CameraKey key;
        key.time = values[0];
        key.eye = glm::vec3(values[1], values[2], values[3]);
        key.target = glm::vec3(values[4], values[5], values[6]);
        if (!path.keys.empty() && !(key.time > path.keys.back().time))
            return Error{where + "time " + std::to_string(key.time) +
                         " must come after the previous key's"};
        if (!validPose(key.eye, key.target))
            return Error{where + "the target must differ from the eye and not lie straight "
                                 "above or below it (+Y stays up)"};
        if (values.size() == 8) {
            if (!(values[7] > 0.0 && values[7] < 180.0))
                return Error{where + "field of view " + std::to_string(values[7]) +
                             ": must be between 0 and 180 degrees"};
            key.yfov = glm::radians(static_cast<float>(values[7]));
        }
        if (path.keys.size() == kMaxKeys)
            return Error{where + "more than " + std::to_string(kMaxKeys) + " keys"};
        path.keys.push_back(key);
    }
    if (path.keys.size() < 2)
        return Error{source + ": a camera path needs at least two keys, found " +
                     std::to_string(path.keys.size())};
    return path;
}

Result<CameraPath> loadCameraPath(const std::filesystem::path& file) {
    Result<std::vector<std::uint8_t>> bytes = readRegularFile(file, kMaxPathBytes);
    if (!bytes)
        return bytes.error();
    return parseCameraPath(
        std::string_view(reinterpret_cast<const char*>(bytes->data()), bytes->size()),
        file.string());
}

Result<Camera> pathLens(const CameraPath& path, const Scene& scene, const Camera& fallback) {
    if (path.camera.empty())
        return fallback;
    if (const Camera* named = scene.findCamera(path.camera))
        return *named;
    std::string known;
    for (const Camera& c : scene.cameras)
        known += (known.empty() ? "" : ", ") + c.name;
    return Error{path.source + ": camera '" + path.camera + "': no such camera in " + scene.source +
                 (known.empty() ? " (it has none)" : " (cameras: " + known + ")")};
}

Camera cameraOnPath(const CameraPath& path, const Camera& lens, double time) {
    Camera camera = lens;
    if (path.keys.empty())
        return camera;
    const double t =
        std::clamp(path.keys.front().time + time, path.keys.front().time, path.keys.back().time);
    size_t i = 0;
    while (i + 2 < path.keys.size() && path.keys[i + 1].time <= t)
        ++i;
    const CameraKey& a = path.keys[i];
    const CameraKey& b = path.keys[std::min(i + 1, path.keys.size() - 1)];
    const float f = b.time > a.time ? static_cast<float>((t - a.time) / (b.time - a.time)) : 0.0f;
    const glm::vec3 eye = glm::mix(a.eye, b.eye, f);
    glm::vec3 target = glm::mix(a.target, b.target, f);
    if (!validPose(eye, target)) // a blend can pass straight above the eye: keep a's heading
        target = eye + (a.target - a.eye);
    camera.world = glm::inverse(glm::lookAt(eye, target, glm::vec3(0.0f, 1.0f, 0.0f)));
    camera.yfov = glm::mix(a.yfov.value_or(lens.yfov), b.yfov.value_or(lens.yfov), f);
    camera.name = path.source + " at " + std::to_string(time) + " s";
    return camera;
}

CameraPath defaultWalkthrough() {
    CameraPath path;
    path.source = "<walkthrough>";
    path.camera = "overview";
    // From the overview to the glass cube, around its pedestal, then turning to the mirror.
    path.keys = {{0.0, {3.3f, 1.8f, 3.4f}, {0.0f, 1.0f, -0.5f}, {}},
                 {2.0, {2.0f, 1.6f, 2.4f}, {0.0f, 1.1f, 0.0f}, {}},
                 {4.0, {0.6f, 1.5f, 1.8f}, {0.0f, 1.1f, 0.0f}, {}},
                 {6.0, {-1.5f, 1.6f, 1.6f}, {0.0f, 1.1f, -0.3f}, {}},
                 {8.0, {-1.0f, 1.7f, 2.6f}, {1.8f, 1.5f, -4.0f}, {}},
                 {10.0, {1.5f, 1.7f, 1.6f}, {1.8f, 1.4f, -4.0f}, {}}};
    return path;
}

} // namespace vitrum
