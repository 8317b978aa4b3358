// Camera and transform helpers: GL clip-space conventions (right-handed eye space looking down
// -Z, depth in [-1, 1]).
#pragma once

#include <glm/glm.hpp>

#include <optional>

namespace vitrum {

// The rotation and translation of `m` with any scale or shear removed (columns orthonormalised
// in the order Z, Y, X, so a camera keeps its view direction exactly).
glm::mat4 rigidPart(const glm::mat4& m);

// glTF's perspective projection; `zfar` absent gives the infinite projection of the glTF spec.
glm::mat4 perspectiveProjection(float yfov, float aspect, float znear, std::optional<float> zfar);

// True when every element is finite.
bool isFinite(const glm::mat4& m);

} // namespace vitrum
