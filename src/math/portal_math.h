// The portal view modes of the paper's Section 4 as world-space transforms, and the polygon and
// frustum helpers the planner needs. World space is metres; a view matrix maps world to eye
// space (GL conventions: the eye looks down -Z).
#pragma once

#include "vitrum/geometry.h"

#include <glm/glm.hpp>

#include <optional>
#include <vector>

namespace vitrum {

// The reflection in `plane` (Eq. 8): x' = x - 2 (n·x + d) n. Its own inverse; determinant -1.
glm::mat4 mirrorMatrix(const Plane& plane);

// Snell's law (Eqs. 10-12): the refracted direction of the unit direction `v` meeting a surface
// whose unit normal `n` faces against it (n·v < 0), for the index ratio eta = n1 / n2. Empty
// under total internal reflection.
std::optional<glm::vec3> refractDirection(const glm::vec3& v, const glm::vec3& n, float eta);

// The rotation taking unit vector `from` onto unit vector `to`, about their common
// perpendicular (the identity when they are equal).
glm::mat3 rotationBetween(const glm::vec3& from, const glm::vec3& to);

// A refraction portal's observer transform T for an eye at `eye` looking through the point `p`
// of the plane whose unit normal `n` faces the eye, with eta = n1 / n2 (Eqs. 10-13): the eye
// turns about `p` by the rotation from Vi = p - eye to Vref, and moves to
// O' = p - distanceScale |Vi| Vref (1 for the paper's mode, n2/n1 for `axis`). The transform
// maps the real camera's frame onto the virtual one; empty under total internal reflection.
std::optional<glm::mat4> refractionTransform(const glm::vec3& eye, const glm::vec3& p,
                                             const glm::vec3& n, float eta,
                                             float distanceScale = 1.0f);

// The paraxial image of what lies behind a flat interface: a scale by `factor` (n1/n2) along
// the plane's normal, about the plane.
glm::mat4 apparentDepthMatrix(const Plane& plane, float factor);

// Schlick's approximation and the exact dielectric Fresnel reflectance for light crossing from
// index n1 into n2 with cos θ1 = `cosIncident` (> 0). Both return 1 under total internal
// reflection; Schlick takes its cosine on the less dense side.
float schlickFresnel(float cosIncident, float n1, float n2);
bool totalInternalReflection(float cosIncident, float n1, float n2);
float exactFresnel(float cosIncident, float n1, float n2);

// Clips a convex polygon to the half-space dot(plane, (x, 1)) >= 0 (Sutherland-Hodgman).
std::vector<glm::vec3> clipPolygon(const std::vector<glm::vec3>& polygon, const glm::vec4& plane);

// The six planes of a view-projection matrix's frustum in the space the matrix maps from,
// each as (n, d) with the inside where dot(n, x) + d >= 0 (Gribb & Hartmann).
std::vector<glm::vec4> frustumPlanes(const glm::mat4& viewProjection);

// A polygon's area after projection by `viewProjection`, in pixels of a width × height
// image; corners must lie in front of the eye (clip w > 0).
float projectedArea(const std::vector<glm::vec3>& polygon, const glm::mat4& viewProjection,
                    int width, int height);

} // namespace vitrum
