#include "plan/draw_list.h"

#include <algorithm>
#include <limits>
#include <utility>

namespace vitrum {
namespace {

// True when the box's projection onto the view's first interface lies wholly outside one of
// the planes (see warpCullingPlanes).
bool outsideWarped(const Bounds& box, const View& view, const std::vector<glm::vec4>& sides) {
    const glm::vec3 n = view.warp.normal;
    for (const glm::vec4& plane : sides) {
        bool all = true;
        for (int corner = 0; corner < 8 && all; ++corner) {
            const glm::vec3 c((corner & 1) ? box.max.x : box.min.x,
                              (corner & 2) ? box.max.y : box.min.y,
                              (corner & 4) ? box.max.z : box.min.z);
            const glm::vec3 projected = c - n * (glm::dot(n, c) + view.warp.offsets[0]);
            all = glm::dot(glm::vec3(plane), projected) + plane.w < 0.0f;
        }
        if (all)
            return true;
    }
    return false;
}

// True when the boxes, each grown by `margin`, share a point.
bool overlaps(const Bounds& a, const Bounds& b, float margin) {
    return glm::all(glm::lessThanEqual(a.min, b.max + margin)) &&
           glm::all(glm::lessThanEqual(b.min, a.max + margin));
}

// True when the box lies wholly on the negative side of one of the planes.
bool outside(const Bounds& box, const std::vector<glm::vec4>& planes) {
    for (const glm::vec4& plane : planes) {
        const glm::vec3 n(plane);
        const glm::vec3 farthest(n.x >= 0.0f ? box.max.x : box.min.x,
                                 n.y >= 0.0f ? box.max.y : box.min.y,
                                 n.z >= 0.0f ? box.max.z : box.min.z);
        if (glm::dot(n, farthest) + plane.w < 0.0f)
            return true;
    }
    return false;
}

} // namespace

std::vector<Bounds> instanceBounds(const Scene& scene) {
    std::vector<Bounds> bounds;
    for (const Instance& instance : scene.instances) {
        Bounds box;
        for (const Primitive& primitive : scene.meshes[instance.mesh].primitives)
            for (const Vertex& v : primitive.vertices)
                box.add(glm::vec3(instance.world * glm::vec4(v.position, 1.0f)));
        bounds.push_back(box);
    }
    return bounds;
}

std::vector<glm::vec4> warpCullingPlanes(const View& view, const std::vector<glm::vec4>& frustum) {
    if (!view.warp.parallel)
        return {};
    const glm::vec3 n = view.warp.normal;
    const glm::vec3 foot = view.eye - n * (glm::dot(n, view.eye) + view.warp.offsets[0]);
    std::vector<glm::vec4> sides;
    for (int k = 0; k < 4; ++k)
        if (glm::dot(glm::vec3(frustum[k]), foot) + frustum[k].w < 0.0f)
            sides.push_back(frustum[k]);
    return sides;
}

std::vector<std::size_t> drawList(const Scene& scene, const std::vector<Bounds>& bounds,
                                  const View& view, float volumeTolerance) {
    // A warped view's frustum holds where things are drawn, not where they are: its clip
    // plane culls, and the side planes by outsideWarped.
    std::vector<glm::vec4> planes = frustumPlanes(view.projection * view.view);
    std::vector<glm::vec4> sides;
    if (view.warp.count > 0) {
        sides = warpCullingPlanes(view, planes);
        planes.clear();
    }
    planes.push_back(view.clipPlane);
    const Bounds* volume = view.volume >= 0 ? &bounds[view.volume] : nullptr;
    std::vector<std::pair<float, std::size_t>> visible; // (distance from the eye, instance)
    for (std::size_t i = 0; i < scene.instances.size(); ++i) {
        const Bounds& box = bounds[i];
        if (outside(box, planes) || outsideWarped(box, view, sides) ||
            (volume && !overlaps(box, *volume, volumeTolerance)))
            continue;
        // An instance around the eye (a room) is the backdrop: drawn last.
        const glm::vec3 nearest = glm::clamp(view.eye, box.min, box.max);
        const float distance = nearest == view.eye ? std::numeric_limits<float>::max()
                                                   : glm::distance(nearest, view.eye);
        visible.emplace_back(distance, i);
    }
    std::sort(visible.begin(), visible.end());
    std::vector<std::size_t> list;
    for (const auto& [distance, i] : visible)
        list.push_back(i);
    return list;
}

} // namespace vitrum
