#include "path_recorder.h"

#include "vitrum/image.h"

#include <cstdint>
#include <cstdio>
#include <numbers>

namespace vitrum::viewer {

void PathRecorder::start(const std::string& lens, double seconds) {
    keys_.str("");
    keys_ << "# recorded by vitrum view: TIME  EYE  TARGET  FOV (s, m, m, degrees)\n";
    if (!lens.empty())
        keys_ << "camera " << lens << "\n";
    started_ = seconds;
    count_ = 0;
    recording_ = true;
}

void PathRecorder::add(const Camera& camera, double seconds) {
    const double t = seconds - started_;
    if (count_ > 0 && t - last_ < kRecordInterval)
        return;
    const glm::vec3 eye = camera.position(), target = eye + camera.forward();
    char line[256];
    std::snprintf(line, sizeof line, "%.4f  %.5f %.5f %.5f  %.5f %.5f %.5f  %.4f\n", t, eye.x,
                  eye.y, eye.z, target.x, target.y, target.z,
                  camera.yfov * 180.0 / std::numbers::pi);
    keys_ << line;
    last_ = t;
    ++count_;
}

std::string PathRecorder::stop(const std::filesystem::path& path) {
    recording_ = false;
    if (count_ < 2)
        return "recording too short: no path written";
    const std::string text = keys_.str();
    if (Status written = writeFileAtomically(
            path, {reinterpret_cast<const std::uint8_t*>(text.data()), text.size()});
        !written)
        return written.error().message;
    return "path of " + std::to_string(count_) + " keys written to " + path.string() +
           " (vitrum bench path --path " + path.string() + ")";
}

} // namespace vitrum::viewer
