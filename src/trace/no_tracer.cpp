// traceFrame in a build without the reference tracer (VITRUM_WITH_TRACER=OFF).
#include "vitrum/tracer.h"

namespace vitrum {

Result<TraceResult> traceFrame(const Scene&, const Camera&, const TraceSettings&,
                               const std::function<void(int, int)>&) {
    return Error{"this vitrum was built without the reference tracer (VITRUM_WITH_TRACER=OFF; "
                 "it needs Embree)"};
}

} // namespace vitrum
