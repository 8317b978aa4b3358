// The reference ray tracer (Embree): the scene by SCENES.md's rules with exact per-pixel mirror
// and Snell rays, so that the rasterizer's portal approximations can be measured against it.
// It follows the rasterizer's bookkeeping (camera, pixel centres, shading formulas, culling,
// Fresnel, the depth limit, mipmapped textures: glGenerateMipmap's pyramid, GL's filters, a
// level of detail from a ray cone), so that differences between the two are of method only.
#pragma once

#include "vitrum/error.h"
#include "vitrum/image.h"
#include "vitrum/scene.h"
#include "vitrum/settings.h"

#include <cstdint>
#include <functional>
#include <optional>

namespace vitrum {

struct TraceSettings {
    int width = 1280;
    int height = 720;
    // Rays a pixel: N = k² on a jittered k × k grid, any other N in N jittered rows; 1 is the
    // pixel's centre exactly (SCENES.md's convention, the rasterizer without MSAA).
    int samplesPerPixel = 1;
    // Mirror and glass bounces along one path, at most; a ray beyond them sees black (as a
    // rasterizer view at RenderSettings::maxDepth does).
    int maxDepth = 16;
    std::optional<FresnelMode> fresnel; // overrides the scene's extras.vitrum.fresnel
    int threads = 0;                    // 0: all cores
};

// A trace setting out of range (as for RenderSettings: vitrum/settings.h), or none.
std::optional<SettingProblem> findProblem(const TraceSettings& settings);

struct TraceResult {
    LinearImage colour; // linear RGB, alpha 1, row 0 at the top
    // 255 (RGB, alpha 255) where the pixel centre's ray first sees a mirror or glass surface,
    // 0 elsewhere.
    Image8 mask;
    // Where each pixel centre's primary path ends on an opaque (lit or unlit) surface: through
    // mirrors by reflection, through glass by refraction (straight through thin glass) or by
    // reflection under total internal reflection. NaN where it escapes, meets the back of a
    // mirror or reaches the depth limit.
    PointImage points;
    std::uint64_t rays = 0; // every ray traced, primary and secondary
};

// Traces one frame seen by `camera` (which need not belong to `scene`; the scene must be
// finalized, with its portals). `progress` is called from the worker threads, one call at a
// time, each time a row is finished. Fails with a message, never aborts, on settings out of
// range (findProblem: "samples per pixel 0: must be 1 to 65536"), on Embree errors, and in a
// build without the tracer (VITRUM_WITH_TRACER=OFF).
Result<TraceResult> traceFrame(const Scene& scene, const Camera& camera,
                               const TraceSettings& settings,
                               const std::function<void(int rowsDone, int rows)>& progress = {});

} // namespace vitrum
