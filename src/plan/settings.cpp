#include "vitrum/settings.h"

#include <string>

namespace vitrum {

Status validate(const RenderSettings& s) {
    // GL limits are checked again when rendering; these are the bounds every GL has.
    constexpr int kMaxImage = 16384;
    if (s.width < 1 || s.height < 1 || s.width > kMaxImage || s.height > kMaxImage)
        return Error{"size " + std::to_string(s.width) + "x" + std::to_string(s.height) +
                     ": width and height must be 1 to " + std::to_string(kMaxImage)};
    if (s.msaaSamples < 0)
        return Error{"MSAA " + std::to_string(s.msaaSamples) + ": must be 0 or more"};
    if (s.writePoints && s.msaaSamples > 0)
        return Error{"MSAA " + std::to_string(s.msaaSamples) +
                     ": world points and the portal mask are drawn one sample a pixel; use 0"};
    if (s.portalResolution < 1 || s.portalResolution > kMaxImage)
        return Error{"portal resolution " + std::to_string(s.portalResolution) + ": must be 1 to " +
                     std::to_string(kMaxImage)};
    if (s.maxDepth < 0 || s.maxDepth > 64)
        return Error{"max depth " + std::to_string(s.maxDepth) + ": must be 0 to 64"};
    if (s.maxViews < 0)
        return Error{"max views " + std::to_string(s.maxViews) + ": must be 0 or more"};
    if (s.mapping.kind == Mapping::Kind::Grid &&
        (s.mapping.gridSize < 1 || s.mapping.gridSize > 64))
        return Error{"mapping grid:" + std::to_string(s.mapping.gridSize) + ": N must be 1 to 64"};
    return {};
}

} // namespace vitrum
