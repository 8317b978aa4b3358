// What a frame is rendered with: size, anti-aliasing and the portal settings. Per-portal
// settings in a scene (Instance::portalSettings) override the global ones here.
#pragma once

#include "vitrum/error.h"
#include "vitrum/scene.h"

#include <optional>

namespace vitrum {

// How a portal image is mapped onto the portal: exact projective texturing, or the paper's
// grid of texture coordinates computed at (N + 1)² points and interpolated linearly.
struct Mapping {
    enum class Kind { Projective, Grid } kind = Kind::Projective;
    int gridSize = 1; // N, for Kind::Grid
};

struct RenderSettings {
    int width = 1280;
    int height = 720;
    int msaaSamples = 0; // 0: one sample a pixel, at its centre (SCENES.md's convention)

    RefractionMode refraction = RefractionMode::Vertex; // exact; see README "Portals"
    Mapping mapping;
    int portalResolution = 256;         // N for the N × N image of each portal view
    int maxDepth = 6;                   // portal views along one path, at most
    int maxViews = 128;                 // portal views in one frame, at most (breadth first)
    std::optional<FresnelMode> fresnel; // overrides the scene's extras.vitrum.fresnel
    // Vertex mode: reflections seen inside a warped view (total internal reflection at a
    // volume's face, a mirror) warped exactly too, as one more (reflecting) plane of the view's
    // chain, instead of `axis` from the approximate camera. Off by default: exact where the
    // chain has a path, but a face the reflection shows only a sliver of loses that sliver
    // (its vertices have no path and are clipped; see README "Portals").
    bool warpReflections = false;
    bool keepViewImages = false; // read back every portal view (slow; for debugging)
    // Also draw, for each pixel, the world point its primary path ends on and whether it came
    // through a portal (Renderer::readPoints; for the geometric error metric). Needs MSAA off.
    bool writePoints = false;
    // Time every view with GPU timestamps and CPU timers (Renderer::lastProfile).
    bool profile = false;
};

// Where a value is refused, the message names it ("--portal-res 0: ...").
Status validate(const RenderSettings& settings);

} // namespace vitrum
