#include "plan/view_tree.h"

#include "math/camera_math.h"
#include "math/portal_math.h"
#include "scene/media.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <deque>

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

constexpr float kFaintWeight = 1.0f / 255.0f;

float maxComponent(const glm::vec3& v) { return std::max({v.x, v.y, v.z}); }

class Planner {
public:
    Planner(const Scene& scene, const RenderSettings& settings)
        : scene_(scene), settings_(settings), bounds_(scene.bounds()),
          clipOffset_(std::max(1e-5f * bounds_.extent(), 1e-5f)) {}

    ViewTree plan(const Camera& camera) {
        View root;
        root.view = cameraView(camera);
        root.projection = cameraProjection(scene_, camera, settings_.width, settings_.height);
        root.width = settings_.width;
        root.height = settings_.height;
        root.eye = camera.position();
        const Medium medium = enclosingMedium(scene_, root.eye);
        root.volume = medium.volume;
        root.medium = medium.ior;
        tree_.views.push_back(root);
        // Breadth first, so that the view budget cuts the deepest (least visible) views.
        for (size_t i = 0; i < tree_.views.size(); ++i)
            expand(static_cast<int>(i));
        return std::move(tree_);
    }

private:
    FresnelMode fresnelMode() const { return settings_.fresnel.value_or(scene_.settings.fresnel); }

    float fresnel(float cosIncident, float nNear, float nFar) const {
        switch (fresnelMode()) {
        case FresnelMode::Schlick: return schlickFresnel(cosIncident, nNear, nFar);
        case FresnelMode::Exact: return exactFresnel(cosIncident, nNear, nFar);
        case FresnelMode::None:
            return totalInternalReflection(cosIncident, nNear, nFar) ? 1.0f : 0.0f;
        }
        return 0.0f;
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
            std::vector<glm::vec3> visible = clipPolygon(portal.outline, view.clipPlane);
            for (const glm::vec4& plane : frustum)
                visible = clipPolygon(visible, plane);
            if (visible.size() < 3) {
                draw.stop = StopReason::OutOfView;
                draws.push_back(draw);
                continue;
            }
            draw.coverage =
                view.pixelScale * projectedArea(visible, viewProjection, view.width, view.height);
            if (view.depth >= settings_.maxDepth)
                draw.stop = StopReason::DepthLimit;
            else if (draw.coverage < kMinPortalPixels)
                draw.stop = StopReason::TooSmall;
            else
                addChildren(index, view, portal, visible, draw);
            draws.push_back(draw);
        }
        tree_.views[index].portals = std::move(draws);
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

    void addChildren(int parent, const View& view, const Portal& portal,
                     const std::vector<glm::vec3>& visible, PortalDraw& draw) {
        const Material& material = scene_.materials[portal.material];
        const glm::vec3 tint(material.baseColorFactor);
        const float side = portal.plane.signedDistance(view.eye);
        // The plane turned to face the eye.
        const Plane facing =
            side >= 0.0f ? portal.plane : Plane{-portal.plane.normal, -portal.plane.d};
        const glm::vec4 nearSide(facing.normal, facing.d - clipOffset_);
        const glm::vec4 farSide(-facing.normal, -facing.d - clipOffset_);

        if (portal.kind == PortalKind::Mirror) {
            const float weight = view.weight * maxComponent(tint);
            if (weight < kFaintWeight) {
                draw.stop = StopReason::Faint;
                return;
            }
            draw.reflection = addView(parent, view, portal, ViewKind::Reflection,
                                      mirrorMatrix(portal.plane), nearSide, weight, visible);
            if (draw.reflection < 0)
                draw.stop = stopOfLastAttempt_;
            return;
        }

        // Glass: the Fresnel range over the visible polygon decides which layers are worth
        // rendering.
        float fMin = 1.0f, fMax = 0.0f;
        std::vector<glm::vec3> samples = visible;
        glm::vec3 middle(0.0f);
        for (const glm::vec3& x : visible)
            middle += x / static_cast<float>(visible.size());
        samples.push_back(middle);
        for (const glm::vec3& x : samples) {
            const float cosine = std::abs(glm::dot(glm::normalize(view.eye - x), facing.normal));
            const float f = fresnel(cosine, draw.nNear, draw.nFar);
            fMin = std::min(fMin, f);
            fMax = std::max(fMax, f);
        }
        const float t = material.transmission;
        const float reflectionWeight = view.weight * t * fMax;
        const float refractionWeight = view.weight * t * (1.0f - fMin) * maxComponent(tint);
        if (reflectionWeight >= kFaintWeight)
            draw.reflection =
                addView(parent, view, portal, ViewKind::Reflection, mirrorMatrix(portal.plane),
                        nearSide, reflectionWeight, visible);
        if (fMin >= 1.0f) {
            draw.stop = StopReason::TotalInternalReflection;
            return;
        }
        if (refractionWeight < kFaintWeight) {
            draw.stop = StopReason::Faint;
            return;
        }
        const RefractionMotion refraction = refractionMotion(view, portal, facing, draw);
        if (!refraction.transform) {
            draw.stop = StopReason::TotalInternalReflection;
            return;
        }
        draw.refraction = addView(parent, view, portal, ViewKind::Refraction, *refraction.transform,
                                  farSide, refractionWeight, visible);
        if (draw.refraction < 0) {
            draw.stop = stopOfLastAttempt_;
            return;
        }
        View& child = tree_.views[draw.refraction];
        child.mode = refraction.mode;
        // Without bending (mode none) light passes the volume as if it were not there: the
        // view stays in its medium and sees straight past all of the volume's faces.
        if (portal.volume && refraction.mode == RefractionMode::None)
            child.seenThrough = portal.instance;
        else if (portal.volume) {
            const bool leaving = view.volume == portal.instance;
            child.volume = leaving ? -1 : portal.instance;
            child.medium = leaving ? 1.0f : portal.ior;
        }
    }

    struct RefractionMotion {
        RefractionMode mode;
        std::optional<glm::mat4> transform; // W: child view = parent view × W
    };

    // The world transform W of a refraction view (child view = parent view × W), by the
    // portal's mode; empty under total internal reflection at the mode's point.
    RefractionMotion refractionMotion(const View& view, const Portal& portal, const Plane& facing,
                                      const PortalDraw& draw) const {
        const PortalSettings& own = scene_.instances[portal.instance].portalSettings;
        RefractionMode mode = own.refraction.value_or(settings_.refraction);
        if (!portal.volume)
            mode = RefractionMode::None; // thin glass: light passes straight through
        const float eta = draw.nNear / draw.nFar;
        switch (mode) {
        case RefractionMode::None: return {mode, glm::mat4(1.0f)};
        case RefractionMode::ApparentDepth: return {mode, apparentDepthMatrix(facing, eta)};
        case RefractionMode::Paper:
        case RefractionMode::PaperCenter:
        case RefractionMode::Axis: break;
        }
        glm::vec3 p = portal.centroid;
        if (mode != RefractionMode::PaperCenter) {
            // Where the view direction meets the plane, unless that is behind the eye or far
            // outside the portal.
            const glm::mat4 eyeToWorld = glm::inverse(view.view);
            const glm::vec3 forward = glm::normalize(-glm::vec3(eyeToWorld[2]));
            const float along = glm::dot(facing.normal, forward);
            if (along < -1e-6f) {
                const float distance = -facing.signedDistance(view.eye) / along;
                const glm::vec3 hit = view.eye + distance * forward;
                float radius = 0.0f;
                for (const glm::vec3& corner : portal.outline)
                    radius = std::max(radius, glm::distance(corner, portal.centroid));
                if (glm::distance(hit, portal.centroid) <= 2.0f * radius)
                    p = hit;
            }
        }
        const float distanceScale = mode == RefractionMode::Axis ? draw.nFar / draw.nNear : 1.0f;
        std::optional<glm::mat4> t =
            refractionTransform(view.eye, p, facing.normal, eta, distanceScale);
        if (!t && p != portal.centroid)
            t = refractionTransform(view.eye, portal.centroid, facing.normal, eta, distanceScale);
        if (!t)
            return {mode, std::nullopt};
        return {mode, glm::inverse(*t)};
    }

    // Adds a child view seen through `portal`, with the frustum narrowed to the visible part
    // of the portal; -1 (with stopOfLastAttempt_ set) when it cannot be made.
    int addView(int parent, const View& view, const Portal& portal, ViewKind kind,
                const glm::mat4& worldTransform, const glm::vec4& clipPlane, float weight,
                const std::vector<glm::vec3>& visible) {
        if (static_cast<int>(tree_.views.size()) > settings_.maxViews) {
            stopOfLastAttempt_ = StopReason::Budget;
            return -1;
        }
        View child;
        child.parent = parent;
        child.portal = static_cast<int>(&portal - scene_.portals.data());
        child.kind = kind;
        child.depth = view.depth + 1;
        child.view = view.view * worldTransform;
        child.clipPlane = clipPlane;
        child.mirrored = view.mirrored != (glm::determinant(glm::mat3(worldTransform)) < 0.0f);
        child.volume = view.volume;
        child.medium = view.medium;
        child.weight = weight;
        child.eye = glm::vec3(glm::inverse(child.view)[3]);
        const int resolution = scene_.instances[portal.instance].portalSettings.resolution.value_or(
            settings_.portalResolution);
        child.width = child.height = resolution;

        // Off-axis frustum around the visible polygon as the child's eye sees it.
        const float minDepth = std::max(1e-4f * bounds_.extent(), 1e-5f);
        std::vector<glm::vec3> eyeSpace;
        for (const glm::vec3& x : visible)
            eyeSpace.push_back(glm::vec3(child.view * glm::vec4(x, 1.0f)));
        eyeSpace = clipPolygon(eyeSpace, glm::vec4(0.0f, 0.0f, -1.0f, -minDepth));
        if (eyeSpace.size() < 3) {
            stopOfLastAttempt_ = StopReason::OutOfView;
            return -1;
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
            return -1;
        }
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
        zFar = std::max(1.05f * zFar, 2.0f * zNear);
        child.projection =
            glm::frustum(left * zNear, right * zNear, bottom * zNear, top * zNear, zNear, zFar);
        setGridRectangle(portal, eyeSpace, child);
        const float portalPixels =
            view.pixelScale *
            projectedArea(visible, view.projection * view.view, view.width, view.height);
        const float imagePixels =
            projectedArea(visible, child.projection * child.view, child.width, child.height);
        child.pixelScale = portalPixels / std::max(imagePixels, 1.0f);
        tree_.views.push_back(child);
        const int index = static_cast<int>(tree_.views.size()) - 1;
        tree_.views[parent].children.push_back(index);
        return index;
    }

    const Scene& scene_;
    const RenderSettings& settings_;
    const Bounds bounds_;
    const float clipOffset_; // m; the clip plane sits this far off the portal (no z-fighting)
    ViewTree tree_;
    StopReason stopOfLastAttempt_ = StopReason::None;
};

} // namespace

ViewTree planViews(const Scene& scene, const Camera& camera, const RenderSettings& settings) {
    return Planner(scene, settings).plan(camera);
}

namespace {

void describeView(const ViewTree& tree, const Scene& scene, size_t i, std::string& out) {
    char line[512];
    {
        const View& v = tree.views[i];
        const glm::vec3 forward = glm::normalize(-glm::vec3(glm::inverse(v.view)[2]));
        std::snprintf(
            line, sizeof line,
            "%*sview %zu: %s%s%s%s eye %s looking %s, %s, %dx%d, depth %d, weight %.3f\n",
            2 * v.depth, "", i, toString(v.kind),
            v.portal >= 0 ? (" of " + scene.portals[v.portal].name).c_str() : "",
            v.kind == ViewKind::Refraction ? (std::string(" (") + toString(v.mode) + ")").c_str()
                                           : "",
            v.mirrored ? " mirrored" : "", formatVec3(v.eye).c_str(), formatVec3(forward).c_str(),
            v.volume >= 0 ? ("in " + scene.instances[v.volume].name +
                             " n=" + std::to_string(v.medium).substr(0, 5))
                                .c_str()
                          : "in air",
            v.width, v.height, v.depth, v.weight);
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
    return out;
}

} // namespace vitrum
