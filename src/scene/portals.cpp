// Portal extraction (SCENES.md "Portals"): every connected group of coplanar faces of a mirror
// or glass mesh becomes one flat polygon with one plane.
#include "scene/volumes.h"
#include "scene/welder.h"
#include "vitrum/log.h"
#include "vitrum/scene_io.h"

#include <glm/gtc/constants.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <unordered_map>
#include <vector>

namespace vitrum {
namespace {

// SCENES.md's tolerances: normals within 1e-4 rad, offsets within 1e-5 of the scene's extent.
constexpr float kNormalTolerance = 1e-4f;
constexpr float kOffsetTolerance = 1e-5f;

// A triangle in world space with corners welded to shared ids, wound counter-clockwise about
// its normal.
struct WorldTriangle {
    std::uint32_t corner[3];
    glm::vec3 normal;
    float area;
};

std::uint64_t edgeKey(std::uint32_t a, std::uint32_t b) {
    return (static_cast<std::uint64_t>(std::min(a, b)) << 32) | std::max(a, b);
}

// Drops outline corners whose neighbours are collinear with them.
std::vector<glm::vec3> withoutCollinearCorners(const std::vector<glm::vec3>& loop,
                                               float tolerance) {
    std::vector<glm::vec3> out;
    const size_t n = loop.size();
    for (size_t i = 0; i < n; ++i) {
        const glm::vec3& prev = loop[(i + n - 1) % n];
        const glm::vec3& next = loop[(i + 1) % n];
        const glm::vec3 a = loop[i] - prev;
        const glm::vec3 b = next - loop[i];
        const float la = glm::length(a), lb = glm::length(b);
        if (la <= tolerance || lb <= tolerance)
            continue;
        if (glm::length(glm::cross(a / la, b / lb)) > 1e-5f)
            out.push_back(loop[i]);
    }
    return out;
}

float loopArea(const std::vector<glm::vec3>& loop, const glm::vec3& normal) {
    glm::vec3 sum(0.0f);
    for (size_t i = 0; i < loop.size(); ++i)
        sum += glm::cross(loop[i], loop[(i + 1) % loop.size()]);
    return 0.5f * glm::dot(sum, normal);
}

// The outer boundary of a group: its boundary edges (used by one triangle of the group),
// chained into loops; the loop of largest area wins (inner loops are holes).
std::vector<glm::vec3> outerOutline(const std::vector<WorldTriangle>& triangles,
                                    const std::vector<std::uint32_t>& group, const Welder& welder,
                                    const glm::vec3& normal, float tolerance) {
    std::unordered_map<std::uint64_t, int> uses;
    for (std::uint32_t t : group)
        for (int e = 0; e < 3; ++e)
            ++uses[edgeKey(triangles[t].corner[e], triangles[t].corner[(e + 1) % 3])];
    std::multimap<std::uint32_t, std::uint32_t> next;
    for (std::uint32_t t : group)
        for (int e = 0; e < 3; ++e) {
            const std::uint32_t a = triangles[t].corner[e], b = triangles[t].corner[(e + 1) % 3];
            if (uses[edgeKey(a, b)] == 1)
                next.emplace(a, b);
        }
    std::vector<glm::vec3> best;
    float bestArea = 0.0f;
    while (!next.empty()) {
        std::vector<glm::vec3> loop;
        const std::uint32_t start = next.begin()->first;
        std::uint32_t at = start;
        while (true) {
            auto it = next.find(at);
            if (it == next.end())
                break;
            loop.push_back(welder.position(at));
            at = it->second;
            next.erase(it);
            if (at == start)
                break;
        }
        const float area = loopArea(loop, normal);
        if (area > bestArea) {
            bestArea = area;
            best = std::move(loop);
        }
    }
    return withoutCollinearCorners(best, tolerance);
}

void extractPortals(Scene& scene) {
    scene.portals.clear();
    const float extent = std::max(scene.bounds().extent(), 1e-3f);
    const float offsetTolerance = kOffsetTolerance * extent;
    // The angle test uses the sine: cos(1e-4) rounds to 1 in float.
    const float sinNormalTolerance = std::sin(kNormalTolerance);

    for (size_t i = 0; i < scene.instances.size(); ++i) {
        const Instance& instance = scene.instances[i];
        const Mesh& mesh = scene.meshes[instance.mesh];
        const bool mirrored = glm::determinant(glm::mat3(instance.world)) < 0.0f;
        int portalsOfInstance = 0;
        for (size_t p = 0; p < mesh.primitives.size(); ++p) {
            const Primitive& primitive = mesh.primitives[p];
            const Material& material = scene.materials[primitive.material];
            if (material.kind != MaterialKind::Mirror && material.kind != MaterialKind::Glass)
                continue;

            // World triangles, welded; degenerate ones belong to no portal.
            Welder welder(offsetTolerance * 0.1f);
            std::vector<WorldTriangle> triangles(primitive.indices.size() / 3);
            std::vector<bool> usable(triangles.size(), false);
            for (size_t t = 0; t < triangles.size(); ++t) {
                glm::vec3 corner[3];
                for (int k = 0; k < 3; ++k)
                    corner[k] = glm::vec3(
                        instance.world *
                        glm::vec4(primitive.vertices[primitive.indices[3 * t + k]].position, 1.0f));
                if (mirrored)
                    std::swap(corner[1], corner[2]);
                const glm::vec3 c = glm::cross(corner[1] - corner[0], corner[2] - corner[0]);
                const float doubleArea = glm::length(c);
                for (int k = 0; k < 3; ++k)
                    triangles[t].corner[k] = welder.id(corner[k]);
                triangles[t].area = 0.5f * doubleArea;
                const bool distinct = triangles[t].corner[0] != triangles[t].corner[1] &&
                                      triangles[t].corner[1] != triangles[t].corner[2] &&
                                      triangles[t].corner[0] != triangles[t].corner[2];
                if (distinct && doubleArea > 1e-12f * extent * extent) {
                    triangles[t].normal = c / doubleArea;
                    usable[t] = true;
                }
            }
            const auto degenerate = std::count(usable.begin(), usable.end(), false);
            if (degenerate > 0)
                log(LogLevel::Warning, scene.source + ": " + instance.name + ": " +
                                           std::to_string(degenerate) + " zero-area faces of its " +
                                           toString(material.kind) +
                                           " mesh belong to no portal; skipped");
            std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> edgeTriangles;
            for (std::uint32_t t = 0; t < triangles.size(); ++t)
                if (usable[t])
                    for (int e = 0; e < 3; ++e)
                        edgeTriangles[edgeKey(triangles[t].corner[e],
                                              triangles[t].corner[(e + 1) % 3])]
                            .push_back(t);

            // Grow each group from a seed across shared edges while faces stay in its plane.
            std::vector<bool> assigned(triangles.size(), false);
            for (std::uint32_t seed = 0; seed < triangles.size(); ++seed) {
                if (!usable[seed] || assigned[seed])
                    continue;
                const glm::vec3 seedNormal = triangles[seed].normal;
                const Plane seedPlane =
                    Plane::fromPointNormal(welder.position(triangles[seed].corner[0]), seedNormal);
                std::vector<std::uint32_t> group{seed};
                assigned[seed] = true;
                for (size_t g = 0; g < group.size(); ++g) {
                    const WorldTriangle& tri = triangles[group[g]];
                    for (int e = 0; e < 3; ++e) {
                        for (std::uint32_t n :
                             edgeTriangles[edgeKey(tri.corner[e], tri.corner[(e + 1) % 3])]) {
                            const glm::vec3& normal = triangles[n].normal;
                            if (assigned[n] || glm::dot(normal, seedNormal) <= 0.0f ||
                                glm::length(glm::cross(normal, seedNormal)) > sinNormalTolerance)
                                continue;
                            bool inPlane = true;
                            for (int k = 0; k < 3; ++k)
                                inPlane &= std::abs(seedPlane.signedDistance(welder.position(
                                               triangles[n].corner[k]))) <= offsetTolerance;
                            if (!inPlane)
                                continue;
                            assigned[n] = true;
                            group.push_back(n);
                        }
                    }
                }

                Portal portal;
                portal.kind =
                    material.kind == MaterialKind::Mirror ? PortalKind::Mirror : PortalKind::Glass;
                portal.instance = static_cast<int>(i);
                portal.primitive = static_cast<int>(p);
                portal.material = primitive.material;
                glm::vec3 weightedNormal(0.0f), weightedCentroid(0.0f);
                for (std::uint32_t t : group) {
                    const WorldTriangle& tri = triangles[t];
                    const glm::vec3 centre =
                        (welder.position(tri.corner[0]) + welder.position(tri.corner[1]) +
                         welder.position(tri.corner[2])) /
                        3.0f;
                    weightedNormal += tri.area * tri.normal;
                    weightedCentroid += tri.area * centre;
                    portal.area += tri.area;
                }
                std::sort(group.begin(), group.end());
                portal.triangles = group;
                portal.centroid = weightedCentroid / portal.area;
                portal.plane =
                    Plane::fromPointNormal(portal.centroid, glm::normalize(weightedNormal));
                portal.outline =
                    outerOutline(triangles, group, welder, portal.plane.normal, offsetTolerance);
                portal.volume = material.isVolume();
                portal.ior = portal.volume ? material.ior : 1.0f;
                if (portal.outline.size() < 3) {
                    log(LogLevel::Warning, scene.source + ": " + instance.name +
                                               ": a portal face group has no outline; skipped");
                    continue;
                }
                portal.name = instance.name + "#" + std::to_string(portalsOfInstance++);
                scene.portals.push_back(std::move(portal));
            }
        }
    }
}

} // namespace

Status finalizeScene(Scene& scene) {
    if (Status volumes = checkVolumes(scene); !volumes)
        return volumes;
    extractPortals(scene);
    if (scene.cells.empty()) {
        scene.cells.push_back(Cell{"", scene.bounds(), false});
        for (Instance& instance : scene.instances)
            instance.cell = 0;
    }
    return {};
}

} // namespace vitrum
