// Trace settings' ranges: in a file of their own, so that a build without the tracer
// (no_tracer.cpp) refuses the same values before saying it cannot trace.
#include "vitrum/tracer.h"

#include "vitrum/limits.h"

#include <string>

namespace vitrum {

std::optional<SettingProblem> findProblem(const TraceSettings& s) {
    if (s.width < 1 || s.height < 1 || s.width > kMaxImageSide || s.height > kMaxImageSide)
        return SettingProblem{"size", "size",
                              std::to_string(s.width) + "x" + std::to_string(s.height),
                              "width and height must be 1 to " + std::to_string(kMaxImageSide)};
    if (s.samplesPerPixel < 1 || s.samplesPerPixel > 65536)
        return SettingProblem{"samplesPerPixel", "samples per pixel",
                              std::to_string(s.samplesPerPixel), "must be 1 to 65536"};
    if (s.maxDepth < 0 || s.maxDepth > 64)
        return SettingProblem{"maxDepth", "max depth", std::to_string(s.maxDepth),
                              "must be 0 to 64"};
    if (s.threads < 0 || s.threads > 1024)
        return SettingProblem{"threads", "threads", std::to_string(s.threads),
                              "must be 0 (all cores) to 1024"};
    return std::nullopt;
}

} // namespace vitrum
