// Small geometric value types shared by the scene model, the planner and the renderers.
// All positions are in metres, in world space unless a name says otherwise.
#pragma once

#include <glm/glm.hpp>

#include <cstdio>
#include <limits>
#include <string>

namespace vitrum {

// The plane n·x + d = 0 with |n| = 1; its front is the side n points to.
struct Plane {
    glm::vec3 normal{0.0f, 1.0f, 0.0f};
    float d = 0.0f;

    float signedDistance(const glm::vec3& p) const { return glm::dot(normal, p) + d; }
    static Plane fromPointNormal(const glm::vec3& point, const glm::vec3& unitNormal) {
        return {unitNormal, -glm::dot(unitNormal, point)};
    }
};

// Axis-aligned box; empty until a point is added.
struct Bounds {
    glm::vec3 min{std::numeric_limits<float>::max()};
    glm::vec3 max{-std::numeric_limits<float>::max()};

    bool empty() const { return min.x > max.x; }
    void add(const glm::vec3& p) {
        min = glm::min(min, p);
        max = glm::max(max, p);
    }
    void add(const Bounds& b) {
        if (!b.empty()) {
            add(b.min);
            add(b.max);
        }
    }
    bool contains(const glm::vec3& p) const {
        return glm::all(glm::greaterThanEqual(p, min)) && glm::all(glm::lessThanEqual(p, max));
    }
    glm::vec3 center() const { return 0.5f * (min + max); }
    // Length of the diagonal: the scene's extent that SCENES.md's tolerances are relative to.
    float extent() const { return empty() ? 0.0f : glm::length(max - min); }
};

// A number as a user would type it, for messages: "0.5", "nan", "1e+30".
inline std::string formatNumber(double value) {
    char text[32];
    std::snprintf(text, sizeof text, "%g", value);
    return text;
}

// "(x, y, z)" with three decimals (millimetres for positions), for people to read.
inline std::string formatVec3(const glm::vec3& v) {
    char text[96];
    std::snprintf(text, sizeof text, "(%.3f, %.3f, %.3f)", v.x, v.y, v.z);
    return text;
}

} // namespace vitrum
