#include "render/profiler.h"

namespace vitrum {

void FrameProfiler::beginFrame(bool enabled) {
    frameStart_ = std::chrono::steady_clock::now();
    enabled_ = enabled;
    views_.clear();
    queriesUsed_ = 0;
    if (enabled)
        glGetInteger64v(GL_TIMESTAMP, &gpuFrameStart_);
}

double FrameProfiler::millisecondsSinceFrameStart() const {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - frameStart_)
        .count();
}

std::size_t FrameProfiler::timestamp() {
    if (queriesUsed_ == queries_.size())
        queries_.emplace_back(GL_TIMESTAMP);
    glQueryCounter(queries_[queriesUsed_].id(), GL_TIMESTAMP);
    return queriesUsed_++;
}

void FrameProfiler::beginView(ViewProfile profile) {
    if (!enabled_)
        return;
    profile.cpuBegin = millisecondsSinceFrameStart();
    views_.push_back({std::move(profile), {timestamp(), 0, 0, 0}});
}

void FrameProfiler::mark(Step step) {
    if (!enabled_ || views_.empty())
        return;
    views_.back().queries[step] = timestamp();
    if (step == kEnd)
        views_.back().profile.cpuEnd = millisecondsSinceFrameStart();
}

FrameProfile FrameProfiler::read(double planMilliseconds, double submitEnd) const {
    FrameProfile profile;
    profile.planMilliseconds = planMilliseconds;
    profile.submitEnd = submitEnd;
    const auto gpuMilliseconds = [&](std::size_t query) {
        GLuint64 nanoseconds = 0;
        glGetQueryObjectui64v(queries_[query].id(), GL_QUERY_RESULT, &nanoseconds);
        return (static_cast<double>(nanoseconds) - static_cast<double>(gpuFrameStart_)) * 1e-6;
    };
    for (const ViewRecord& record : views_) {
        ViewProfile view = record.profile;
        view.gpuBegin = gpuMilliseconds(record.queries[kBegin]);
        view.gpuCleared = gpuMilliseconds(record.queries[kCleared]);
        view.gpuPortalsEnd = gpuMilliseconds(record.queries[kPortalsDrawn]);
        view.gpuEnd = gpuMilliseconds(record.queries[kEnd]);
        profile.views.push_back(std::move(view));
    }
    return profile;
}

} // namespace vitrum
