#include "vitrum/settings.h"

#include "vitrum/geometry.h"
#include "vitrum/limits.h"

#include <string>

namespace vitrum {

std::optional<SettingProblem> findProblem(const RenderSettings& s) {
    // GL limits are checked again when rendering; these are the bounds every GL has.
    constexpr int kMaxImage = kMaxImageSide;
    constexpr std::int64_t kMaxPortalPixels = std::int64_t{1} << 34; // 64 GiB of half floats
    const auto problem = [](const char* setting, const char* name, std::string value,
                            std::string reason) {
        return SettingProblem{setting, name, std::move(value), std::move(reason)};
    };
    if (s.width < 1 || s.height < 1 || s.width > kMaxImage || s.height > kMaxImage)
        return problem("size", "size", std::to_string(s.width) + "x" + std::to_string(s.height),
                       "width and height must be 1 to " + std::to_string(kMaxImage));
    if (s.msaaSamples < 0)
        return problem("msaaSamples", "MSAA", std::to_string(s.msaaSamples), "must be 0 or more");
    if (s.writePoints && s.msaaSamples > 0)
        return problem("msaaSamples", "MSAA", std::to_string(s.msaaSamples),
                       "world points and the portal mask are drawn one sample a pixel; use 0");
    if (s.portalResolution && (*s.portalResolution < 1 || *s.portalResolution > kMaxImage))
        return problem("portalResolution", "portal resolution", std::to_string(*s.portalResolution),
                       "must be 1 to " + std::to_string(kMaxImage));
    if (!(s.portalTexelsPerPixel >= 0.0625f && s.portalTexelsPerPixel <= 16.0f))
        return problem("portalTexelsPerPixel", "portal texels per pixel",
                       formatNumber(s.portalTexelsPerPixel), "must be 0.0625 to 16");
    if (s.maxPortalPixels < 1 || s.maxPortalPixels > kMaxPortalPixels)
        return problem("maxPortalPixels", "max portal pixels", std::to_string(s.maxPortalPixels),
                       "must be 1 to " + std::to_string(kMaxPortalPixels) +
                           " (for no portal views: max views 0)");
    if (!(s.vertexMinWorth >= 0.0f && s.vertexMinWorth <= 1.0f))
        return problem("vertexMinWorth", "vertex min worth", formatNumber(s.vertexMinWorth),
                       "must be 0 to 1 (a share of the frame's pixels)");
    if (!(s.exactReflectionMinWorth >= 0.0f && s.exactReflectionMinWorth <= 1.0f))
        return problem("exactReflectionMinWorth", "exact reflection min worth",
                       formatNumber(s.exactReflectionMinWorth),
                       "must be 0 to 1 (a share of the frame's pixels)");
    if (!(s.cacheMaxErrorPixels >= 0.0f && s.cacheMaxErrorPixels <= 1000.0f))
        return problem("cacheMaxErrorPixels", "cache max error",
                       formatNumber(s.cacheMaxErrorPixels), "must be 0 to 1000 pixels");
    if (!(s.cacheMemoryMiB >= 1.0 && s.cacheMemoryMiB <= 65536.0))
        return problem("cacheMemoryMiB", "cache memory", formatNumber(s.cacheMemoryMiB),
                       "must be 1 to 65536 MiB");
    if (!(s.fadeSeconds >= 0.0f && s.fadeSeconds <= 60.0f))
        return problem("fadeSeconds", "fade", formatNumber(s.fadeSeconds),
                       "must be 0 to 60 seconds");
    if (!(s.portalRange > 0.0f))
        return problem("portalRange", "portal range", formatNumber(s.portalRange),
                       "must be above 0 metres");
    if (s.maxDepth < 0 || s.maxDepth > 64)
        return problem("maxDepth", "max depth", std::to_string(s.maxDepth), "must be 0 to 64");
    if (s.textureUnits < 0 || s.textureUnits > kMaxTextureUnitsSetting)
        return problem("textureUnits", "texture units", std::to_string(s.textureUnits),
                       "must be 1 to " + std::to_string(kMaxTextureUnitsSetting) +
                           ", or 0 for all this GL has");
    if (s.maxViews < 0 || s.maxViews > 100000)
        return problem("maxViews", "max views", std::to_string(s.maxViews), "must be 0 to 100000");
    if (s.mapping.kind == Mapping::Kind::Grid &&
        (s.mapping.gridSize < 1 || s.mapping.gridSize > 64))
        return problem("mapping", "mapping", "grid:" + std::to_string(s.mapping.gridSize),
                       "N must be 1 to 64");
    return std::nullopt;
}

Status validate(const RenderSettings& s) {
    if (const std::optional<SettingProblem> problem = findProblem(s))
        return Error{describe(*problem)};
    return {};
}

} // namespace vitrum
