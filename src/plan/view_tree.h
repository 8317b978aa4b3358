// The plan step (../shared/DESIGN.md): from the scene, the observer and the settings, the tree
// of views one frame renders. Pure CPU; the renderer executes it.
#pragma once

#include "math/portal_math.h"
#include "vitrum/limits.h"
#include "vitrum/settings.h"

#include <glm/glm.hpp>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace vitrum {

enum class ViewKind { Root, Reflection, Refraction };
const char* toString(ViewKind kind);

// Why a portal drawn in a view has no child view (or fewer than it could have).
enum class StopReason {
    None,
    BackFacing,              // a mirror seen from behind: drawn black
    OutOfView,               // outside the view's frustum or behind its clip plane
    DepthLimit,              // the path reached RenderSettings::maxDepth: sees black
    TooSmall,                // covers fewer than kMinPortalPixels of its view's image
    Faint,                   // the path's weight fell below 1/255
    TotalInternalReflection, // no refracted ray: the portal reflects instead
    Budget,                  // RenderSettings::maxViews reached by more valuable views
    PixelBudget,             // RenderSettings::maxPortalPixels spent on more valuable views
    OutOfRange,              // farther than its range (RenderSettings::portalRange)
    // In a view under an exact reflection (View::coverage), a child that could only be made
    // approximately: left to the fallback of that reflection, which makes it so itself.
    LeftToFallback,
};
const char* toString(StopReason reason);

// Portals covering less than this many pixels of the final image get no child view.
constexpr float kMinPortalPixels = 4.0f;

// One portal as a view draws it: which child views its layers sample.
struct PortalDraw {
    int portal = -1;     // index into Scene::portals
    int reflection = -1; // index of the reflection view in ViewTree::views, or -1
    int refraction = -1; // index of the refraction view, or -1
    // With a warped (exact) reflection view: the reflection as the approximate camera sees it
    // (View::approxView, or in a view warped by one plane that camera turned about the
    // reflection's own middle: localApproxView in view_tree.cpp), shown where the exact view's
    // image has nothing (a chain with no path to what lies there, or only the background,
    // View::coverage); -1 otherwise.
    int reflectionFallback = -1;
    float nNear = 1.0f; // index on the viewer's side of the portal
    float nFar = 1.0f;  // index on the far side (the material's for thin glass: Fresnel only)
    StopReason stop = StopReason::None;
    float coverage = 0.0f; // pixels of the final image it covers (estimated below the root)
};

struct View {
    int parent = -1;
    int portal = -1; // the portal it is seen through; -1 for the root
    ViewKind kind = ViewKind::Root;
    RefractionMode mode = RefractionMode::None; // refraction views
    int depth = 0;
    // World to eye, including every portal transform along the path from the root (mirror
    // matrices, refraction motions, apparent-depth scales).
    glm::mat4 view{1.0f};
    glm::mat4 projection{1.0f};
    // World-space half-space kept when drawing: dot(clipPlane, (x, 1)) >= 0; the portal's
    // plane for portal views, everything for the root.
    glm::vec4 clipPlane{0.0f, 0.0f, 0.0f, 1.0f};
    bool mirrored = false; // an odd number of reflections: front faces wind clockwise
    int volume = -1;       // the glass volume (instance index) the eye is in, -1 for air
    int seenThrough = -1;  // a volume this view sees straight past (mode none), or -1
    float medium = 1.0f;   // that volume's index of refraction, or 1
    int width = 0;
    int height = 0;
    float weight = 1.0f; // product of tints and Fresnel factors along the path
    // What the view is worth: the final-image pixels its portal covers (through the views
    // above it) times its weight; the root's is its pixel count. The budgets go to the most
    // valuable views first.
    float worth = 0.0f;
    // What the budgets rank it by: its worth, but less for an exact reflection beside its
    // fallback and for what lies under a fallback (kExactPriority, kUnderFallbackPriority),
    // never more than its parent's.
    float priority = 0.0f;
    glm::vec3 eye{0.0f}; // the (virtual) eye in world space
    // Final-image pixels one pixel of this view's image stands for (area ratio; 1 for the
    // root), so that a deep view's portals are judged by their size on screen.
    float pixelScale = 1.0f;
    // The rectangle of the portal's plane bounding the part of it this view's image shows,
    // from `gridOrigin` along `gridU` and `gridV` (world space, metres): where the paper's grid
    // mapping lays its grid, so that every grid point lies in front of this view's eye.
    glm::vec3 gridOrigin{0.0f};
    glm::vec3 gridU{0.0f};
    glm::vec3 gridV{0.0f};
    // Vertex mode (RefractionMode::Vertex): the interfaces between this view's eye and what it
    // draws, parallel or a chain of planes of their own (a box's top, then a side face; with
    // RenderSettings::warpReflections also reflecting planes). The view keeps its parent's eye
    // and view matrix; each vertex behind the interfaces is drawn where exact refraction shows
    // it (refractedPath), or clipped where a chain has no path to it. count 0: no warp. A
    // parent samples a warped child's image at the warped position of its own surface points
    // (the same eye sees both, so the mapping is exact).
    WarpInterfaces warp;
    // The camera an `axis` view would have in this place of the tree; in a warped view, the
    // children that cannot be made from the real eye (reflections unless warpReflections;
    // refractions past 4 planes or in other modes) are made from it, as `axis` would (a
    // reflection in a view warped by one plane from it turned about the reflection's own
    // middle, localApproxView in view_tree.cpp). Elsewhere the view's own camera.
    glm::mat4 approxView{1.0f};
    glm::vec3 approxEye{0.0f};
    // A warped reflection with a fallback (PortalDraw::reflectionFallback), or a view under
    // one: its image's alpha is the share of each texel that shows something (0 where a chain
    // had no path), colour premultiplied by it, so that the fallback fills the rest.
    bool coverage = false;
    // The fallback of an exact reflection (PortalDraw::reflectionFallback), or a view under
    // one: shown only where the exact view has nothing.
    bool fallback = false;
    std::vector<int> children;
    std::vector<PortalDraw> portals; // portals drawn specially here; other glass is hidden
};

// How the budgets were spent, and where they cut.
struct PlanBudget {
    std::int64_t portalPixels = 0; // over every portal view's image
    float imageScale = 1.0f; // adaptive images' sides over their size without the pixel budget
    int cutByViews = 0;      // candidates cut by RenderSettings::maxViews
    int cutByPixels = 0;     // by RenderSettings::maxPortalPixels
    // View::priority (the worth, but for an exact reflection and under a fallback):
    float lowestPriority = 0.0f;     // of the views made (0 with none)
    float highestCutPriority = 0.0f; // of the candidates cut (0 with none)
};

struct ViewTree {
    // views[0] is the root; every view comes after its parent, in the order the budgets
    // took them (most valuable first).
    std::vector<View> views;
    PlanBudget budget;
};

// A view's image size in final-image pixels: its texels along each axis times the final-image
// pixels one texel stands for (the square root of View::pixelScale, an area ratio). Vertex
// mode's tessellation bounds its error in these pixels, so that an image drawn at 2 texels a
// pixel is not tessellated four times as finely as the screen needs.
inline glm::vec2 finalImageSize(const View& view) {
    return glm::vec2(static_cast<float>(view.width), static_cast<float>(view.height)) *
           std::sqrt(view.pixelScale);
}

// The largest portal image side the planner gives an adaptive view when the caller does not
// know the GL's (the renderer passes GL_MAX_TEXTURE_SIZE).
constexpr int kDefaultMaxImageSide = kMaxImageSide;

// Plans one frame. Never recurses endlessly: depth, weight, size and the budgets bound it.
ViewTree planViews(const Scene& scene, const Camera& camera, const RenderSettings& settings,
                   int maxImageSide = kDefaultMaxImageSide);

// The root camera's view and projection for a width × height image (glTF's infinite
// projection made finite just beyond the scene).
glm::mat4 cameraView(const Camera& camera);
glm::mat4 cameraProjection(const Scene& scene, const Camera& camera, int width, int height);

// A readable dump of the tree, one view a line, for `vitrum info --views`.
std::string describe(const ViewTree& tree, const Scene& scene);

} // namespace vitrum
