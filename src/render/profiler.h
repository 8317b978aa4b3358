// Frame profiling (RenderSettings::profile): CPU timers and GPU timestamp queries, reused frame
// after frame, around the steps of each view; read back by Renderer::lastProfile.
#pragma once

#include "gl/handles.h"
#include "vitrum/renderer.h"

#include <chrono>
#include <cstddef>
#include <vector>

namespace vitrum {

class FrameProfiler {
public:
    // Steps of a view, each marked by a GPU timestamp when it is reached.
    enum Step { kBegin, kCleared, kPortalsDrawn, kEnd };

    // Starts a frame's clock; with `enabled`, also the GPU's, read at the same moment so that
    // GPU timestamps land on the CPU's time line.
    void beginFrame(bool enabled);
    double millisecondsSinceFrameStart() const;

    // Starts a view's record (its CPU start and first timestamp); a no-op when not enabled.
    void beginView(ViewProfile profile);
    // Marks the current view's step (kCleared, kPortalsDrawn; kEnd also stops its CPU timer).
    void mark(Step step);

    // The frame's profile: waits for the GPU's timestamps.
    FrameProfile read(double planMilliseconds, double submitEnd) const;

private:
    struct ViewRecord {
        ViewProfile profile;
        std::size_t queries[4] = {}; // [Step]: indices in queries_
    };
    std::size_t timestamp();

    bool enabled_ = false;
    std::chrono::steady_clock::time_point frameStart_;
    GLint64 gpuFrameStart_ = 0; // GPU clock at frameStart_, nanoseconds
    std::vector<gl::Query> queries_;
    std::size_t queriesUsed_ = 0;
    std::vector<ViewRecord> views_;
};

} // namespace vitrum
