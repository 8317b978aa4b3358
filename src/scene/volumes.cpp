#include "scene/volumes.h"

#include "scene/gltf_refusal.h"
#include "scene/welder.h"
#include "vitrum/geometry.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <unordered_map>
#include <vector>

namespace vitrum {
namespace {

// SCENES.md's offset tolerance: 1e-5 of the scene's extent.
constexpr float kOffsetTolerance = 1e-5f;

struct Volume {
    int instance = -1;
    std::vector<glm::vec3> corners;                  // welded, world space
    std::vector<std::array<std::uint32_t, 3>> faces; // wound as the renderer sees them
    Bounds bounds;
};

std::string point(const glm::vec3& p) {
    char text[96];
    std::snprintf(text, sizeof text, "(%.4g, %.4g, %.4g)", p.x, p.y, p.z);
    return text;
}

// As the loader names the node (`nodes[3] "cube"`); an instance made in code by its name.
std::string instanceName(const Scene& scene, int instance) {
    const Instance& i = scene.instances[static_cast<size_t>(instance)];
    if (i.node < 0)
        return gltf::quoted(i.name);
    // An unnamed node's instance is named "nodes[i]" already.
    const std::string node = gltf::objectName("nodes", static_cast<size_t>(i.node));
    return gltf::objectName("nodes", static_cast<size_t>(i.node), i.name == node ? "" : i.name);
}

// The instance's faces of glass volume materials, welded; degenerate faces dropped.
Volume volumeOf(const Scene& scene, size_t instanceIndex, float weld) {
    const Instance& instance = scene.instances[instanceIndex];
    const Mesh& mesh = scene.meshes[static_cast<size_t>(instance.mesh)];
    const bool mirrored = glm::determinant(glm::mat3(instance.world)) < 0.0f;
    Volume volume;
    volume.instance = static_cast<int>(instanceIndex);
    Welder welder(weld);
    for (const Primitive& primitive : mesh.primitives) {
        if (!scene.materials[static_cast<size_t>(primitive.material)].isVolume())
            continue;
        for (size_t t = 0; t + 2 < primitive.indices.size(); t += 3) {
            std::array<std::uint32_t, 3> face{};
            for (int k = 0; k < 3; ++k) {
                const glm::vec3 p(
                    instance.world *
                    glm::vec4(primitive.vertices[primitive.indices[t + k]].position, 1.0f));
                face[static_cast<size_t>(k)] = welder.id(p);
            }
            if (mirrored)
                std::swap(face[1], face[2]);
            if (face[0] != face[1] && face[1] != face[2] && face[0] != face[2])
                volume.faces.push_back(face);
        }
    }
    for (std::uint32_t id = 0; id < welder.size(); ++id) {
        volume.corners.push_back(welder.position(id));
        volume.bounds.add(volume.corners.back());
    }
    return volume;
}

std::uint64_t directed(std::uint32_t from, std::uint32_t to) {
    return static_cast<std::uint64_t>(from) << 32 | to;
}

// Each edge of a closed, consistently wound mesh is crossed once each way.
Status checkClosed(const Volume& v, const std::string& object) {
    std::unordered_map<std::uint64_t, int> edges;
    for (const auto& f : v.faces)
        for (int k = 0; k < 3; ++k)
            ++edges[directed(f[static_cast<size_t>(k)], f[static_cast<size_t>((k + 1) % 3)])];
    for (const auto& f : v.faces)
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t a = f[static_cast<size_t>(k)],
                                b = f[static_cast<size_t>((k + 1) % 3)];
            const int along = edges[directed(a, b)];
            const auto back = edges.find(directed(b, a));
            const int against = back == edges.end() ? 0 : back->second;
            const std::string edge =
                "the edge from " + point(v.corners[a]) + " to " + point(v.corners[b]);
            if (along + against == 1)
                return Error{object + ": its glass volume is not closed: " + edge +
                             " borders one face only (SCENES.md: a volume is a closed mesh)"};
            if (along + against > 2)
                return Error{object + ": its glass volume is not a closed surface: " +
                             std::to_string(along + against) + " faces meet at " + edge};
            if (along != 1)
                return Error{object +
                             ": its glass volume's faces wind both ways: the two faces "
                             "at " +
                             edge + " wind the same way, so one of them faces inwards"};
        }
    return {};
}

// Six times the enclosed volume, by the divergence theorem: positive when the faces wind
// outwards.
double signedVolume6(const Volume& v) {
    double sum = 0.0;
    for (const auto& f : v.faces) {
        const glm::dvec3 a(v.corners[f[0]]), b(v.corners[f[1]]), c(v.corners[f[2]]);
        sum += glm::dot(a, glm::cross(b, c));
    }
    return sum;
}

// The closest point of triangle abc to p (Ericson, Real-Time Collision Detection 5.1.5).
glm::vec3 closestOnTriangle(const glm::vec3& p, const glm::vec3& a, const glm::vec3& b,
                            const glm::vec3& c) {
    const glm::vec3 ab = b - a, ac = c - a, ap = p - a;
    const float d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
    if (d1 <= 0.0f && d2 <= 0.0f)
        return a;
    const glm::vec3 bp = p - b;
    const float d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
    if (d3 >= 0.0f && d4 <= d3)
        return b;
    const float vc = d1 * d4 - d3 * d2;
    if (vc <= 0.0f && d1 >= 0.0f && d3 <= 0.0f)
        return a + ab * (d1 / (d1 - d3));
    const glm::vec3 cp = p - c;
    const float d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
    if (d6 >= 0.0f && d5 <= d6)
        return c;
    const float vb = d5 * d2 - d1 * d6;
    if (vb <= 0.0f && d2 >= 0.0f && d6 <= 0.0f)
        return a + ac * (d2 / (d2 - d6));
    const float va = d3 * d6 - d5 * d4;
    if (va <= 0.0f && (d4 - d3) >= 0.0f && (d5 - d6) >= 0.0f)
        return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
    const float denominator = 1.0f / (va + vb + vc);
    return a + ab * (vb * denominator) + ac * (vc * denominator);
}

// Where the segment from p to q crosses triangle abc strictly inside both, as the segment's
// parameter; negative for none (Moller-Trumbore).
float segmentCrossing(const glm::vec3& p, const glm::vec3& q, const glm::vec3& a,
                      const glm::vec3& b, const glm::vec3& c) {
    const glm::vec3 d = q - p, e1 = b - a, e2 = c - a;
    const glm::vec3 h = glm::cross(d, e2);
    const float det = glm::dot(e1, h);
    if (std::abs(det) < 1e-20f)
        return -1.0f;
    const float f = 1.0f / det;
    const glm::vec3 s = p - a;
    const float u = f * glm::dot(s, h);
    if (u <= 0.0f || u >= 1.0f)
        return -1.0f;
    const glm::vec3 r = glm::cross(s, e1);
    const float w = f * glm::dot(d, r);
    if (w <= 0.0f || u + w >= 1.0f)
        return -1.0f;
    const float t = f * glm::dot(e2, r);
    return t > 0.0f && t < 1.0f ? t : -1.0f;
}

// Whether p lies inside the closed volume: faces crossed by a ray from p, counted (a skewed
// direction, so that the ray meets no edge of an axis-aligned mesh).
bool inside(const Volume& v, const glm::vec3& p) {
    const glm::vec3 far = p + glm::vec3(0.5773f, 0.5779f, 0.5768f) * 1e4f *
                                  std::max(1.0f, glm::length(v.bounds.max - v.bounds.min));
    int crossings = 0;
    for (const auto& f : v.faces)
        crossings +=
            segmentCrossing(p, far, v.corners[f[0]], v.corners[f[1]], v.corners[f[2]]) >= 0.0f;
    return crossings % 2 == 1;
}

bool overlap(const Bounds& a, const Bounds& b, float by) {
    return glm::all(glm::lessThanEqual(a.min - by, b.max)) &&
           glm::all(glm::lessThanEqual(b.min - by, a.max));
}

// How volume a meets volume b, if it does: a corner of a on or inside b, or an edge of a
// through a face of b.
std::string meeting(const Volume& a, const Volume& b, float tolerance) {
    for (const glm::vec3& p : a.corners) {
        if (!overlap(Bounds{p, p}, b.bounds, tolerance))
            continue;
        for (const auto& f : b.faces)
            if (glm::distance(p, closestOnTriangle(p, b.corners[f[0]], b.corners[f[1]],
                                                   b.corners[f[2]])) <= tolerance)
                return "touches it at " + point(p);
        if (inside(b, p))
            return "lies inside it (its corner " + point(p) + ")";
    }
    for (const auto& f : a.faces)
        for (int k = 0; k < 3; ++k) {
            const glm::vec3& p = a.corners[f[static_cast<size_t>(k)]];
            const glm::vec3& q = a.corners[f[static_cast<size_t>((k + 1) % 3)]];
            Bounds edge;
            edge.add(p);
            edge.add(q);
            if (!overlap(edge, b.bounds, tolerance))
                continue;
            for (const auto& g : b.faces) {
                const float t =
                    segmentCrossing(p, q, b.corners[g[0]], b.corners[g[1]], b.corners[g[2]]);
                if (t >= 0.0f)
                    return "crosses it at " + point(p + t * (q - p));
            }
        }
    return {};
}

} // namespace

Status checkVolumes(const Scene& scene) {
    const float extent = std::max(scene.bounds().extent(), 1e-3f);
    const float tolerance = kOffsetTolerance * extent;
    std::vector<Volume> volumes;
    for (size_t i = 0; i < scene.instances.size(); ++i) {
        Volume v = volumeOf(scene, i, 0.1f * tolerance);
        if (v.faces.empty())
            continue;
        const std::string object = scene.source + ": " + instanceName(scene, v.instance);
        if (Status closed = checkClosed(v, object); !closed)
            return closed;
        const double volume = signedVolume6(v) / 6.0;
        const glm::vec3 size = v.bounds.max - v.bounds.min;
        if (std::abs(volume) <= 1e-9 * static_cast<double>(size.x) * size.y * size.z ||
            volume == 0.0)
            return Error{object + ": its glass volume encloses no volume (its faces are flat)"};
        if (volume < 0.0)
            return Error{object + ": its glass volume is inside out: its faces wind inwards, " +
                         "so its outside would be within it (SCENES.md: the outside is the side "
                         "its normals point to)"};
        volumes.push_back(std::move(v));
    }
    for (size_t i = 0; i < volumes.size(); ++i)
        for (size_t j = i + 1; j < volumes.size(); ++j) {
            const Volume& a = volumes[i];
            const Volume& b = volumes[j];
            if (!overlap(a.bounds, b.bounds, tolerance))
                continue;
            std::string how = meeting(a, b, tolerance);
            const Volume* first = &a;
            const Volume* second = &b;
            if (how.empty()) {
                how = meeting(b, a, tolerance);
                std::swap(first, second);
            }
            if (!how.empty())
                return Error{scene.source + ": " + instanceName(scene, first->instance) +
                             ": its glass volume meets that of " +
                             instanceName(scene, second->instance) + ": " + how +
                             " (SCENES.md: volumes do not nest or touch)"};
        }
    return {};
}

} // namespace vitrum
