#include "plan/view_tree.h"

#include "math/camera_math.h"
#include "math/portal_math.h"
#include "scene/media.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <queue>

namespace vitrum {

const char* toString(ViewKind kind) {
    switch (kind) {
    case ViewKind::Root: return "root";
    case ViewKind::Reflection: return "reflection";
    case ViewKind::Refraction: return "refraction";
    }
    return "?";
}

const char* toString(StopReason reason) {
    switch (reason) {
    case StopReason::None: return "";
    case StopReason::BackFacing: return "back-facing";
    case StopReason::OutOfView: return "out of view";
    case StopReason::DepthLimit: return "depth limit";
    case StopReason::TooSmall: return "too small";
    case StopReason::Faint: return "faint";
    case StopReason::TotalInternalReflection: return "total internal reflection";
    case StopReason::Budget: return "view budget";
    case StopReason::PixelBudget: return "pixel budget";
    case StopReason::OutOfRange: return "out of range";
    case StopReason::LeftToFallback: return "left to the fallback";
    }
    return "?";
}

glm::mat4 cameraView(const Camera& camera) { return glm::inverse(rigidPart(camera.world)); }

glm::mat4 cameraProjection(const Scene& scene, const Camera& camera, int width, int height) {
    std::optional<float> zfar = camera.zfar;
    if (!zfar) {
        const Bounds b = scene.bounds();
        zfar = b.empty() ? 1000.0f
                         : 2.0f * (glm::length(b.center() - camera.position()) + b.extent()) +
                               camera.znear;
    }
    return perspectiveProjection(camera.yfov, static_cast<float>(width) / height, camera.znear,
                                 zfar);
}

namespace {

// Puts `plane` after the chain's last interface with a normal of its own: from then on the
// chain is no longer one parallel stack, so each interface keeps its normal explicitly.
void appendOwnPlane(WarpInterfaces& w, const Plane& plane) {
    if (w.parallel)
        for (int i = 0; i < w.count; ++i)
            w.normals[i] = w.normal;
    w.parallel = false;
    w.normals[w.count] = plane.normal;
    w.offsets[w.count] = plane.d;
}

constexpr float kFaintWeight = 1.0f / 255.0f;

// The budgets' rank of an exact reflection beside its fallback, and of the views under a
// fallback, as shares of their worth: each shows only part of what it covers (the fallback
// where the exact view has nothing; the exact view where its chain has paths). Against the
// tracer (bench/accuracy.py at the default 128 views), halving both did best: the glass
// cylinder's 24 faces no longer leave views under the fallbacks, and so pixels, black.
constexpr float kExactPriority = 0.5f;
constexpr float kUnderFallbackPriority = 0.5f;

// The point of a convex polygon lying in `plane` nearest to `p`: p's foot on the plane where
// that lies inside, else the nearest point of an edge. The polygon has a point.
glm::vec3 nearestPointOfPolygon(const glm::vec3& p, const std::vector<glm::vec3>& polygon,
                                const Plane& plane) {
    const glm::vec3 foot = p - plane.signedDistance(p) * plane.normal;
    bool inside = polygon.size() >= 3;
    // The foot is inside when it lies on the inner side of every edge, for either winding.
    const float winding =
        inside
            ? glm::dot(glm::cross(polygon[1] - polygon[0], polygon[2] - polygon[0]), plane.normal)
            : 0.0f;
    float nearest = std::numeric_limits<float>::max();
    glm::vec3 best = polygon.front();
    for (size_t i = 0; i < polygon.size(); ++i) {
        const glm::vec3& a = polygon[i];
        const glm::vec3& b = polygon[(i + 1) % polygon.size()];
        const float side = glm::dot(glm::cross(b - a, foot - a), plane.normal);
        inside = inside && side * winding >= 0.0f;
        const glm::vec3 ab = b - a;
        const float t =
            glm::clamp(glm::dot(p - a, ab) / std::max(glm::dot(ab, ab), 1e-30f), 0.0f, 1.0f);
        const glm::vec3 onEdge = a + t * ab;
        if (const float distance = glm::distance(p, onEdge); distance < nearest) {
            nearest = distance;
            best = onEdge;
        }
    }
    return inside ? foot : best;
}

// Metres from `p` to the nearest point of a convex polygon lying in `plane` (none: infinitely
// far).
float distanceToPolygon(const glm::vec3& p, const std::vector<glm::vec3>& polygon,
                        const Plane& plane) {
    return polygon.empty() ? std::numeric_limits<float>::max()
                           : glm::distance(p, nearestPointOfPolygon(p, polygon, plane));
}

float maxComponent(const glm::vec3& v) { return std::max({v.x, v.y, v.z}); }

// A reflection's candidate in a warped view: the only one, or one of the pair of an exact
// (warped) reflection and the approximate one that fills where the exact one shows nothing.
enum class SlotRole { Only, Fallback, Exact };

// Where a candidate view goes: a layer of the parent's draw number `draw`.
struct Slot {
    int parent = -1;
    size_t draw = 0;
    ViewKind kind = ViewKind::Reflection;
    SlotRole role = SlotRole::Only;
};

// A view that could be made: complete but for its size, waiting for the budgets.
struct Candidate {
    Slot slot;
    View view;
    int fixedSide = 0;          // texels a side when fixed (per portal or settings), else 0
    float aspect = 1.0f;        // its frustum's width over height
    float portalPixels = 0.0f;  // final-image pixels the portal covers where it is seen
    float imageFraction = 1.0f; // the share of its frustum's rectangle the portal covers
    std::uint64_t order = 0;    // when it was made
};

constexpr int kAdaptiveStep = 16;
constexpr int kMinAdaptiveSide = 16;

// A view's image is blended into the final pixels at its path's weight, so its resampling
// error reaches them that many times smaller: below kFullDensityWeight an adaptive image's
// texels per pixel fall with the weight (along each axis), to kLeastDensity of
// portalTexelsPerPixel at the least.
constexpr float kFullDensityWeight = 0.5f;
constexpr float kLeastDensity = 0.25f;

float densityForWeight(float weight) {
    return std::clamp(weight / kFullDensityWeight, kLeastDensity, 1.0f);
}

class Planner {
public:
    Planner(const Scene& scene, const RenderSettings& settings, int maxImageSide)
        : scene_(scene), settings_(settings), bounds_(scene.bounds()),
          clipOffset_(std::max(1e-5f * bounds_.extent(), 1e-5f)),
          maxImageSide_(std::max(maxImageSide, 1)) {}

    ViewTree plan(const Camera& camera) {
        View root;
        root.view = cameraView(camera);
        root.projection = cameraProjection(scene_, camera, settings_.width, settings_.height);
        root.width = settings_.width;
        root.height = settings_.height;
        root.eye = camera.position();
        root.approxView = root.view;
        root.approxEye = root.eye;
        const Medium medium = enclosingMedium(scene_, root.eye);
        root.volume = medium.volume;
        root.medium = medium.ior;
        root.worth = static_cast<float>(root.width) * static_cast<float>(root.height);
        root.priority = root.worth;
        tree_.views.push_back(root);
        // The most valuable candidate first, so that the budgets cut the least visible views.
        expand(0);
        while (!candidates_.empty()) {
            Candidate candidate = candidates_.top();
            candidates_.pop();
            accept(std::move(candidate));
        }
        fitImagesToThePixelBudget();
        return std::move(tree_);
    }

private:
    FresnelMode fresnelMode() const { return settings_.fresnel.value_or(scene_.settings.fresnel); }

    float fresnel(float cosIncident, float nNear, float nFar) const {
        return fresnelReflectance(fresnelMode(), cosIncident, nNear, nFar);
    }

    void expand(int index) {
        // Copies: tree_.views grows below.
        const View view = tree_.views[index];
        const glm::mat4 viewProjection = view.projection * view.view;
        const std::vector<glm::vec4> frustum = frustumPlanes(viewProjection);
        std::vector<PortalDraw> draws;
        for (size_t p = 0; p < scene_.portals.size(); ++p) {
            if (static_cast<int>(p) == view.portal)
                continue; // never rendered into its own image
            const Portal& portal = scene_.portals[p];
            // Inside a volume everything is seen through the volume's own faces; a view that
            // passes a volume unbent sees none of them.
            if ((view.volume >= 0 && portal.instance != view.volume) ||
                portal.instance == view.seenThrough)
                continue;
            const float side = portal.plane.signedDistance(view.eye);
            PortalDraw draw;
            draw.portal = static_cast<int>(p);
            if (portal.kind == PortalKind::Glass) {
                const bool inside = portal.volume && view.volume == portal.instance;
                // A volume's faces are entered from outside and left from inside; the faces
                // turned the other way are hidden behind them and not drawn.
                if (portal.volume && (inside ? side >= 0.0f : side <= 0.0f))
                    continue;
                const float ior = scene_.materials[portal.material].ior;
                draw.nNear = inside ? portal.ior : 1.0f;
                draw.nFar = inside ? 1.0f : (portal.volume ? portal.ior : ior);
            } else if (side <= 0.0f) {
                draw.stop = StopReason::BackFacing;
                draws.push_back(draw);
                continue;
            }
            // `visible`: the portal's part on the kept side, where it is (and in the frustum,
            // unless the view is warped); `shown`: that part where the view draws it (warped
            // in a vertex-mode view, then clipped to the frustum).
            std::vector<glm::vec3> visible = clipPolygon(portal.outline, view.clipPlane);
            std::vector<glm::vec3> shown;
            if (view.warp.count > 0) {
                shown = warpOutline(view, visible);
                for (const glm::vec4& plane : frustum)
                    shown = clipPolygon(shown, plane);
            } else {
                for (const glm::vec4& plane : frustum)
                    visible = clipPolygon(visible, plane);
                shown = visible;
            }
            if (visible.size() < 3 || shown.size() < 3) {
                draw.stop = StopReason::OutOfView;
                draws.push_back(draw);
                continue;
            }
            draw.coverage =
                view.pixelScale * projectedArea(shown, viewProjection, view.width, view.height);
            const float range = scene_.instances[portal.instance].portalSettings.range.value_or(
                settings_.portalRange);
            if (view.depth >= settings_.maxDepth)
                draw.stop = StopReason::DepthLimit;
            else if (distanceToPolygon(view.eye, visible, portal.plane) > range)
                draw.stop = StopReason::OutOfRange;
            else if (draw.coverage < kMinPortalPixels)
                draw.stop = StopReason::TooSmall;
            else
                addChildren(index, draws.size(), view, portal, visible, shown, draw);
            draws.push_back(draw);
        }
        tree_.views[index].portals = std::move(draws);
    }

    // The outline of a (clipped) portal polygon as a warped view draws it: each edge split in
    // kOutlineSteps and every point moved by the view's warp (edges bend under it), leaving out
    // points a chain has no path to (RefractedPath::exact; the polygon shrinks to about the
    // part of it the chain shows).
    static std::vector<glm::vec3> warpOutline(const View& view,
                                              const std::vector<glm::vec3>& polygon) {
        // A chain may show a thin sliver of a face (a box's back face in the total internal
        // reflection of a side face, seen through the front): sampled finer.
        const int kOutlineSteps = view.warp.parallel ? 8 : 32;
        constexpr int kBoundarySteps = 12; // bisections for where a chain's path starts or ends
        std::vector<glm::vec3> points;
        for (size_t i = 0; i < polygon.size(); ++i) {
            const glm::vec3& a = polygon[i];
            const glm::vec3& b = polygon[(i + 1) % polygon.size()];
            for (int k = 0; k < kOutlineSteps; ++k)
                points.push_back(a + (static_cast<float>(k) / kOutlineSteps) * (b - a));
        }
        std::vector<glm::vec3> out;
        for (size_t i = 0; i < points.size(); ++i) {
            const glm::vec3& a = points[i];
            const glm::vec3& b = points[(i + 1) % points.size()];
            const RefractedPath path = refractedPath(view.warp, view.eye, a);
            if (path.exact)
                out.push_back(path.warped);
            // Where the chain's path starts or ends between two samples: the last point with
            // one, by bisection.
            const bool next = refractedPath(view.warp, view.eye, b).exact;
            if (next != path.exact) {
                glm::vec3 with = path.exact ? a : b, without = path.exact ? b : a;
                glm::vec3 warped(0.0f);
                for (int step = 0; step < kBoundarySteps; ++step) {
                    const glm::vec3 middle = 0.5f * (with + without);
                    const RefractedPath m = refractedPath(view.warp, view.eye, middle);
                    if (m.exact) {
                        with = middle;
                        warped = m.warped;
                    } else {
                        without = middle;
                    }
                }
                if (warped != glm::vec3(0.0f))
                    out.push_back(warped);
            }
        }
        return out;
    }

    // The direction in which the light path seen at the drawn point `drawn` travels beyond
    // the view's interfaces (bent at each one in a warped view): the eye's ray refracted.
    static glm::vec3 bentDirection(const View& view, const glm::vec3& drawn) {
        glm::vec3 v = glm::normalize(drawn - view.eye);
        for (int i = 0; i < view.warp.count; ++i)
            if (view.warp.reflects(i))
                v = glm::reflect(v, view.warp.planeNormal(i));
            else if (const std::optional<glm::vec3> r =
                         refractDirection(v, view.warp.planeNormal(i),
                                          view.warp.indices[i] / view.warp.indices[i + 1]))
                v = *r;
        return v;
    }

    // The grid rectangle of `child`: the bounding rectangle, in the portal's plane, of the
    // part of the portal its eye sees (`eyeSpace`, in the child's eye space).
    static void setGridRectangle(const Portal& portal, const std::vector<glm::vec3>& eyeSpace,
                                 View& child) {
        const glm::mat4 eyeToWorld = glm::inverse(child.view);
        const glm::vec3 axisU = glm::normalize(portal.outline[1] - portal.outline[0]);
        const glm::vec3 axisV = glm::cross(portal.plane.normal, axisU);
        glm::vec2 lo(1e30f), hi(-1e30f);
        for (const glm::vec3& e : eyeSpace) {
            const glm::vec3 corner(eyeToWorld * glm::vec4(e, 1.0f));
            const glm::vec2 q(glm::dot(corner - portal.outline[0], axisU),
                              glm::dot(corner - portal.outline[0], axisV));
            lo = glm::min(lo, q);
            hi = glm::max(hi, q);
        }
        child.gridOrigin = portal.outline[0] + lo.x * axisU + lo.y * axisV;
        child.gridU = (hi.x - lo.x) * axisU;
        child.gridV = (hi.y - lo.y) * axisV;
    }

    // The children of the portal drawn as `draw` (the parent's draw number `drawIndex`) become
    // candidates; the budgets decide later which of them are made.
    void addChildren(int parent, size_t drawIndex, const View& view, const Portal& portal,
                     const std::vector<glm::vec3>& visible, const std::vector<glm::vec3>& shown,
                     PortalDraw& draw) {
        const Material& material = scene_.materials[portal.material];
        const glm::vec3 tint(material.baseColorFactor);
        const float side = portal.plane.signedDistance(view.eye);
        // The plane turned to face the eye.
        const Plane facing =
            side >= 0.0f ? portal.plane : Plane{-portal.plane.normal, -portal.plane.d};
        const glm::vec4 nearSide(facing.normal, facing.d - clipOffset_);
        const glm::vec4 farSide(-facing.normal, -facing.d - clipOffset_);
        // Children not made from the real eye: from the view's camera, or in a warped view
        // from the camera `axis` would have had (View::approxView; addReflection turns it about
        // the reflection's middle, localApproxView).
        const Base approx{view.approxView, visible, shown, visible};
        const Base real{view.view, shown, shown, visible};

        if (portal.kind == PortalKind::Mirror) {
            const float weight = view.weight * maxComponent(tint);
            if (weight < kFaintWeight) {
                draw.stop = StopReason::Faint;
                return;
            }
            if (!addReflection({parent, drawIndex, ViewKind::Reflection}, view, portal, facing,
                               approx, real, nearSide, weight, draw.coverage))
                draw.stop = stopOfLastAttempt_;
            return;
        }

        // Glass: the Fresnel range over the visible polygon (as the view draws it) decides
        // which layers are worth rendering. Unwarped, the incidence is largest at a corner and
        // smallest at the polygon's point nearest the eye, which may lie inside an edge or the
        // polygon (Snell's window seen from one side).
        float fMin = 1.0f, fMax = 0.0f;
        std::vector<glm::vec3> samples = shown;
        samples.push_back(meanOf(shown));
        if (view.warp.count == 0)
            samples.push_back(nearestPointOfPolygon(view.eye, shown, facing));
        for (const glm::vec3& x : samples) {
            const float cosine = std::abs(glm::dot(bentDirection(view, x), facing.normal));
            const float f = fresnel(cosine, draw.nNear, draw.nFar);
            fMin = std::min(fMin, f);
            fMax = std::max(fMax, f);
        }
        const float t = material.transmission;
        const float reflectionWeight = view.weight * t * fMax;
        const float refractionWeight = view.weight * t * (1.0f - fMin) * maxComponent(tint);
        if (reflectionWeight >= kFaintWeight)
            if (!addReflection({parent, drawIndex, ViewKind::Reflection}, view, portal, facing,
                               approx, real, nearSide, reflectionWeight, draw.coverage) &&
                stopOfLastAttempt_ == StopReason::LeftToFallback)
                draw.stop = StopReason::LeftToFallback;
        if (fMin >= 1.0f) {
            if (draw.stop == StopReason::None)
                draw.stop = StopReason::TotalInternalReflection;
            return;
        }
        if (refractionWeight < kFaintWeight) {
            draw.stop = StopReason::Faint;
            return;
        }
        RefractionMode mode = refractionMode(portal);
        // Vertex mode tessellates and solves every vertex, many times the cost of `axis`: by
        // default only views worth RenderSettings::vertexMinWorth get it.
        const float worth = std::min(draw.coverage * refractionWeight, view.worth);
        if (mode == RefractionMode::Vertex &&
            !scene_.instances[portal.instance].portalSettings.refraction &&
            worth < vertexMinWorthPixels())
            mode = RefractionMode::Axis;
        std::optional<WarpInterfaces> warp;
        if (mode == RefractionMode::Vertex) {
            warp = vertexWarp(view, facing, draw);
            if (!warp)
                mode = RefractionMode::Axis; // too many planes: `axis`, see vertexWarp
        }
        if (view.coverage && !warp) {
            draw.stop = StopReason::LeftToFallback;
            return;
        }
        // The `axis` motion from the approximate camera: the fallback's camera, and a warped
        // child's approxView.
        const RefractionMotion refraction =
            refractionMotion(view.approxView, view.approxEye, portal, visible, facing, draw,
                             mode == RefractionMode::Vertex ? RefractionMode::Axis : mode);
        const Slot slot{parent, drawIndex, ViewKind::Refraction};
        std::optional<Candidate> candidate;
        if (warp) {
            // Vertex mode: the parent's eye and view matrix, no camera transform.
            candidate = makeView(slot, view, portal, real, glm::mat4(1.0f), farSide,
                                 refractionWeight, warp->count);
        } else {
            if (!refraction.transform) {
                draw.stop = StopReason::TotalInternalReflection;
                return;
            }
            candidate = makeView(slot, view, portal, approx, *refraction.transform, farSide,
                                 refractionWeight);
        }
        if (!candidate) {
            draw.stop = stopOfLastAttempt_;
            return;
        }
        View& child = candidate->view;
        child.mode = mode;
        if (warp) {
            child.warp = *warp;
            setChainStart(child);
            child.eye = view.eye; // exactly, not through an inverse
            child.approxView =
                refraction.transform ? view.approxView * *refraction.transform : view.approxView;
            child.approxEye = refraction.transform ? glm::vec3(glm::inverse(child.approxView)[3])
                                                   : view.approxEye;
        }
        // Without bending (mode none) light passes the volume as if it were not there: the
        // view stays in its medium and sees straight past all of the volume's faces.
        if (portal.volume && refraction.mode == RefractionMode::None)
            child.seenThrough = portal.instance;
        else if (portal.volume) {
            const bool leaving = view.volume == portal.instance;
            child.volume = leaving ? -1 : portal.instance;
            child.medium = leaving ? 1.0f : portal.ior;
        }
        candidates_.push(std::move(*candidate));
    }

    struct RefractionMotion {
        RefractionMode mode;
        std::optional<glm::mat4> transform; // W: child view = parent view × W
    };

    RefractionMode refractionMode(const Portal& portal) const {
        if (!portal.volume)
            return RefractionMode::None; // thin glass: light passes straight through
        const PortalSettings& own = scene_.instances[portal.instance].portalSettings;
        return own.refraction.value_or(settings_.refraction);
    }

    // Vertex mode's interfaces for a child of `view` through the plane `facing`: the first
    // one below an unwarped view, one more below a warped one: still one 1-D problem when the
    // plane is parallel to the view's own (the far face of a slab: E -> P1 -> P2 -> X), else
    // a chain of planes of their own (the sides of a box or a cylinder seen through its top,
    // solved by chainPath). Empty with too many planes, or a plane that cannot follow the
    // others (a parallel one not beyond the last, a medium that does not match): the child
    // falls back to `axis` from the view's approxView.
    std::optional<WarpInterfaces> vertexWarp(const View& view, const Plane& facing,
                                             const PortalDraw& draw) const {
        WarpInterfaces w = view.warp;
        if (w.count == 0) {
            w.normal = facing.normal;
            w.indices[0] = draw.nNear;
        } else if (w.count >= kMaxWarpInterfaces ||
                   std::abs(w.indices[w.count] - draw.nNear) > 1e-6f) {
            return std::nullopt;
        }
        const bool parallel = w.parallel && glm::dot(w.normal, facing.normal) >= 1.0f - 1e-5f;
        if (parallel) {
            // The plane through the portal with the common normal, beyond the last one.
            const float offset = facing.d * glm::dot(w.normal, facing.normal);
            if (w.count > 0 && offset <= w.offsets[w.count - 1])
                return std::nullopt;
            w.offsets[w.count] = offset;
        } else {
            appendOwnPlane(w, facing);
        }
        w.indices[w.count + 1] = draw.nFar;
        ++w.count;
        return w;
    }

    // The world transform W of a refraction view (child view = parent view × W) in `mode`,
    // from the camera (viewMatrix, eye) through the part of the portal it sees (`visible`, on
    // the plane); empty under total internal reflection at the mode's point and at the point
    // of `visible` where the incidence is smallest.
    RefractionMotion refractionMotion(const glm::mat4& viewMatrix, const glm::vec3& eye,
                                      const Portal& portal, const std::vector<glm::vec3>& visible,
                                      const Plane& facing, const PortalDraw& draw,
                                      RefractionMode mode) const {
        const float eta = draw.nNear / draw.nFar;
        switch (mode) {
        case RefractionMode::None: return {mode, glm::mat4(1.0f)};
        case RefractionMode::ApparentDepth: return {mode, apparentDepthMatrix(facing, eta)};
        case RefractionMode::Paper:
        case RefractionMode::PaperCenter:
        case RefractionMode::Axis:
        case RefractionMode::Vertex: break;
        }
        glm::vec3 p = portal.centroid;
        if (mode != RefractionMode::PaperCenter) {
            // Where the view direction meets the plane, unless that is behind the eye or far
            // outside the portal.
            const glm::mat4 eyeToWorld = glm::inverse(viewMatrix);
            const glm::vec3 forward = glm::normalize(-glm::vec3(eyeToWorld[2]));
            const float along = glm::dot(facing.normal, forward);
            if (along < -1e-6f) {
                const float distance = -facing.signedDistance(eye) / along;
                const glm::vec3 hit = eye + distance * forward;
                float radius = 0.0f;
                for (const glm::vec3& corner : portal.outline)
                    radius = std::max(radius, glm::distance(corner, portal.centroid));
                if (glm::distance(hit, portal.centroid) <= 2.0f * radius)
                    p = hit;
            }
        }
        const float distanceScale = mode == RefractionMode::Axis ? draw.nFar / draw.nNear : 1.0f;
        std::optional<glm::mat4> t = refractionTransform(eye, p, facing.normal, eta, distanceScale);
        if (!t && p != portal.centroid)
            t = refractionTransform(eye, portal.centroid, facing.normal, eta, distanceScale);
        // Totally reflected there, the face may still refract where the eye sees it most
        // nearly head-on, its point nearest the eye (the eye's foot, inside Snell's window):
        // the motion of that ray, rather than none and a face drawn black where it refracts.
        if (!t && !visible.empty())
            t = refractionTransform(eye, nearestPointOfPolygon(eye, visible, facing), facing.normal,
                                    eta, distanceScale);
        if (!t)
            return {mode, std::nullopt};
        return {mode, glm::inverse(*t)};
    }

    // What a child is made from: the view matrix its transform applies to, the portal's visible
    // part as that camera sees it (`framed`, the child's frustum is narrowed to it), as the
    // parent draws it (`inParent`) and where it lies (`onPlane`, for the grid rectangle).
    struct Base {
        const glm::mat4& view;
        const std::vector<glm::vec3>& framed;
        const std::vector<glm::vec3>& inParent;
        const std::vector<glm::vec3>& onPlane;
    };

    // A reflection child of `view` in `portal` (the plane `facing`, towards the eye, covering
    // `portalPixels` of the final image): the mirrored camera (from the approximate one in a
    // warped view, as `axis` would). In a warped view with RenderSettings::warpReflections,
    // for views worth RenderSettings::exactReflectionMinWorth (and vertexMinWorth), also the
    // exact reflection: one more, reflecting, plane of the view's chain, seen from the real
    // eye. Where the chain has no path to a vertex (a face the reflection shows only a sliver
    // of, such as a glass cube's back face in the total internal reflection of a side face, has
    // none at its corners), the exact view's image has nothing, and the approximate one fills
    // it, pixel by pixel (View::coverage). The pair is worth the same; the exact one ranks at
    // kExactPriority of it, so a budget takes the approximate one first. True when the
    // reflection became a candidate.
    bool addReflection(const Slot& slot, const View& view, const Portal& portal,
                       const Plane& facing, const Base& approx, const Base& real,
                       const glm::vec4& nearSide, float weight, float portalPixels) {
        const glm::mat4 approxView = localApproxView(view, approx.inParent);
        const Base local{approxView, approx.framed, approx.inParent, approx.onPlane};
        std::optional<Candidate> approximate;
        // Under an exact reflection the approximate camera is its fallback's to use.
        if (!view.coverage)
            approximate =
                makeView(slot, view, portal, local, mirrorMatrix(portal.plane), nearSide, weight);
        std::optional<Candidate> exact;
        const float worth = std::min(portalPixels * weight, view.worth);
        // One reflecting plane a chain: deeper, each exact view cost as much again (the pool
        // seen grazing took 2.6 s a frame, not 0.97), and under an exact reflection the rest
        // is its fallback's.
        const float leastWorth =
            std::max(vertexMinWorthPixels(), framePixels(settings_.exactReflectionMinWorth));
        if (settings_.warpReflections && view.warp.count > 0 && view.warp.reflections == 0 &&
            view.warp.count < kMaxWarpInterfaces && worth >= leastWorth) {
            WarpInterfaces w = view.warp;
            appendOwnPlane(w, facing);
            w.indices[w.count + 1] = w.indices[w.count];
            w.reflections |= 1 << w.count;
            ++w.count;
            exact = makeView(slot, view, portal, real, glm::mat4(1.0f), nearSide, weight, w.count);
            if (exact) {
                View& child = exact->view;
                child.warp = w;
                child.eye = view.eye;
                setChainStart(child);
                child.mirrored = !view.mirrored; // the warp mirrors what it draws
                child.approxView = approxView * mirrorMatrix(portal.plane);
                child.approxEye = glm::vec3(glm::inverse(child.approxView)[3]);
                if (approximate) {
                    approximate->slot.role = SlotRole::Fallback;
                    approximate->view.fallback = true;
                    exact->slot.role = SlotRole::Exact;
                    child.coverage = true;
                    child.worth = approximate->view.worth;
                    child.priority = approximate->view.priority * kExactPriority;
                }
            }
        }
        if (view.coverage && !exact) {
            stopOfLastAttempt_ = StopReason::LeftToFallback;
            return false;
        }
        if (!approximate && !exact)
            return false;
        for (std::optional<Candidate>* c : {&approximate, &exact})
            if (*c)
                candidates_.push(std::move(**c));
        return true;
    }

    // The camera `axis` would have had for warped view `view` (one refracting plane, drawn from
    // its parent's camera), turned about the point of that plane through which the view shows
    // the middle of `shown` (a portal where the view draws it) rather than about where its
    // camera looks: the approximation is paraxial, so a reflection inside the view made from
    // it stands nearest to the rays that see that reflection. View::approxView for other
    // views, and where the middle's ray misses the plane or is totally reflected.
    static glm::mat4 localApproxView(const View& view, const std::vector<glm::vec3>& shown) {
        const WarpInterfaces& w = view.warp;
        if (w.count != 1 || w.reflections != 0 || shown.empty())
            return view.approxView;
        // Warped points lie on the rays from the eye that see them.
        const std::optional<glm::vec3> p = onFirstPlane(w, view.eye, meanOf(shown) - view.eye);
        if (!p)
            return view.approxView;
        const float eta = w.indices[0] / w.indices[1];
        const std::optional<glm::mat4> t =
            refractionTransform(view.eye, *p, w.planeNormal(0), eta, 1.0f / eta);
        return t ? view.view * glm::inverse(*t) : view.approxView;
    }

    // The mean of a polygon's points (not empty): its middle, as the planner takes it.
    static glm::vec3 meanOf(const std::vector<glm::vec3>& points) {
        glm::vec3 mean(0.0f);
        for (const glm::vec3& x : points)
            mean += x / static_cast<float>(points.size());
        return mean;
    }

    // Where the ray from `eye` along `direction` meets the first plane of `w` (whose normal
    // points towards the eye's side), going in; none where it runs away from the plane or the
    // eye is behind it.
    static std::optional<glm::vec3> onFirstPlane(const WarpInterfaces& w, const glm::vec3& eye,
                                                 const glm::vec3& direction) {
        const glm::vec3 n = w.planeNormal(0);
        const float towards = -glm::dot(n, direction);
        const float height = glm::dot(n, eye) + w.offsets[0];
        if (!(towards > 1e-9f * glm::length(direction) && height > 0.0f))
            return std::nullopt;
        return eye + direction * (height / towards);
    }

    // A chain view's WarpInterfaces::start: where the ray from its eye through the middle of
    // its image meets the first plane (its frustum is fitted around rays that have a path).
    static void setChainStart(View& view) {
        WarpInterfaces& w = view.warp;
        if (w.parallel || w.count == 0)
            return;
        const glm::vec4 middle =
            glm::inverse(view.projection * view.view) * glm::vec4(0.0f, 0.0f, -1.0f, 1.0f);
        const std::optional<glm::vec3> start =
            onFirstPlane(w, view.eye, glm::vec3(middle) / middle.w - view.eye);
        w.hasStart = start.has_value();
        if (start)
            w.start = *start;
    }

    // A share of the frame, in final-image pixels.
    float framePixels(float share) const {
        return share * static_cast<float>(settings_.width) * static_cast<float>(settings_.height);
    }

    // RenderSettings::vertexMinWorth in final-image pixels: warped views are worth at least it.
    float vertexMinWorthPixels() const { return framePixels(settings_.vertexMinWorth); }

    // A child view seen through `portal` in `slot`, with the frustum narrowed to the visible
    // part of the portal, sized when it is accepted; empty (with stopOfLastAttempt_ set) when
    // it cannot be made. `warpPlanes`: the interfaces a vertex-mode child warps by (its far
    // plane moves out by as many scene extents: warped points lie at the path's length).
    std::optional<Candidate> makeView(const Slot& slot, const View& view, const Portal& portal,
                                      const Base& base, const glm::mat4& worldTransform,
                                      const glm::vec4& clipPlane, float weight,
                                      int warpPlanes = 0) {
        Candidate candidate;
        candidate.slot = slot;
        View& child = candidate.view;
        child.parent = slot.parent;
        child.portal = static_cast<int>(&portal - scene_.portals.data());
        child.kind = slot.kind;
        child.depth = view.depth + 1;
        child.view = base.view * worldTransform;
        child.clipPlane = clipPlane;
        child.mirrored = view.mirrored != (glm::determinant(glm::mat3(worldTransform)) < 0.0f);
        child.volume = view.volume;
        child.medium = view.medium;
        child.coverage = view.coverage;
        child.fallback = view.fallback;
        child.weight = weight;
        child.eye = glm::vec3(glm::inverse(child.view)[3]);
        child.approxView = child.view;
        child.approxEye = child.eye;
        candidate.fixedSide = scene_.instances[portal.instance].portalSettings.resolution.value_or(
            settings_.portalResolution.value_or(0));

        // Off-axis frustum around the visible polygon as the child's eye sees it.
        const float minDepth = std::max(1e-4f * bounds_.extent(), 1e-5f);
        auto inEyeSpace = [&](const std::vector<glm::vec3>& polygon) {
            std::vector<glm::vec3> e;
            for (const glm::vec3& x : polygon)
                e.push_back(glm::vec3(child.view * glm::vec4(x, 1.0f)));
            return clipPolygon(e, glm::vec4(0.0f, 0.0f, -1.0f, -minDepth));
        };
        const std::vector<glm::vec3> eyeSpace = inEyeSpace(base.framed);
        if (eyeSpace.size() < 3) {
            stopOfLastAttempt_ = StopReason::OutOfView;
            return std::nullopt;
        }
        float left = 1e30f, right = -1e30f, bottom = 1e30f, top = -1e30f, nearest = 1e30f;
        for (const glm::vec3& e : eyeSpace) {
            left = std::min(left, e.x / -e.z);
            right = std::max(right, e.x / -e.z);
            bottom = std::min(bottom, e.y / -e.z);
            top = std::max(top, e.y / -e.z);
            nearest = std::min(nearest, -e.z);
        }
        if (right - left < 1e-6f || top - bottom < 1e-6f) {
            stopOfLastAttempt_ = StopReason::TooSmall;
            return std::nullopt;
        }
        candidate.aspect = (right - left) / (top - bottom);
        // Everything the view keeps lies behind the portal, so the near plane may sit well in
        // front of it; the far plane just beyond the farthest corner of the scene.
        const float zNear = std::max(0.1f * nearest, minDepth);
        float zFar = 0.0f;
        for (int corner = 0; corner < 8; ++corner) {
            const glm::vec3 c((corner & 1) ? bounds_.max.x : bounds_.min.x,
                              (corner & 2) ? bounds_.max.y : bounds_.min.y,
                              (corner & 4) ? bounds_.max.z : bounds_.min.z);
            zFar = std::max(zFar, -(child.view * glm::vec4(c, 1.0f)).z);
        }
        zFar = std::max(1.05f * zFar + warpPlanes * bounds_.extent(), 2.0f * zNear);
        child.projection =
            glm::frustum(left * zNear, right * zNear, bottom * zNear, top * zNear, zNear, zFar);
        const std::vector<glm::vec3> onPlane =
            &base.onPlane == &base.framed ? eyeSpace : inEyeSpace(base.onPlane);
        if (onPlane.size() >= 3)
            setGridRectangle(portal, onPlane, child);
        candidate.portalPixels =
            view.pixelScale *
            projectedArea(base.inParent, view.projection * view.view, view.width, view.height);
        candidate.imageFraction = projectedArea(base.framed, child.projection * child.view, 1, 1);
        // Seen through its parent's portal, a view is never worth more than its parent (the
        // portal's estimated area is not clipped to the parent's portal).
        child.worth = std::min(candidate.portalPixels * weight, view.worth);
        child.priority =
            std::min(child.worth * (view.fallback ? kUnderFallbackPriority : 1.0f), view.priority);
        candidate.order = nextOrder_++;
        return candidate;
    }

    // A view's image size, before the pixel budget scales it: fixed (per portal or settings),
    // or adaptive (RenderSettings::portalResolution empty): as many texels as the portal
    // covers pixels of the final image, times portalTexelsPerPixel along each axis, in the
    // shape of its frustum.
    struct Sizing {
        int fixedSide = 0;     // texels a side when fixed, else 0
        glm::dvec2 adaptive{}; // texels, not yet stepped
        float portalPixels = 0.0f;
        float imageFraction = 1.0f;
    };

    Sizing sizingOf(const Candidate& c) const {
        Sizing sizing;
        sizing.fixedSide = c.fixedSide > 0 ? std::min(c.fixedSide, maxImageSide_) : 0;
        sizing.portalPixels = c.portalPixels;
        sizing.imageFraction = c.imageFraction;
        const double density =
            static_cast<double>(settings_.portalTexelsPerPixel * densityForWeight(c.view.weight));
        const double texels = static_cast<double>(c.portalPixels) /
                              std::max(static_cast<double>(c.imageFraction), 1e-6) * density *
                              density;
        const double aspect = std::clamp(static_cast<double>(c.aspect), 1e-3, 1e3);
        sizing.adaptive = glm::dvec2(std::sqrt(texels * aspect), std::sqrt(texels / aspect));
        return sizing;
    }

    // The image size with adaptive sides scaled by `scale` (0 to 1), in multiples of
    // kAdaptiveStep texels (so that sizes repeat from frame to frame and pooled targets are
    // reused), kMinAdaptiveSide to maxImageSide_ a side. At scale 0, the least the view takes.
    glm::ivec2 sizeAt(const Sizing& sizing, double scale) const {
        if (sizing.fixedSide > 0)
            return glm::ivec2(sizing.fixedSide);
        return glm::ivec2(adaptiveSide(sizing.adaptive.x * scale),
                          adaptiveSide(sizing.adaptive.y * scale));
    }

    int adaptiveSide(double side) const {
        // Up to the next step, but not for a rounding error's worth over one.
        const double stepped = std::ceil(side / kAdaptiveStep - 1e-3) * kAdaptiveStep;
        return static_cast<int>(std::clamp(stepped, static_cast<double>(kMinAdaptiveSide),
                                           static_cast<double>(maxImageSide_)));
    }

    static std::int64_t area(const glm::ivec2& size) {
        return static_cast<std::int64_t>(size.x) * size.y;
    }

    // The next most valuable candidate: made a view of the tree if the budgets allow, then
    // expanded. The pixel budget takes a view if its smallest image still fits beside the
    // smallest images of the views made before it; fitImagesToThePixelBudget then sizes them
    // all. Until then a view has its unscaled size: nothing expand() plans depends on it (a
    // view's pixelScale times its area in texels is its area in final-image pixels).
    void accept(Candidate c) {
        PortalDraw& draw = tree_.views[c.slot.parent].portals[c.slot.draw];
        PlanBudget& budget = tree_.budget;
        const int made = static_cast<int>(tree_.views.size()) - 1;
        const Sizing sizing = sizingOf(c);
        const std::int64_t least = area(sizeAt(sizing, 0.0));
        StopReason cut = StopReason::None;
        if (made >= settings_.maxViews)
            cut = StopReason::Budget;
        else if (leastPortalPixels_ + least > settings_.maxPortalPixels)
            cut = StopReason::PixelBudget;
        // An exact reflection goes only with its fallback (made first): where the exact one is
        // cut, the fallback alone shows the reflection; where the fallback was, neither does.
        const bool exact = c.slot.role == SlotRole::Exact;
        if (cut != StopReason::None) {
            if (exact && draw.reflectionFallback >= 0) {
                draw.reflection = draw.reflectionFallback;
                draw.reflectionFallback = -1;
            } else if (draw.stop == StopReason::None) {
                draw.stop = cut;
            }
            ++(cut == StopReason::Budget ? budget.cutByViews : budget.cutByPixels);
            budget.highestCutPriority = std::max(budget.highestCutPriority, c.view.priority);
            return;
        }
        if (exact && draw.reflectionFallback < 0)
            return;
        leastPortalPixels_ += least;
        View& child = c.view;
        setSize(child, sizing, 1.0);
        budget.lowestPriority =
            made == 0 ? child.priority : std::min(budget.lowestPriority, child.priority);
        const int index = static_cast<int>(tree_.views.size());
        (c.slot.kind == ViewKind::Refraction ? draw.refraction
         : c.slot.role == SlotRole::Fallback ? draw.reflectionFallback
                                             : draw.reflection) = index;
        tree_.views[c.slot.parent].children.push_back(index);
        tree_.views.push_back(std::move(child)); // `draw` is invalid from here on
        sizings_.push_back(sizing);
        expand(index);
    }

    void setSize(View& view, const Sizing& sizing, double scale) const {
        const glm::ivec2 size = sizeAt(sizing, scale);
        view.width = size.x;
        view.height = size.y;
        view.pixelScale = sizing.portalPixels /
                          std::max(sizing.imageFraction * static_cast<float>(area(size)), 1.0f);
    }

    // Where the views' unscaled images overflow the pixel budget, every adaptive image's sides
    // are scaled by one factor, the largest that fits: each portal loses the same share of its
    // texels per final-image pixel (none is left at the smallest size while another keeps its
    // full one). The views' smallest images fit (accept() saw to it), so such a factor exists.
    // What the sizes' steps leave over then goes to the most valuable views first.
    void fitImagesToThePixelBudget() {
        const std::int64_t budget = settings_.maxPortalPixels;
        auto totalAt = [&](double scale) {
            std::int64_t pixels = 0;
            for (size_t i = 1; i < tree_.views.size(); ++i)
                pixels += area(sizeAt(sizings_[i], scale));
            return pixels;
        };
        // The largest scale in [fits, 1] for which `fitsAt` holds, given that it holds at
        // `fits`: sizes move in steps of kAdaptiveStep texels, and 24 halvings resolve the
        // scale well past a step of a side of maxImageSide_.
        auto largestScale = [](double fits, const auto& fitsAt) {
            if (fitsAt(1.0))
                return 1.0;
            double overflows = 1.0;
            for (int i = 0; i < 24; ++i) {
                const double middle = 0.5 * (fits + overflows);
                (fitsAt(middle) ? fits : overflows) = middle;
            }
            return fits;
        };
        std::int64_t total = totalAt(1.0);
        tree_.budget.portalPixels = total;
        if (total <= budget)
            return; // accept() gave every view its unscaled size
        const double scale = largestScale(0.0, [&](double s) { return totalAt(s) <= budget; });
        total = totalAt(scale);
        // Views are in order of worth, the most valuable first.
        for (size_t i = 1; i < tree_.views.size(); ++i) {
            const std::int64_t others = total - area(sizeAt(sizings_[i], scale));
            const double own = largestScale(
                scale, [&](double s) { return others + area(sizeAt(sizings_[i], s)) <= budget; });
            setSize(tree_.views[i], sizings_[i], own);
            total = others + area(sizeAt(sizings_[i], own));
        }
        tree_.budget.portalPixels = total;
        tree_.budget.imageScale = static_cast<float>(scale);
    }

    const Scene& scene_;
    const RenderSettings& settings_;
    const Bounds bounds_;
    const float clipOffset_; // m; the clip plane sits this far off the portal (no z-fighting)
    const int maxImageSide_; // texels; the GL's largest texture
    ViewTree tree_;
    std::vector<Sizing> sizings_{Sizing{}}; // of each view of tree_ (the root's unused)
    std::int64_t leastPortalPixels_ = 0;    // the views' smallest images, all together
    StopReason stopOfLastAttempt_ = StopReason::None;
    // Waiting for the budgets, the most valuable on top (the earliest made among equals, so
    // that plans do not depend on the queue's ordering).
    struct MoreValuable {
        bool operator()(const Candidate& a, const Candidate& b) const {
            return a.view.priority != b.view.priority ? a.view.priority < b.view.priority
                                                      : a.order > b.order;
        }
    };
    std::priority_queue<Candidate, std::vector<Candidate>, MoreValuable> candidates_;
    std::uint64_t nextOrder_ = 0;
};

} // namespace

ViewTree planViews(const Scene& scene, const Camera& camera, const RenderSettings& settings,
                   int maxImageSide) {
    return Planner(scene, settings, maxImageSide).plan(camera);
}

namespace {

std::string formatPixels(float pixels) {
    char text[32];
    std::snprintf(text, sizeof text, "%.1f px", static_cast<double>(pixels));
    return text;
}

// Whether view `i` is the fallback of an exact reflection (PortalDraw::reflectionFallback).
bool isReflectionFallback(const ViewTree& tree, size_t i) {
    const int parent = tree.views[i].parent;
    if (parent < 0)
        return false;
    const std::vector<PortalDraw>& draws = tree.views[static_cast<size_t>(parent)].portals;
    return std::any_of(draws.begin(), draws.end(), [&](const PortalDraw& d) {
        return d.reflectionFallback == static_cast<int>(i);
    });
}

void describeView(const ViewTree& tree, const Scene& scene, size_t i, std::string& out) {
    char line[512];
    {
        const View& v = tree.views[i];
        const glm::vec3 forward = glm::normalize(-glm::vec3(glm::inverse(v.view)[2]));
        std::snprintf(
            line, sizeof line,
            "%*sview %zu: %s%s%s%s eye %s looking %s, %s, %dx%d, depth %d, weight %.3f, worth "
            "%.1f px%s\n",
            2 * v.depth, "", i, toString(v.kind),
            v.portal >= 0 ? (" of " + scene.portals[v.portal].name).c_str() : "",
            v.kind == ViewKind::Refraction  ? (std::string(" (") + toString(v.mode) + ")").c_str()
            : v.warp.count > 0              ? " (warped)"
            : isReflectionFallback(tree, i) ? " (fallback)"
                                            : "",
            v.mirrored ? " mirrored" : "", formatVec3(v.eye).c_str(), formatVec3(forward).c_str(),
            v.volume >= 0 ? ("in " + scene.instances[v.volume].name +
                             " n=" + std::to_string(v.medium).substr(0, 5))
                                .c_str()
                          : "in air",
            v.width, v.height, v.depth, v.weight, v.worth,
            v.priority < v.worth ? (", ranked at " + formatPixels(v.priority)).c_str() : "");
        out += line;
        for (const PortalDraw& d : v.portals)
            if (d.stop != StopReason::None) {
                std::snprintf(line, sizeof line, "%*s  %s: %s\n", 2 * v.depth, "",
                              scene.portals[d.portal].name.c_str(), toString(d.stop));
                out += line;
            }
    }
    for (int child : tree.views[i].children)
        describeView(tree, scene, static_cast<size_t>(child), out);
}

} // namespace

std::string describe(const ViewTree& tree, const Scene& scene) {
    std::string out;
    if (!tree.views.empty())
        describeView(tree, scene, 0, out);
    const PlanBudget& b = tree.budget;
    char line[512];
    std::snprintf(line, sizeof line,
                  "budgets: %zu portal views, %.3f Mpx of portal images; the least valuable view "
                  "made ranks at %.2f px\n",
                  tree.views.size() - 1, static_cast<double>(b.portalPixels) * 1e-6,
                  b.lowestPriority);
    out += line;
    if (b.imageScale < 1.0f) {
        std::snprintf(line, sizeof line,
                      "pixel budget: every adaptive image scaled to %.1f %% of its sides to fit\n",
                      100.0 * b.imageScale);
        out += line;
    }
    if (b.cutByViews + b.cutByPixels > 0) {
        std::snprintf(line, sizeof line,
                      "cut: %d candidates by the view budget, %d by the pixel budget; the most "
                      "valuable of them ranked at %.2f px (a view ranks at its worth, at half of "
                      "it for an exact reflection and under a fallback)\n",
                      b.cutByViews, b.cutByPixels, b.highestCutPriority);
        out += line;
    }
    return out;
}

} // namespace vitrum
