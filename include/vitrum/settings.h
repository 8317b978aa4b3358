// What a frame is rendered with: size, anti-aliasing and the portal settings. Per-portal
// settings in a scene (Instance::portalSettings) override the global ones here.
#pragma once

#include "vitrum/error.h"
#include "vitrum/scene.h"

#include <cstdint>
#include <limits>
#include <optional>

namespace vitrum {

// How a portal image is mapped onto the portal: exact projective texturing, or the paper's
// grid of texture coordinates computed at (N + 1)² points and interpolated linearly.
struct Mapping {
    enum class Kind { Projective, Grid } kind = Kind::Projective;
    int gridSize = 1; // N, for Kind::Grid
};

// RenderSettings::maxPortalPixels by default: four 1920 × 1080 frames.
constexpr std::int64_t kDefaultMaxPortalPixels = 4 * 1920 * 1080;

// RenderSettings::exactReflectionMinWorth by default: a hundredth of the frame. An exact
// reflection costs its chain's solution at every tessellated vertex, on llvmpipe's calling
// thread, and its composition beside its fallback. From a hundredth, the glass cube's inner
// reflections in the accuracy report (worth 1 to 3 %) are exact, and all of its 23 views are
// within a pixel (docs/ACCURACY.md); from three hundredths the cube across its corner is
// 1.67 px off. Three hundredths until vertex mode was tessellated by its bend (16 px segments);
// since then a hundredth costs about what three did before: the walk-through's median frame
// 0.86 of it, its p95 1.08, the glass cube's views 1.06 and 1.07 (BENCHMARKS.md, "A/B: vertex
// mode tessellated by its bend, and exact reflections from a hundredth").
constexpr float kDefaultExactReflectionMinWorth = 0.01f;

// RenderSettings::vertexMinWorth by default: two thousandths of the frame. Against the
// tracer, the views worth less were no better warped than in `axis` mode (bench/accuracy.py:
// no view worse by more than 0.21 dB or 0.05 px, slab-60 0.79 dB and 0.22 px better), and the
// default room's chain view seen in the cube's inner reflection, worth 0.0012, cost 13 ms of
// its 65 ms frame (BENCHMARKS.md, "vertex mode from two thousandths").
constexpr float kDefaultVertexMinWorth = 2e-3f;

struct RenderSettings {
    int width = 1280;
    int height = 720;
    int msaaSamples = 0; // 0: one sample a pixel, at its centre (SCENES.md's convention)

    RefractionMode refraction = RefractionMode::Vertex; // exact; see README "Portals"
    // With RefractionMode::Vertex (globally, not set per portal): refraction views worth less
    // than this share of the frame's pixels (View::worth) are made in `axis` mode, which costs
    // a fraction of vertex mode's tessellation; 0 gives every view vertex mode.
    float vertexMinWorth = kDefaultVertexMinWorth;
    Mapping mapping;
    // Portal images: N × N for every portal view when set; when empty (the default) adaptive:
    // as many texels as the portal covers pixels of the final image (times
    // portalTexelsPerPixel along each axis), in the shape of the view's frustum. A portal's
    // own extras.vitrum.resolution overrides both.
    std::optional<int> portalResolution;
    float portalTexelsPerPixel = 2.0f;
    int maxDepth = 6;   // portal views along one path, at most
    int maxViews = 128; // portal views in one frame, at most: the most valuable are made first
    // Pixels of all portal images of a frame together, at most: spent on the most valuable
    // views first; an adaptive image that does not fit what is left is made smaller.
    std::int64_t maxPortalPixels = kDefaultMaxPortalPixels;
    std::optional<FresnelMode> fresnel; // overrides the scene's extras.vitrum.fresnel
    // Vertex mode: reflections seen inside a warped view (total internal reflection at a
    // volume's face, a mirror) and worth exactReflectionMinWorth warped exactly too, as one more
    // (reflecting) plane of the view's chain, with the `axis` reflection from the approximate
    // camera beside it as a fallback for the pixels the chain has no path to (see README
    // "Portals"). False: the `axis` reflection alone.
    bool warpReflections = true;
    // The share of the frame's pixels (View::worth) a reflection inside a warped view must be
    // worth to be made exactly (with warpReflections); 0 for every one.
    float exactReflectionMinWorth = kDefaultExactReflectionMinWorth;
    // Section 5's image cache: portal images are kept with the camera they were drawn with, and
    // a view whose fresh image would differ from a kept one by at most cacheMaxErrorPixels on
    // the final image (see README "Image cache") is not drawn again: the kept one, and all it
    // shows, stands for it. Least recently used images go first beyond cacheMemoryMiB.
    bool cache = false;
    float cacheMaxErrorPixels = 0.5f;
    double cacheMemoryMiB = 64.0;
    // What a path cut by a limit (depth, view or pixel budget) shows. Black, as SCENES.md says
    // of the depth limit and comparisons with the tracer need: glass seen from air whose views
    // a budget cuts is not drawn, so what lies behind it shows through, unbent (SCENES.md gives
    // black to the depth limit alone), and other cut paths see black. Nearest, the same but a
    // face inside a glass volume whose view a budget cuts shows another view of the same face
    // and kind drawn that frame at the same depth, from the nearest eye, where there is one
    // (frames that keep no images: not with `cache`); less black, but the stand-in's points
    // are not the path's (README "Recursion"). LatestImage: that portal's latest image from
    // the cache (kept whether or not `cache` reuses images), as three.js's Reflector does.
    enum class CutFallback { Black, LatestImage, Nearest } cutFallback = CutFallback::Black;
    // Section 5's maximum range: a portal farther than this (metres, from the eye of the view
    // that sees it; a portal's own extras.vitrum.range wins) gets no view of its own and shows
    // that portal's latest kept image, or is not drawn at all, so that what lies behind glass
    // shows through without bending (so does glass with no image kept yet; a mirror without
    // an image is black).
    float portalRange = std::numeric_limits<float>::infinity();
    // When a kept image (a cache hit, a fallback) gives way to a fresh one, the portal mixes
    // the kept one in, its weight falling from 1 to 0 over this many seconds of `time`. Under
    // the transparent range fallback, glass leaving its range fades out over its latest
    // image, and glass coming into range fades in, over as long.
    float fadeSeconds = 0.25f;
    // The frame's time in seconds, for fades (a camera path's time, say); NaN: the renderer's
    // steady clock.
    double time = std::numeric_limits<double>::quiet_NaN();
    enum class RangeFallback {
        LatestImage,
        Transparent
    } rangeFallback = RangeFallback::LatestImage;
    // The texture units one pass of a material's layer expression may bind (the paper's k,
    // Eq. 1): an expression that needs more is split into passes joined by blending (README
    // "Layer expressions"). 0: what this GL has beside vitrum's own ten units
    // (GL_MAX_TEXTURE_IMAGE_UNITS − 10: 22 on Mesa's llvmpipe and on NVIDIA, which have 32).
    int textureUnits = 0;
    bool keepViewImages = false; // read back every portal view (slow; for debugging)
    // Also draw, for each pixel, the world point its primary path ends on and whether it came
    // through a portal (Renderer::readPoints; for the geometric error metric). Needs MSAA off.
    bool writePoints = false;
    // Time every view with GPU timestamps and CPU timers (Renderer::lastProfile).
    bool profile = false;
};

// RenderSettings::textureUnits at most (renderFrame also checks this GL's own limit).
inline constexpr int kMaxTextureUnitsSetting = 256;

// The first setting out of the range vitrum accepts on any GL (renderFrame also checks this
// GL's limits), as a SettingProblem (vitrum/error.h), or none.
std::optional<SettingProblem> findProblem(const RenderSettings& settings);

// findProblem as an error, described.
Status validate(const RenderSettings& settings);

} // namespace vitrum
