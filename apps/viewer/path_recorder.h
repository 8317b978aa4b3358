// A camera path recorded while flying: a key every kRecordInterval seconds, in the text format
// of vitrum/camera_path.h, for `vitrum bench path --path FILE` and `vitrum view --play FILE`.
#pragma once

#include "vitrum/scene.h"

#include <filesystem>
#include <sstream>
#include <string>

namespace vitrum::viewer {

constexpr double kRecordInterval = 1.0 / 30.0; // seconds between keys, at most

class PathRecorder {
public:
    // Starts a path at `seconds` (any clock); `lens` names the scene camera whose lens it uses,
    // or is empty.
    void start(const std::string& lens, double seconds);
    // Adds `camera`'s pose and field of view at `seconds` on the same clock, unless the last
    // key is less than kRecordInterval before it.
    void add(const Camera& camera, double seconds);
    // The path so far, in the text format.
    std::string text() const { return keys_.str(); }
    int keys() const { return count_; }
    // Ends the path and writes it whole to `path` (two keys at least); says what it did.
    std::string stop(const std::filesystem::path& path);
    bool recording() const { return recording_; }

private:
    std::ostringstream keys_;
    double started_ = 0.0, last_ = 0.0;
    int count_ = 0;
    bool recording_ = false;
};

} // namespace vitrum::viewer
