#include "math/camera_math.h"

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace vitrum {
namespace {

void expectNear(const glm::mat4& a, const glm::mat4& b, float tolerance) {
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            EXPECT_NEAR(a[c][r], b[c][r], tolerance) << "element [" << c << "][" << r << "]";
}

TEST(CameraMath, RigidPartRemovesScaleAndKeepsViewDirection) {
    const glm::mat4 rigid = glm::rotate(glm::translate(glm::mat4(1.0f), {1.0f, 2.0f, 3.0f}), 0.7f,
                                        glm::normalize(glm::vec3(1.0f, 1.0f, 0.0f)));
    const glm::mat4 scaled = glm::scale(rigid, {2.0f, 3.0f, 0.5f});
    expectNear(rigidPart(scaled), rigid, 1e-5f);
}

TEST(CameraMath, FinitePerspectiveMatchesGlm) {
    expectNear(perspectiveProjection(0.9f, 1.5f, 0.1f, 40.0f),
               glm::perspective(0.9f, 1.5f, 0.1f, 40.0f), 1e-6f);
}

TEST(CameraMath, InfinitePerspectiveMapsNearToMinusOneAndFarToOne) {
    const glm::mat4 p = perspectiveProjection(1.0f, 1.0f, 0.25f, std::nullopt);
    const glm::vec4 nearPoint = p * glm::vec4(0.0f, 0.0f, -0.25f, 1.0f);
    const glm::vec4 farPoint = p * glm::vec4(0.0f, 0.0f, -1e7f, 1.0f);
    EXPECT_NEAR(nearPoint.z / nearPoint.w, -1.0f, 1e-6f);
    EXPECT_NEAR(farPoint.z / farPoint.w, 1.0f, 1e-6f);
}

TEST(CameraMath, PerspectiveYfovSpansTheViewportHeight) {
    // A point at the top edge of a 90° field of view lands on NDC y = 1.
    const glm::mat4 p = perspectiveProjection(glm::radians(90.0f), 2.0f, 0.1f, 10.0f);
    const glm::vec4 top = p * glm::vec4(0.0f, 1.0f, -1.0f, 1.0f);
    const glm::vec4 right = p * glm::vec4(2.0f, 0.0f, -1.0f, 1.0f);
    EXPECT_NEAR(top.y / top.w, 1.0f, 1e-6f);
    EXPECT_NEAR(right.x / right.w, 1.0f, 1e-6f);
}

TEST(CameraMath, IsFiniteFindsNaNAndInfinity) {
    glm::mat4 m(1.0f);
    EXPECT_TRUE(isFinite(m));
    m[3][1] = std::numeric_limits<float>::quiet_NaN();
    EXPECT_FALSE(isFinite(m));
    m[3][1] = std::numeric_limits<float>::infinity();
    EXPECT_FALSE(isFinite(m));
}

} // namespace
} // namespace vitrum
