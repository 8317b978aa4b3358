#include "plan/draw_list.h"

#include "math/portal_math.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <unordered_map>
#include <utility>

namespace vitrum {
namespace {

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

namespace {

// tan θ in a layer of index `n` for the invariant p = n sin θ; empty where p reaches n (no
// such angle there: no bound).
std::optional<double> layerTangent(double p, double n) {
    if (p >= n)
        return std::nullopt;
    return p / std::sqrt(n * n - p * p);
}

// D(p) - (depth beyond the last plane) × tan θ there, and that tangent: the horizontal distance
// of a path with invariant p as an affine function of the depth of X beyond the last plane.
struct AffineDistance {
    double atLastPlane = 0.0;
    double perDepth = 0.0;
};
std::optional<AffineDistance> horizontalDistance(const WarpInterfaces& w, double h0, double r1) {
    const double t0 = r1 / h0;
    const double p = w.indices[0] * t0 / std::sqrt(1.0 + t0 * t0);
    AffineDistance d{r1, 0.0};
    for (int i = 1; i <= w.count; ++i) {
        const std::optional<double> t = layerTangent(p, w.indices[i]);
        if (!t)
            return std::nullopt;
        if (i < w.count)
            d.atLastPlane += (w.offsets[i] - w.offsets[i - 1]) * *t;
        else
            d.perDepth = *t;
    }
    return d;
}

glm::dvec2 rotatedLeft(glm::dvec2 v) { return {-v.y, v.x}; }

double distanceToSegment(glm::dvec2 a, glm::dvec2 b) { // from the origin
    const glm::dvec2 ab = b - a;
    const double t = std::clamp(-glm::dot(a, ab) / std::max(glm::dot(ab, ab), 1e-300), 0.0, 1.0);
    return glm::length(a + t * ab);
}

} // namespace

std::vector<glm::vec4> warpCullingPlanes(const View& view, const std::vector<glm::vec4>& frustum) {
    const WarpInterfaces& w = view.warp;
    if (!w.parallel || w.count == 0)
        return {};
    const glm::dvec3 n(w.normal);
    const glm::dvec3 eye(view.eye);
    const double h0 = glm::dot(n, eye) + w.offsets[0];
    const glm::dvec3 foot = eye - n * h0;
    std::vector<glm::dvec4> planes;
    // The side planes F lies outside of, on X's projection x - n (n·x + offsets[0]).
    for (int k = 0; k < 4; ++k) {
        const glm::dvec4 side(frustum[static_cast<std::size_t>(k)]);
        const glm::dvec3 m(side);
        if (glm::dot(m, foot) + side.w >= 0.0)
            continue;
        const double along = glm::dot(m, n);
        planes.emplace_back(m - along * n, side.w - along * w.offsets[0]);
    }
    // Q's corners, in coordinates of the first plane around F.
    const glm::dvec3 axisU = glm::normalize(std::abs(n.x) < 0.9 ? glm::cross(n, {1.0, 0.0, 0.0})
                                                                : glm::cross(n, {0.0, 1.0, 0.0}));
    const glm::dvec3 axisV = glm::cross(n, axisU);
    const glm::dmat4 toWorld = glm::inverse(glm::dmat4(view.projection * view.view));
    const glm::dvec2 grown(1.0 + 2.0 * kRegionMarginTexels / std::max(view.width, 1),
                           1.0 + 2.0 * kRegionMarginTexels / std::max(view.height, 1));
    std::array<glm::dvec2, 4> q{};
    const glm::dvec2 corners[4] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
    bool bounded = h0 > 0.0;
    for (int c = 0; c < 4 && bounded; ++c) {
        const glm::dvec4 near = toWorld * glm::dvec4(corners[c] * grown, -1.0, 1.0);
        const glm::dvec3 direction = glm::dvec3(near) / near.w - eye;
        const double towards = -glm::dot(n, direction);
        bounded = towards > 1e-9 * glm::length(direction);
        if (bounded) {
            const glm::dvec3 hit = eye + direction * (h0 / towards) - foot;
            q[static_cast<std::size_t>(c)] = {glm::dot(hit, axisU), glm::dot(hit, axisV)};
        }
    }
    if (bounded) {
        double rMax = 0.0, rMin = std::numeric_limits<double>::max();
        int turns = 0; // corners seen counter-clockwise from F, minus those seen clockwise
        for (std::size_t c = 0; c < 4; ++c) {
            const glm::dvec2 a = q[c], b = q[(c + 1) % 4];
            rMax = std::max(rMax, glm::length(a));
            rMin = std::min(rMin, distanceToSegment(a, b));
            turns += a.x * b.y - a.y * b.x > 0.0 ? 1 : -1;
        }
        const auto inPlane = [&](glm::dvec2 v) { return v.x * axisU + v.y * axisV; };
        const double lastOffset = w.offsets[w.count - 1];
        // u · (X - F) <= D_max, for the unit vectors u of `directions`.
        const auto farthest = [&](const std::vector<glm::dvec2>& directions) {
            const std::optional<AffineDistance> d = horizontalDistance(w, h0, rMax);
            if (!d)
                return;
            for (const glm::dvec2& u2 : directions) {
                const glm::dvec3 u = inPlane(u2);
                planes.emplace_back(-(u + d->perDepth * n),
                                    d->atLastPlane + glm::dot(u, foot) - d->perDepth * lastOffset);
            }
        };
        if (std::abs(turns) == 4) {
            // F inside Q: every direction, D below D_max alone.
            std::vector<glm::dvec2> around;
            for (int k = 0; k < 8; ++k) {
                const double angle = k * std::acos(-1.0) / 4.0;
                around.emplace_back(std::cos(angle), std::sin(angle));
            }
            farthest(around);
        } else {
            // The wedge: Q's corners at the least and the greatest angle around F, seen from
            // the direction of its centre (Q is convex and F outside it: less than half a turn).
            const glm::dvec2 centre = glm::normalize(q[0] + q[1] + q[2] + q[3]);
            double least = 0.0, greatest = 0.0;
            for (const glm::dvec2& c : q) {
                const double angle =
                    std::atan2(centre.x * c.y - centre.y * c.x, glm::dot(centre, c));
                least = std::min(least, angle);
                greatest = std::max(greatest, angle);
            }
            const auto turned = [&](double angle) {
                return glm::dvec2(centre.x * std::cos(angle) - centre.y * std::sin(angle),
                                  centre.x * std::sin(angle) + centre.y * std::cos(angle));
            };
            const glm::dvec2 first = turned(least), last = turned(greatest);
            const glm::dvec2 middle = turned(0.5 * (least + greatest));
            for (const glm::dvec3 inward :
                 {inPlane(rotatedLeft(first)), inPlane(-rotatedLeft(last))})
                planes.emplace_back(inward, -glm::dot(inward, foot));
            farthest({first, middle, last});
            // u_mid · (X - F) >= cos(half the wedge) × D_min: every direction in the wedge lies
            // within half its angle of the middle one.
            const double halfCos = std::cos(0.5 * (greatest - least));
            if (const std::optional<AffineDistance> d = horizontalDistance(w, h0, rMin)) {
                const glm::dvec3 u = inPlane(middle);
                const glm::dvec3 m = u + halfCos * d->perDepth * n;
                planes.emplace_back(m, -glm::dot(u, foot) - halfCos * d->atLastPlane +
                                           halfCos * d->perDepth * lastOffset);
            }
        }
    }
    // Unit normals, each moved out by a hair of the view's scale against rounding.
    const double slack = 1e-5 * (std::abs(h0) + glm::length(eye - foot) + 1.0);
    std::vector<glm::vec4> unit;
    for (const glm::dvec4& plane : planes) {
        const double length = glm::length(glm::dvec3(plane));
        if (length > 0.0)
            unit.emplace_back(plane / length + glm::dvec4(0.0, 0.0, 0.0, slack));
    }
    return unit;
}

std::vector<glm::vec4> chainCullingPlanes(const View& view) {
    const WarpInterfaces& w = view.warp;
    if (w.parallel || w.count == 0)
        return {};
    const glm::dvec3 eye(view.eye);
    const glm::dvec3 n0(w.planeNormal(0));
    const double h0 = glm::dot(n0, eye) + w.offsets[0];
    if (h0 <= 0.0)
        return {};
    const glm::dmat4 projection(view.projection);
    const glm::dmat4 toWorld = glm::inverse(projection * glm::dmat4(view.view));
    // glm::frustum's far distance: how far beyond the chain a traced ray is followed.
    const double reach = projection[3][2] / (projection[2][2] + 1.0);
    const glm::dvec2 grown(1.0 + 2.0 * kRegionMarginTexels / std::max(view.width, 1),
                           1.0 + 2.0 * kRegionMarginTexels / std::max(view.height, 1));
    // The ray through `ndc` (grown) as a segment beyond the last plane, if it has a path.
    const auto traced = [&](glm::dvec2 ndc) -> std::optional<std::array<glm::dvec3, 2>> {
        const glm::dvec4 near = toWorld * glm::dvec4(grown * ndc, -1.0, 1.0);
        const glm::dvec3 direction = glm::dvec3(near) / near.w - eye;
        const double towards = -glm::dot(n0, direction);
        if (!(towards > 1e-9 * glm::length(direction)))
            return std::nullopt;
        glm::dvec3 exit, bent;
        double length = 0.0;
        if (!traceChain(w, eye, eye + direction * (h0 / towards), exit, bent, length))
            return std::nullopt;
        return std::array<glm::dvec3, 2>{exit, exit + reach * glm::normalize(bent)};
    };
    // Around the image's boundary, in order; and over all of it, every ray that has a path,
    // which each plane must keep (where paths end inside the image, the boundary's rays alone
    // would not bound what is drawn).
    const glm::dvec2 corners[4] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
    std::vector<std::array<glm::dvec3, 2>> boundary, all;
    for (int side = 0; side < 4; ++side)
        for (int k = 0; k < kChainBoundaryRays; ++k)
            if (const auto ray = traced(glm::mix(corners[side], corners[(side + 1) % 4],
                                                 static_cast<double>(k) / kChainBoundaryRays)))
                boundary.push_back(*ray);
    all = boundary;
    for (int row = 1; row < kChainBoundaryRays; ++row)
        for (int column = 1; column < kChainBoundaryRays; ++column)
            if (const auto ray = traced(glm::dvec2(column, row) * (2.0 / kChainBoundaryRays) - 1.0))
                all.push_back(*ray);
    if (boundary.size() < 3)
        return {};
    glm::dvec3 inside(0.0);
    for (const auto& ray : all)
        inside += 0.5 * (ray[0] + ray[1]) / static_cast<double>(all.size());
    // Between the sampled rays the bundle bends a little past the planes (up to 2 cm in 10 m
    // on the glass cube's chains): a margin of 1 % of the reach keeps them.
    const double slack = 1e-2 * reach;
    std::vector<glm::vec4> planes;
    for (size_t i = 0; i < boundary.size(); ++i) {
        const auto& a = boundary[i];
        const auto& b = boundary[(i + 1) % boundary.size()];
        glm::dvec3 normal = glm::cross(b[0] - a[0], a[1] - a[0]);
        if (!(glm::length(normal) > 1e-12 * reach * reach))
            continue;
        normal = glm::normalize(normal);
        if (glm::dot(normal, inside - a[0]) < 0.0)
            normal = -normal;
        double offset = -glm::dot(normal, a[0]);
        for (const auto& ray : all)
            for (const glm::dvec3& x : ray)
                offset = std::max(offset, -glm::dot(normal, x));
        planes.emplace_back(glm::vec3(normal), static_cast<float>(offset + slack));
    }
    return planes;
}

std::vector<glm::vec4> cullingPlanes(const View& view) {
    std::vector<glm::vec4> planes = frustumPlanes(view.projection * view.view);
    if (view.warp.count == 0)
        return planes;
    return view.warp.parallel ? warpCullingPlanes(view, planes) : chainCullingPlanes(view);
}

std::vector<std::size_t> drawList(const Scene& scene, const std::vector<Bounds>& bounds,
                                  const View& view, float volumeTolerance) {
    return drawList(scene, bounds, view, cullingPlanes(view), volumeTolerance);
}

std::vector<std::size_t> drawList(const Scene& scene, const std::vector<Bounds>& bounds,
                                  const View& view, std::vector<glm::vec4> planes,
                                  float volumeTolerance) {
    planes.push_back(view.clipPlane);
    const Bounds* volume = view.volume >= 0 ? &bounds[view.volume] : nullptr;
    std::vector<std::pair<float, std::size_t>> visible; // (distance from the eye, instance)
    for (std::size_t i = 0; i < scene.instances.size(); ++i) {
        const Bounds& box = bounds[i];
        if (outside(box, planes) || (volume && !overlaps(box, *volume, volumeTolerance)))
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

namespace {

// Sutherland-Hodgman: `polygon` cut to the kept side of `plane` into `out`.
void clipToPlane(const std::vector<Vertex>& polygon, const glm::vec4& plane,
                 std::vector<Vertex>& out) {
    out.clear();
    const auto distance = [&](const Vertex& v) {
        return glm::dot(glm::vec3(plane), v.position) + plane.w;
    };
    const auto lexicographicLess = [](const glm::vec3& a, const glm::vec3& b) {
        return a.x != b.x ? a.x < b.x : a.y != b.y ? a.y < b.y : a.z < b.z;
    };
    for (std::size_t i = 0; i < polygon.size(); ++i) {
        const Vertex& a = polygon[i];
        const Vertex& b = polygon[(i + 1) % polygon.size()];
        const float da = distance(a), db = distance(b);
        if (da >= 0.0f)
            out.push_back(a);
        if ((da >= 0.0f) == (db >= 0.0f))
            continue;
        // From the lesser end, so that the edge seen from its other triangle is cut alike.
        const bool forward = lexicographicLess(a.position, b.position);
        const Vertex& from = forward ? a : b;
        const Vertex& to = forward ? b : a;
        const float t = (forward ? da : db) / (da - db) * (forward ? 1.0f : -1.0f);
        out.push_back({glm::mix(from.position, to.position, t), glm::mix(from.normal, to.normal, t),
                       glm::mix(from.uv, to.uv, t), glm::mix(from.color, to.color, t)});
    }
}

// Triangle `t` (its first index) of `primitive` of `instance`, in world space, cut to the
// kept side of every plane and appended to `out` as triangles; `polygon` and `cut` are
// scratch.
void appendClippedTriangle(const Instance& instance, const glm::mat3& normalMatrix,
                           const Primitive& primitive, std::size_t t,
                           const std::vector<glm::vec4>& planes, std::vector<Vertex>& out,
                           std::vector<Vertex>& polygon, std::vector<Vertex>& cut) {
    polygon.clear();
    for (std::size_t k = 0; k < 3; ++k) {
        const Vertex& v = primitive.vertices[primitive.indices[t + k]];
        polygon.push_back({glm::vec3(instance.world * glm::vec4(v.position, 1.0f)),
                           normalMatrix * v.normal, v.uv, v.color});
    }
    for (std::size_t k = 0; k < planes.size() && polygon.size() >= 3; ++k) {
        clipToPlane(polygon, planes[k], cut);
        std::swap(polygon, cut);
    }
    for (std::size_t k = 1; k + 1 < polygon.size(); ++k) {
        out.push_back(polygon[0]);
        out.push_back(polygon[k]);
        out.push_back(polygon[k + 1]);
    }
}

glm::mat3 normalMatrixOf(const Instance& instance) {
    return glm::transpose(glm::inverse(glm::mat3(instance.world)));
}

} // namespace

namespace {

// refineChainGeometry's state: the view, and each vertex's warped position in clip space,
// solved once (by the bits of its position: a midpoint is computed alike from both sides).
class ChainRefiner {
public:
    explicit ChainRefiner(const View& view)
        : view_(view), viewProjection_(view.projection * view.view),
          half_(0.5f * finalImageSize(view)),
          inside_(1.0f + 2.0f * kRegionMarginTexels / std::max(view.width, 1),
                  1.0f + 2.0f * kRegionMarginTexels / std::max(view.height, 1)) {}

    // The `count` vertices of `triangles` from `first`, three a triangle, refined into `out`.
    void refineAll(const std::vector<Vertex>& triangles, std::size_t first, std::size_t count,
                   std::vector<Vertex>& out) {
        for (std::size_t k = first; k + 2 < first + count; k += 3)
            refine(triangles[k], triangles[k + 1], triangles[k + 2], 0, out);
    }

    // Triangle (a, b, c) at `depth`, its pieces appended to `out`.
    void refine(const Vertex& a, const Vertex& b, const Vertex& c, int depth,
                std::vector<Vertex>& out) {
        const Vertex* corner[3] = {&a, &b, &c};
        Vertex middle[3];
        glm::vec4 sample[6];
        for (int e = 0; e < 3; ++e) {
            middle[e] = midpoint(*corner[e], *corner[(e + 1) % 3]);
            sample[e] = clip(corner[e]->position);
            sample[3 + e] = clip(middle[e].position);
        }
        if (outsideImage(sample))
            return;
        bool split[3];
        int splits = 0;
        for (int e = 0; e < 3; ++e) {
            split[e] = depth < kMaxRefineDepth && worthSplitting(sample[e], sample[(e + 1) % 3]);
            splits += split[e] ? 1 : 0;
        }
        const auto piece = [&](const Vertex& p, const Vertex& q, const Vertex& r) {
            refine(p, q, r, depth + 1, out);
        };
        if (splits == 0) {
            out.insert(out.end(), {a, b, c});
        } else if (splits == 3) {
            piece(a, middle[0], middle[2]);
            piece(middle[0], b, middle[1]);
            piece(middle[2], middle[1], c);
            piece(middle[0], middle[1], middle[2]);
        } else {
            // Edge e (corner e to e + 1) is split, and with two splits edge e + 1 too.
            int e = 0;
            while (!split[e] || (splits == 2 && !split[(e + 1) % 3]))
                ++e;
            const Vertex& p = *corner[e];
            const Vertex& q = *corner[(e + 1) % 3];
            const Vertex& r = *corner[(e + 2) % 3];
            if (splits == 1) {
                piece(p, middle[e], r);
                piece(middle[e], q, r);
            } else {
                const Vertex& m = middle[e];
                const Vertex& n = middle[(e + 1) % 3];
                piece(p, m, r);
                piece(m, q, n);
                piece(m, n, r);
            }
        }
    }

private:
    static Vertex midpoint(const Vertex& a, const Vertex& b) {
        // a + b == b + a in floating point: the same midpoint from either side.
        return {0.5f * (a.position + b.position), 0.5f * (a.normal + b.normal),
                0.5f * (a.uv + b.uv), 0.5f * (a.color + b.color)};
    }

    glm::vec4 clip(const glm::vec3& x) {
        const std::array<std::uint32_t, 3> key = {std::bit_cast<std::uint32_t>(x.x),
                                                  std::bit_cast<std::uint32_t>(x.y),
                                                  std::bit_cast<std::uint32_t>(x.z)};
        const auto found = solved_.find(key);
        if (found != solved_.end())
            return found->second;
        const glm::vec4 c =
            viewProjection_ * glm::vec4(refractedPath(view_.warp, view_.eye, x).warped, 1.0f);
        solved_.emplace(key, c);
        return c;
    }

    // An edge from a to b (clip space) worth halving: long on screen with an end off the
    // image, or reaching behind the eye.
    bool worthSplitting(const glm::vec4& a, const glm::vec4& b) const {
        if (a.w <= 1e-6f || b.w <= 1e-6f)
            return true;
        const glm::vec2 na = glm::vec2(a) / a.w, nb = glm::vec2(b) / b.w;
        const auto off = [&](const glm::vec2& n) {
            return std::abs(n.x) > inside_.x || std::abs(n.y) > inside_.y;
        };
        return glm::length(half_ * (na - nb)) > kRefineEdgePixels && (off(na) || off(nb));
    }

    // warp.tesc's outsideFrustum: corners 0-2 and edge midpoints 3-5 all beyond one side of
    // the image by more than twice the edges bend.
    static bool outsideImage(const glm::vec4 (&c)[6]) {
        float bend = 0.0f;
        for (int e = 0; e < 3; ++e) {
            const glm::vec4 a = c[e], b = c[(e + 1) % 3], m = c[3 + e];
            if (a.w <= 1e-6f || b.w <= 1e-6f || m.w <= 1e-6f)
                return false;
            bend = std::max(bend, glm::length(glm::vec2(m) / m.w -
                                              0.5f * (glm::vec2(a) / a.w + glm::vec2(b) / b.w)));
        }
        const float margin = 2.0f * bend;
        for (int axis = 0; axis < 2; ++axis)
            for (const float sign : {-1.0f, 1.0f}) {
                bool all = true;
                for (int i = 0; i < 6 && all; ++i)
                    all = sign * c[i][axis] / c[i].w > 1.0f + margin;
                if (all)
                    return true;
            }
        return false;
    }

    struct KeyHash {
        std::size_t operator()(const std::array<std::uint32_t, 3>& k) const {
            return (static_cast<std::size_t>(k[0]) * 73856093u) ^
                   (static_cast<std::size_t>(k[1]) * 19349663u) ^
                   (static_cast<std::size_t>(k[2]) * 83492791u);
        }
    };

    const View& view_;
    const glm::mat4 viewProjection_;
    const glm::vec2 half_;   // half the image, final-image pixels
    const glm::vec2 inside_; // the image grown by kRegionMarginTexels, in NDC
    std::unordered_map<std::array<std::uint32_t, 3>, glm::vec4, KeyHash> solved_;
};

} // namespace

ClippedGeometry refineChainGeometry(const View& view, const ClippedGeometry& geometry) {
    ChainRefiner refiner(view);
    ClippedGeometry refined;
    for (const ClippedDraw& draw : geometry.draws) {
        ClippedDraw piece = draw;
        piece.first = refined.vertices.size();
        refiner.refineAll(geometry.vertices, draw.first, draw.count, refined.vertices);
        piece.count = refined.vertices.size() - piece.first;
        if (piece.count > 0)
            refined.draws.push_back(piece);
    }
    return refined;
}

std::vector<Vertex> refineChainTriangles(const View& view, const std::vector<Vertex>& triangles) {
    ChainRefiner refiner(view);
    std::vector<Vertex> refined;
    refiner.refineAll(triangles, 0, triangles.size(), refined);
    return refined;
}

std::vector<Vertex> clipPortal(const Scene& scene, const Portal& portal,
                               const std::vector<glm::vec4>& planes) {
    const Instance& instance = scene.instances[portal.instance];
    const Primitive& primitive = scene.meshes[instance.mesh].primitives[portal.primitive];
    const glm::mat3 normalMatrix = normalMatrixOf(instance);
    std::vector<Vertex> out, polygon, cut;
    for (const std::uint32_t t : portal.triangles)
        appendClippedTriangle(instance, normalMatrix, primitive, 3 * std::size_t{t}, planes, out,
                              polygon, cut);
    return out;
}

ClippedGeometry clipGeometry(const Scene& scene, const std::vector<std::size_t>& list,
                             const std::vector<glm::vec4>& planes) {
    ClippedGeometry clipped;
    std::vector<Vertex> polygon, cut;
    for (const std::size_t i : list) {
        const Instance& instance = scene.instances[i];
        const glm::mat3 normalMatrix = normalMatrixOf(instance);
        const Mesh& mesh = scene.meshes[instance.mesh];
        for (std::size_t p = 0; p < mesh.primitives.size(); ++p) {
            const Primitive& primitive = mesh.primitives[p];
            const MaterialKind kind = scene.materials[primitive.material].kind;
            if (kind == MaterialKind::Mirror || kind == MaterialKind::Glass)
                continue;
            ClippedDraw draw{i, p, clipped.vertices.size(), 0};
            for (std::size_t t = 0; t + 2 < primitive.indices.size(); t += 3)
                appendClippedTriangle(instance, normalMatrix, primitive, t, planes,
                                      clipped.vertices, polygon, cut);
            draw.count = clipped.vertices.size() - draw.first;
            if (draw.count > 0)
                clipped.draws.push_back(draw);
        }
    }
    return clipped;
}

} // namespace vitrum
