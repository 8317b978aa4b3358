// traceFrame in a build without the reference tracer (VITRUM_WITH_TRACER=OFF).
#include "vitrum/tracer.h"

namespace vitrum {

Result<TraceResult> traceFrame(const Scene&, const Camera&, const TraceSettings& settings,
                               const std::function<void(int, int)>&) {
    if (const std::optional<SettingProblem> problem = findProblem(settings))
        return Error{describe(*problem)};
    return Error{"this vitrum was built without the reference tracer (VITRUM_WITH_TRACER=OFF; "
                 "it needs Embree)"};
}

} // namespace vitrum
