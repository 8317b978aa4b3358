// The portal view modes against values worked out by hand from the paper's Eqs. 8-13.
#include "math/portal_math.h"

#include <glm/gtc/constants.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

namespace vitrum {
namespace {

constexpr float kPi = glm::pi<float>();

void expectNear(glm::vec3 actual, glm::vec3 expected, float tolerance = 1e-5f) {
    EXPECT_NEAR(actual.x, expected.x, tolerance);
    EXPECT_NEAR(actual.y, expected.y, tolerance);
    EXPECT_NEAR(actual.z, expected.z, tolerance);
}

glm::vec3 apply(const glm::mat4& m, glm::vec3 p) { return glm::vec3(m * glm::vec4(p, 1.0f)); }

TEST(MirrorMatrix, ReflectsPointsAcrossAKnownPlane) {
    const Plane plane{{0.0f, 0.0f, 1.0f}, -1.0f}; // z = 1
    const glm::mat4 m = mirrorMatrix(plane);
    expectNear(apply(m, {2.0f, 3.0f, 5.0f}), {2.0f, 3.0f, -3.0f});
    expectNear(apply(m, {0.5f, 0.0f, 1.0f}), {0.5f, 0.0f, 1.0f}); // on the plane: fixed
    EXPECT_NEAR(glm::determinant(m), -1.0f, 1e-6f);
    const glm::mat4 twice = m * m;
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            EXPECT_NEAR(twice[c][r], c == r ? 1.0f : 0.0f, 1e-6f);
}

TEST(MirrorMatrix, MirroredCameraSitsBehindThePlaneLookingBack) {
    // Plane x + y = 2 (normal (1, 1, 0) / sqrt 2); the eye (0, 0, 0) mirrors to (2, 2, 0), and
    // a view direction (1, 0, 0) to (0, -1, 0).
    const glm::vec3 n = glm::normalize(glm::vec3(1.0f, 1.0f, 0.0f));
    const glm::mat4 m = mirrorMatrix(Plane::fromPointNormal({1.0f, 1.0f, 0.0f}, n));
    expectNear(apply(m, glm::vec3(0.0f)), {2.0f, 2.0f, 0.0f});
    expectNear(glm::vec3(m * glm::vec4(1.0f, 0.0f, 0.0f, 0.0f)), {0.0f, -1.0f, 0.0f});
}

TEST(Snell, RefractedDirectionMatchesEquationTen) {
    // 30° incidence from air into glass: sin θ2 = 0.5 / 1.5, so θ2 = 19.4712°.
    const glm::vec3 n(0.0f, 1.0f, 0.0f);
    const glm::vec3 v(std::sin(kPi / 6), -std::cos(kPi / 6), 0.0f);
    const std::optional<glm::vec3> r = refractDirection(v, n, 1.0f / 1.5f);
    ASSERT_TRUE(r);
    expectNear(*r, {1.0f / 3.0f, -std::sqrt(8.0f) / 3.0f, 0.0f});
}

TEST(Snell, TotalInternalReflectionStartsAtTheCriticalAngle) {
    // From water (1.333) into air the critical angle is asin(1 / 1.333) = 48.61°.
    const glm::vec3 n(0.0f, -1.0f, 0.0f); // the surface seen from below
    const float eta = 1.333f;
    auto at = [&](float degrees) {
        const float a = glm::radians(degrees);
        return refractDirection(glm::vec3(std::sin(a), std::cos(a), 0.0f), n, eta);
    };
    EXPECT_NEAR(glm::degrees(std::asin(1.0f / eta)), 48.61f, 0.01f);
    EXPECT_TRUE(at(48.5f));
    EXPECT_FALSE(at(48.7f));
    // Just below the critical angle the refracted ray grazes the surface.
    EXPECT_NEAR(at(48.6f)->x, 1.0f, 1e-2f);
}

// The observer transform applied to the eye and to its view direction.
struct Moved {
    glm::vec3 eye, direction;
};
Moved move(const glm::mat4& t, glm::vec3 eye, glm::vec3 direction) {
    return {apply(t, eye), glm::normalize(glm::vec3(t * glm::vec4(direction, 0.0f)))};
}

TEST(RefractionTransform, PaperModeMovesTheEyeToPMinusHVref) {
    // The eye 2 m from P = origin at 30° incidence: O = P - 2 v. With n = 1 / 1.5,
    // Vref = (1/3, -sqrt(8)/3, 0) and O' = P - 2 Vref = (-2/3, 2 sqrt(8)/3, 0).
    const glm::vec3 n(0.0f, 1.0f, 0.0f);
    const glm::vec3 v(0.5f, -std::sqrt(3.0f) / 2.0f, 0.0f);
    const glm::vec3 eye = -2.0f * v;
    const std::optional<glm::mat4> t = refractionTransform(eye, glm::vec3(0.0f), n, 1.0f / 1.5f);
    ASSERT_TRUE(t);
    const Moved moved = move(*t, eye, v);
    expectNear(moved.eye, {-2.0f / 3.0f, 2.0f * std::sqrt(8.0f) / 3.0f, 0.0f});
    expectNear(moved.direction, {1.0f / 3.0f, -std::sqrt(8.0f) / 3.0f, 0.0f});
    // |P - O'| = |P - O| (Eq. 6).
    EXPECT_NEAR(glm::length(moved.eye), 2.0f, 1e-5f);
}

TEST(RefractionTransform, AxisModePlacesTheEyeAtTheApparentDistance) {
    // Same ray; O' = P - (n2/n1) |Vi| Vref = -3 Vref.
    const glm::vec3 n(0.0f, 1.0f, 0.0f);
    const glm::vec3 v(0.5f, -std::sqrt(3.0f) / 2.0f, 0.0f);
    const glm::vec3 eye = -2.0f * v;
    const std::optional<glm::mat4> t =
        refractionTransform(eye, glm::vec3(0.0f), n, 1.0f / 1.5f, 1.5f);
    ASSERT_TRUE(t);
    expectNear(move(*t, eye, v).eye, {-1.0f, std::sqrt(8.0f), 0.0f});
}

TEST(RefractionTransform, IndexRatioOneIsTheIdentity) {
    const glm::vec3 n(0.0f, 0.0f, 1.0f);
    for (float degrees : {0.0f, 20.0f, 45.0f, 70.0f}) {
        const float a = glm::radians(degrees);
        const glm::vec3 v(std::sin(a), 0.0f, -std::cos(a));
        const glm::vec3 eye = glm::vec3(0.3f, 0.2f, 0.0f) - 1.7f * v;
        const std::optional<glm::mat4> t = refractionTransform(eye, {0.3f, 0.2f, 0.0f}, n, 1.0f);
        ASSERT_TRUE(t);
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r)
                EXPECT_NEAR((*t)[c][r], c == r ? 1.0f : 0.0f, 1e-5f) << degrees << "°";
    }
}

TEST(RefractionTransform, NormalIncidenceKeepsTheLineOfSight) {
    const glm::vec3 n(0.0f, 0.0f, 1.0f);
    const glm::vec3 eye(0.0f, 0.0f, 2.0f);
    // Paper: the eye stays where it is; axis: it moves back along the same line to 1.333 × 2.
    const Moved paper = move(*refractionTransform(eye, glm::vec3(0.0f), n, 1.0f / 1.333f), eye,
                             {0.0f, 0.0f, -1.0f});
    expectNear(paper.eye, eye);
    expectNear(paper.direction, {0.0f, 0.0f, -1.0f});
    const Moved axis = move(*refractionTransform(eye, glm::vec3(0.0f), n, 1.0f / 1.333f, 1.333f),
                            eye, {0.0f, 0.0f, -1.0f});
    expectNear(axis.eye, {0.0f, 0.0f, 2.666f}, 1e-4f);
    expectNear(axis.direction, {0.0f, 0.0f, -1.0f});
}

TEST(RefractionTransform, UpVectorTurnsWithTheCamera) {
    // The camera frame rotates rigidly: right, up and forward stay orthonormal.
    const glm::vec3 n(0.0f, 1.0f, 0.0f);
    const glm::vec3 eye(-1.0f, 1.0f, 0.5f);
    const std::optional<glm::mat4> t = refractionTransform(eye, glm::vec3(0.0f), n, 1.0f / 1.5f);
    ASSERT_TRUE(t);
    const glm::mat3 r(*t);
    EXPECT_NEAR(glm::determinant(r), 1.0f, 1e-5f);
    EXPECT_NEAR(glm::dot(r * glm::vec3(0, 1, 0), r * glm::vec3(0, 0, -1)), 0.0f, 1e-5f);
}

TEST(RefractionTransform, NoRefractedRayBeyondTheCriticalAngle) {
    const glm::vec3 n(0.0f, -1.0f, 0.0f);
    const glm::vec3 eye(-2.0f, -1.0f, 0.0f); // 63.4° from the normal, under water
    EXPECT_FALSE(refractionTransform(eye, glm::vec3(0.0f), n, 1.333f));
}

TEST(ApparentDepth, ScalesDepthBehindThePlaneByTheIndexRatio) {
    // Looking down into water (n1/n2 = 0.75): a point 2 m under the surface appears 1.5 m down.
    const glm::mat4 s = apparentDepthMatrix(Plane{{0.0f, 1.0f, 0.0f}, 0.0f}, 1.0f / 1.333f);
    expectNear(apply(s, {0.4f, -2.0f, 0.1f}), {0.4f, -2.0f / 1.333f, 0.1f});
    expectNear(apply(s, {0.4f, 0.0f, 0.1f}), {0.4f, 0.0f, 0.1f});
}

TEST(Fresnel, KnownValues) {
    // Normal incidence air to glass: ((1 - 1.5) / 2.5)² = 0.04 for both formulas.
    EXPECT_NEAR(schlickFresnel(1.0f, 1.0f, 1.5f), 0.04f, 1e-6f);
    EXPECT_NEAR(exactFresnel(1.0f, 1.0f, 1.5f), 0.04f, 1e-6f);
    // Grazing: everything reflects.
    EXPECT_NEAR(schlickFresnel(0.0f, 1.0f, 1.5f), 1.0f, 1e-6f);
    // Beyond the critical angle (from glass): F = 1.
    EXPECT_EQ(schlickFresnel(std::cos(glm::radians(50.0f)), 1.5f, 1.0f), 1.0f);
    EXPECT_EQ(exactFresnel(std::cos(glm::radians(50.0f)), 1.5f, 1.0f), 1.0f);
    // From the dense side Schlick takes cos θ2: at 30° in glass, θ2 = 48.59° in air.
    const float cos2 = std::cos(std::asin(1.5f * 0.5f));
    EXPECT_NEAR(schlickFresnel(std::cos(glm::radians(30.0f)), 1.5f, 1.0f),
                0.04f + 0.96f * std::pow(1.0f - cos2, 5.0f), 1e-6f);
    // Exact at 45° into glass: rs² = 0.0920, rp² = 0.00846, mean 0.0502.
    EXPECT_NEAR(exactFresnel(std::cos(glm::radians(45.0f)), 1.0f, 1.5f), 0.0502f, 1e-3f);
}

TEST(Fresnel, OneFunctionForEveryModeAndSide) {
    const float cos45 = std::cos(glm::radians(45.0f)), cos50 = std::cos(glm::radians(50.0f));
    EXPECT_EQ(fresnelReflectance(FresnelMode::Schlick, cos45, 1.0f, 1.5f),
              schlickFresnel(cos45, 1.0f, 1.5f));
    EXPECT_EQ(fresnelReflectance(FresnelMode::Exact, cos45, 1.5f, 1.0f),
              exactFresnel(cos45, 1.5f, 1.0f));
    // None: all light passes, except where none can (total internal reflection).
    EXPECT_EQ(fresnelReflectance(FresnelMode::None, cos45, 1.0f, 1.5f), 0.0f);
    EXPECT_EQ(fresnelReflectance(FresnelMode::None, cos50, 1.5f, 1.0f), 1.0f);
    for (const FresnelMode mode : {FresnelMode::Schlick, FresnelMode::Exact})
        EXPECT_EQ(fresnelReflectance(mode, cos50, 1.5f, 1.0f), 1.0f);
}

TEST(ClipPolygon, HalvesASquareAndKeepsTheRightSide) {
    const std::vector<glm::vec3> square = {{0, 0, 0}, {2, 0, 0}, {2, 2, 0}, {0, 2, 0}};
    const std::vector<glm::vec3> half = clipPolygon(square, {1.0f, 0.0f, 0.0f, -1.0f}); // x >= 1
    ASSERT_EQ(half.size(), 4u);
    for (const glm::vec3& p : half)
        EXPECT_GE(p.x, 1.0f - 1e-6f);
    EXPECT_TRUE(clipPolygon(square, {1.0f, 0.0f, 0.0f, -3.0f}).empty());
}

TEST(FrustumPlanes, KeepPointsInsideAndRejectPointsOutside) {
    const glm::mat4 m = glm::mat4(1.0f); // the NDC cube itself
    const std::vector<glm::vec4> planes = frustumPlanes(m);
    auto inside = [&](glm::vec3 p) {
        for (const glm::vec4& plane : planes)
            if (glm::dot(glm::vec3(plane), p) + plane.w < 0.0f)
                return false;
        return true;
    };
    EXPECT_TRUE(inside({0.5f, -0.5f, 0.9f}));
    EXPECT_FALSE(inside({1.5f, 0.0f, 0.0f}));
    EXPECT_FALSE(inside({0.0f, 0.0f, -1.2f}));
}

} // namespace
} // namespace vitrum

namespace vitrum {
namespace {

// Eqs. 10-13 worked out in closed form for a ray in the XY plane meeting y = 0 from above:
// sin θ2 = sin θ1 / n, Vref = (sin θ2, -cos θ2, 0), O' = P - h Vref (paper) or
// P - n h Vref (axis), for several angles and indices.
class RefractionByHand : public ::testing::TestWithParam<std::tuple<float, float>> {};

TEST_P(RefractionByHand, PaperAndAxisMatchTheClosedForm) {
    const auto [degrees, n] = GetParam();
    const float a = glm::radians(degrees);
    const float h = 1.7f;
    const glm::vec3 p(0.2f, 0.0f, -0.3f);
    const glm::vec3 v(std::sin(a), -std::cos(a), 0.0f);
    const glm::vec3 eye = p - h * v;
    const float sin2 = std::sin(a) / n;
    const glm::vec3 vref(sin2, -std::sqrt(1.0f - sin2 * sin2), 0.0f);
    for (const float scale : {1.0f, n}) {
        const std::optional<glm::mat4> t =
            refractionTransform(eye, p, {0.0f, 1.0f, 0.0f}, 1.0f / n, scale);
        ASSERT_TRUE(t);
        const glm::vec3 movedEye(*t * glm::vec4(eye, 1.0f));
        const glm::vec3 movedDirection = glm::normalize(glm::vec3(*t * glm::vec4(v, 0.0f)));
        for (int c = 0; c < 3; ++c) {
            EXPECT_NEAR(movedEye[c], (p - scale * h * vref)[c], 1e-5f) << degrees << "° n " << n;
            EXPECT_NEAR(movedDirection[c], vref[c], 1e-5f) << degrees << "° n " << n;
        }
    }
}

INSTANTIATE_TEST_SUITE_P(AnglesAndIndices, RefractionByHand,
                         ::testing::Combine(::testing::Values(10.0f, 30.0f, 45.0f, 60.0f, 80.0f),
                                            ::testing::Values(1.333f, 1.5f, 2.4f)));

} // namespace
} // namespace vitrum

namespace vitrum {
namespace {

// One interface y = 0 with the eye on the side `eyeSide` (+1 above, -1 below) in n1, n2 beyond.
WarpInterfaces surface(float n1, float n2, float eyeSide = 1.0f) {
    WarpInterfaces w;
    w.count = 1;
    w.normal = {0.0f, eyeSide, 0.0f};
    w.offsets[0] = 0.0f;
    w.indices[0] = n1;
    w.indices[1] = n2;
    return w;
}

// The brief's 1-D problem solved by plain bisection, in double: the offset x in [0, D] of P
// from the eye's foot where f(x) = n1 x / √(x² + h1²) - n2 (D - x) / √((D - x)² + h2²) = 0.
double bruteForceOffset(double n1, double n2, double h1, double h2, double d) {
    double lo = 0.0, hi = d;
    for (int i = 0; i < 200; ++i) {
        const double x = 0.5 * (lo + hi);
        const double f = n1 * x / std::sqrt(x * x + h1 * h1) -
                         n2 * (d - x) / std::sqrt((d - x) * (d - x) + h2 * h2);
        (f < 0.0 ? lo : hi) = x;
    }
    return 0.5 * (lo + hi);
}

TEST(RefractedPath, SingleInterfaceMatchesABruteForceSolveOfTheBriefsEquation) {
    const struct {
        float n1, n2;
        glm::vec3 eye, x;
    } cases[] = {
        {1.0f, 1.333f, {0.2f, 1.5f, 2.0f}, {-0.3f, -1.0f, -0.5f}}, // into a pool, oblique
        {1.0f, 1.5f, {3.0f, 0.4f, 0.0f}, {-1.0f, -0.2f, 0.5f}},    // grazing into glass
        {1.333f, 1.0f, {0.5f, -1.0f, 0.2f}, {-2.0f, 0.5f, -3.0f}}, // from under water
        {1.333f, 1.0f, {0.0f, -1.0f, 0.0f}, {40.0f, 0.01f, 0.0f}}, // near the critical angle
        {1.0f, 1.333f, {0.0f, 2.0f, 0.0f}, {0.0f, -1.0f, 0.0f}},   // straight down
    };
    for (const auto& c : cases) {
        const float side = c.eye.y > 0.0f ? 1.0f : -1.0f;
        const RefractedPath path = refractedPath(surface(c.n1, c.n2, side), c.eye, c.x);
        const double h1 = side * c.eye.y, h2 = -side * c.x.y;
        const glm::dvec2 foot(c.eye.x, c.eye.z), target(c.x.x, c.x.z);
        const double d = glm::length(target - foot);
        const double expected = bruteForceOffset(c.n1, c.n2, h1, h2, d);
        const double offset = glm::length(glm::dvec2(path.entry.x, path.entry.z) - foot);
        EXPECT_NEAR(offset, expected, 1e-5 * (1.0 + d)) << c.n1 << " " << c.x.x;
        EXPECT_NEAR(path.entry.y, 0.0f, 1e-5f);
        // Snell's law at P, and the drawn point on the incident ray at the path's length.
        const glm::vec3 in = glm::normalize(path.entry - c.eye);
        const glm::vec3 out = glm::normalize(c.x - path.entry);
        const float sin1 = glm::length(glm::vec2(in.x, in.z));
        const float sin2 = glm::length(glm::vec2(out.x, out.z));
        EXPECT_NEAR(c.n1 * sin1, c.n2 * sin2, 1e-4f);
        expectNear(path.direction, out, 1e-4f);
        const float length = glm::distance(c.eye, path.entry) + glm::distance(path.entry, c.x);
        expectNear(path.warped, c.eye + in * length, 1e-4f * (1.0f + length));
    }
}

TEST(RefractedPath, SlabShiftsTheRayByTheSlabFormula) {
    // A slab of glass (n = 1.5) between y = 0 and y = -t, air on both sides; x below it.
    const float t = 0.3f;
    WarpInterfaces w = surface(1.0f, 1.5f);
    w.count = 2;
    w.offsets[1] = t;
    w.indices[2] = 1.0f;
    const glm::vec3 eye(0.0f, 1.0f, 0.0f);
    for (const glm::vec3 x : {glm::vec3(1.5f, -0.8f, 0.3f), glm::vec3(-0.2f, -0.5f, 0.1f),
                              glm::vec3(6.0f, -0.4f, -2.0f)}) {
        const RefractedPath path = refractedPath(w, eye, x);
        const glm::vec3 first = glm::normalize(path.entry - eye);
        // Light leaves parallel to how it came in ...
        expectNear(path.direction, first, 1e-4f);
        // ... displaced sideways by t sin(θ1 - θ2) / cos θ2: x's distance from the incident line.
        const float theta1 = std::acos(first.y * -1.0f);
        const float theta2 = std::asin(std::sin(theta1) / 1.5f);
        const float shift = t * std::sin(theta1 - theta2) / std::cos(theta2);
        const glm::vec3 along = x - eye;
        const float distance = glm::length(along - first * glm::dot(along, first));
        EXPECT_NEAR(distance, shift, 1e-4f) << x.x;
        EXPECT_EQ(path.crossed, 2);
    }
}

TEST(RefractedPath, PointsInFrontOfThePlaneAreContinuousWithThoseJustBehindIt) {
    // From under water, a point just above the surface far outside the Snell window's
    // footprint is seen at the critical angle; one just below it, where it is.
    const WarpInterfaces w = surface(1.333f, 1.0f, -1.0f);
    const glm::vec3 eye(0.0f, -1.0f, 0.0f);
    const glm::vec3 above = refractedPath(w, eye, {5.0f, 1e-6f, 0.0f}).warped;
    const glm::vec3 below = refractedPath(w, eye, {5.0f, -1e-6f, 0.0f}).warped;
    EXPECT_LT(glm::distance(above, below), 1e-2f);
    const glm::vec3 direction = glm::normalize(above - eye);
    EXPECT_NEAR(std::asin(direction.x), std::asin(1.0f / 1.333f), 2e-2f);
    // No interface: nothing moves.
    expectNear(refractedPath(WarpInterfaces{}, eye, {1.0f, 2.0f, 3.0f}).warped, {1, 2, 3});
}

TEST(VertexTessellation, LevelGrowsWithTheWarpedEdgesLengthOnScreenAndStaysInRange) {
    const WarpInterfaces w = surface(1.0f, 1.333f);
    const glm::vec3 eye(0.0f, 2.0f, 2.0f);
    const glm::mat4 viewProjection =
        glm::perspective(1.0f, 1.0f, 0.1f, 100.0f) *
        glm::lookAt(eye, glm::vec3(0.0f, -1.0f, 0.0f), glm::vec3(0.0f, 1.0f, 0.0f));
    const float tiny = vertexTessellationLevel(w, eye, viewProjection, glm::vec2(512.0f),
                                               {0.0f, -1.0f, 0.0f}, {0.001f, -1.0f, 0.0f});
    const float shortEdge = vertexTessellationLevel(w, eye, viewProjection, glm::vec2(512.0f),
                                                    {0.0f, -1.0f, 0.0f}, {0.2f, -1.0f, 0.0f});
    const float longEdge = vertexTessellationLevel(w, eye, viewProjection, glm::vec2(512.0f),
                                                   {-3.0f, -1.0f, 0.0f}, {3.0f, -1.0f, 0.0f});
    EXPECT_EQ(tiny, 1.0f);
    EXPECT_GT(longEdge, shortEdge);
    EXPECT_LE(longEdge, kMaxTessellationLevel);
}

// A water box's top (y = 0, entered from above) and its side face x = 1 (left towards +x),
// indices 1 -> n -> 1: the chain of two perpendicular planes vertex mode warps by when a child
// is seen through the top and then a side face.
WarpInterfaces topAndSide(float n) {
    WarpInterfaces w;
    w.count = 2;
    w.parallel = false;
    w.normal = w.normals[0] = {0.0f, 1.0f, 0.0f};
    w.normals[1] = {-1.0f, 0.0f, 0.0f}; // towards the light arriving from inside
    w.offsets[0] = 0.0f;
    w.offsets[1] = 1.0f;
    w.indices[0] = 1.0f;
    w.indices[1] = n;
    w.indices[2] = 1.0f;
    return w;
}

// x's distance from the ray from the eye through p1 traced through the chain (the test's own
// tracer: intersect, then Snell by refractDirection's formula in double); -1 where it fails.
double missDistance(const WarpInterfaces& w, glm::dvec3 eye, glm::dvec3 p1, glm::dvec3 x,
                    glm::dvec3* finalDirection = nullptr) {
    glm::dvec3 d = glm::normalize(p1 - eye), p = p1;
    for (int k = 0; k < w.count; ++k) {
        const glm::dvec3 n(w.planeNormal(k));
        if (k > 0) {
            const double t = -(glm::dot(n, p) + w.offsets[k]) / glm::dot(n, d);
            if (!(t >= 0.0))
                return -1.0;
            p += t * d;
        }
        const double eta = double(w.indices[k]) / w.indices[k + 1], c = -glm::dot(n, d);
        if (w.reflects(k)) {
            d += 2.0 * c * n;
            continue;
        }
        const double s = 1.0 - eta * eta * (1.0 - c * c);
        if (s < 0.0)
            return -1.0;
        d = glm::normalize(eta * d + (eta * c - std::sqrt(s)) * n);
    }
    if (finalDirection)
        *finalDirection = d;
    const glm::dvec3 to = x - p;
    return glm::length(to - d * glm::dot(to, d));
}

// P1 on the first plane (y = 0) by brute force: a 41 x 41 grid search, zoomed in 30 times.
glm::dvec3 bruteForceEntry(const WarpInterfaces& w, glm::dvec3 eye, glm::dvec3 x) {
    glm::dvec2 centre(0.5 * (eye.x + x.x), 0.5 * (eye.z + x.z));
    double radius = 4.0, best = 1e30;
    for (int zoom = 0; zoom < 30; ++zoom) {
        glm::dvec2 next = centre;
        for (int i = -20; i <= 20; ++i)
            for (int j = -20; j <= 20; ++j) {
                const glm::dvec2 q = centre + radius / 20.0 * glm::dvec2(i, j);
                const double miss = missDistance(w, eye, {q.x, 0.0, q.y}, x);
                if (miss >= 0.0 && miss < best) {
                    best = miss;
                    next = q;
                }
            }
        centre = next;
        radius *= 0.3;
    }
    return {centre.x, 0.0, centre.y};
}

TEST(ChainPath, TopAndPerpendicularSideMatchABruteForceSearch) {
    const struct {
        float n;
        glm::vec3 eye, x;
    } cases[] = {
        {1.333f, {-2.0f, 0.4f, 0.1f}, {1.2f, -0.9f, -0.2f}},  // pool water, low eye
        {1.2f, {-1.0f, 0.8f, -0.3f}, {1.5f, -1.2f, 0.4f}},    // a lighter glass
        {1.333f, {-2.0f, 0.4f, 0.1f}, {1.001f, -0.3f, 0.5f}}, // 1 mm behind the side face
    };
    for (const auto& c : cases) {
        const WarpInterfaces w = topAndSide(c.n);
        const RefractedPath path = refractedPath(w, c.eye, c.x);
        ASSERT_TRUE(path.exact) << c.n;
        const glm::dvec3 expected = bruteForceEntry(w, c.eye, c.x);
        EXPECT_LT(glm::distance(glm::dvec3(path.entry), expected), 1e-4) << c.n;
        EXPECT_LT(missDistance(w, c.eye, path.entry, c.x), 1e-5) << c.n;
        // Snell at both planes, and the drawn point on the incident ray at the path's length.
        const glm::vec3 in = glm::normalize(path.entry - c.eye);
        const std::optional<glm::vec3> inside = refractDirection(in, w.normals[0], 1.0f / c.n);
        ASSERT_TRUE(inside);
        const float t = (1.0f - path.entry.x) / inside->x;
        const glm::vec3 exit = path.entry + t * *inside;
        const std::optional<glm::vec3> out = refractDirection(*inside, w.normals[1], c.n);
        ASSERT_TRUE(out);
        expectNear(path.direction, *out, 1e-4f);
        expectNear(glm::normalize(c.x - exit), *out, 1e-4f);
        const float length = glm::distance(c.eye, path.entry) + t + glm::distance(exit, c.x);
        expectNear(path.warped, c.eye + in * length, 1e-4f * (1.0f + length));
    }
}

TEST(ChainPath, ParallelPlanesGiveThe1DSolversPath) {
    // A slab, and three parallel planes of different media, as general chains.
    WarpInterfaces stack = surface(1.0f, 1.5f);
    stack.count = 3;
    stack.offsets[1] = 0.3f;
    stack.offsets[2] = 0.5f;
    stack.indices[2] = 1.333f;
    stack.indices[3] = 1.0f;
    const glm::vec3 eye(0.2f, 1.3f, -0.4f);
    for (int count : {2, 3})
        for (const glm::vec3 x : {glm::vec3(1.5f, -0.8f, 0.3f), glm::vec3(-0.2f, -0.6f, 0.1f),
                                  glm::vec3(6.0f, -0.9f, -2.0f), glm::vec3(0.2f, -1.0f, -0.4f)}) {
            WarpInterfaces parallel = stack;
            parallel.count = count;
            WarpInterfaces chain = parallel;
            chain.parallel = false;
            for (int i = 0; i < count; ++i)
                chain.normals[i] = chain.normal;
            const RefractedPath exact = refractedPath(parallel, eye, x);
            const RefractedPath general = chainPath(chain, eye, x);
            ASSERT_TRUE(general.exact) << count << " " << x.x;
            expectNear(general.entry, exact.entry, 1e-5f);
            expectNear(general.warped, exact.warped, 1e-5f);
            expectNear(general.direction, exact.direction, 1e-5f);
            EXPECT_NEAR(general.length, exact.length, 1e-5);
        }
}

TEST(ChainPath, SlabAsAGeneralChainShiftsTheRayByTheSlabFormula) {
    const float t = 0.3f;
    WarpInterfaces w = surface(1.0f, 1.5f);
    w.count = 2;
    w.parallel = false;
    w.normals[0] = w.normals[1] = w.normal;
    w.offsets[1] = t;
    w.indices[2] = 1.0f;
    const glm::vec3 eye(0.0f, 1.0f, 0.0f);
    for (const glm::vec3 x : {glm::vec3(1.5f, -0.8f, 0.3f), glm::vec3(-0.2f, -0.5f, 0.1f)}) {
        const RefractedPath path = refractedPath(w, eye, x);
        ASSERT_TRUE(path.exact);
        const glm::vec3 first = glm::normalize(path.entry - eye);
        expectNear(path.direction, first, 1e-4f);
        const float theta1 = std::acos(-first.y);
        const float theta2 = std::asin(std::sin(theta1) / 1.5f);
        const float shift = t * std::sin(theta1 - theta2) / std::cos(theta2);
        const glm::vec3 along = x - eye;
        EXPECT_NEAR(glm::length(along - first * glm::dot(along, first)), shift, 1e-4f);
    }
}

// A glass box (n = 1.5) entered through its top (y = 0), totally reflected by its side face
// x = 1, left through its bottom (y = -1), or through a tilted bottom: the chain an exact
// reflection's refraction child warps by when the box is seen from above.
WarpInterfaces topSideAndBottom(glm::vec3 bottomNormal) {
    WarpInterfaces w = topAndSide(1.5f);
    w.count = 3;
    w.reflections = 1 << 1;
    w.indices[2] = 1.5f;
    w.normals[2] = glm::normalize(bottomNormal);
    w.offsets[2] = -glm::dot(w.normals[2], glm::vec3(0.0f, -1.0f, 0.0f));
    w.indices[3] = 1.0f;
    return w;
}

TEST(ChainPath, AChainThatUnfoldsParallelHasThePathsABruteForceSearchFinds) {
    // Unfolded across the side face the bottom stays y = -1: a slab of the top and the bottom.
    const WarpInterfaces w = topSideAndBottom({0.0f, 1.0f, 0.0f});
    const std::optional<WarpInterfaces> unfolded = unfoldedChain(w);
    ASSERT_TRUE(unfolded);
    EXPECT_TRUE(unfolded->parallel);
    EXPECT_EQ(unfolded->count, 2);
    EXPECT_EQ(unfolded->offsets[1], 1.0f);
    EXPECT_EQ(unfolded->indices[1], 1.5f);
    EXPECT_EQ(unfolded->indices[2], 1.0f);
    // A bottom tilted by 2 mrad does not (it is left to Gauss-Newton), nor a chain with no
    // plane beyond the side.
    EXPECT_FALSE(unfoldedChain(topSideAndBottom({0.002f, 1.0f, 0.0f})));
    EXPECT_FALSE(unfoldedChain(topAndSide(1.5f)));

    // Against the brute-force search over the top: the same path where it finds one, none
    // where it finds none. Of the points on and below the bottom along x at three depths, a
    // band of each has a path (at 1.2, x from 0 to 0.5); beside it the light would have to
    // reflect above the top, or meet the bottom before the side face. Not the edge where the
    // side meets the bottom (x = 1 on it), which only a path reflected at its very end
    // reaches, and no solver finds.
    const glm::vec3 eye(-1.0f, 1.0f, 0.2f);
    int withPath = 0, without = 0;
    for (float along = -1.0f; along <= 1.01f; along += 0.25f)
        for (float depth : {-1.0f, -1.2f, -2.0f}) {
            if (along > 0.99f && depth == -1.0f)
                continue;
            const glm::vec3 x(along, depth, -0.1f);
            const RefractedPath path = refractedPath(w, eye, x);
            const glm::dvec3 best = bruteForceEntry(w, eye, x);
            const double miss = missDistance(w, eye, best, x);
            const bool reachable = miss >= 0.0 && miss < 1e-6;
            EXPECT_EQ(path.exact, reachable) << along << " " << depth << " miss " << miss;
            if (!path.exact || !reachable)
                continue;
            ++withPath;
            EXPECT_LT(glm::distance(glm::dvec3(path.entry), best), 1e-4) << along;
            // A point on the bottom is solved a hair (1e-5 of the path's scale) behind it.
            glm::dvec3 out;
            EXPECT_LT(missDistance(w, eye, path.entry, x, &out),
                      2e-5 * (1.0 + glm::distance(eye, x)))
                << along;
            expectNear(path.direction, glm::vec3(out), 1e-5f);
            const float length = static_cast<float>(path.length);
            expectNear(path.warped, eye + glm::normalize(path.entry - eye) * length,
                       1e-4f * (1.0f + length));
        }
    for (float along = -1.0f; along <= 1.01f; along += 0.25f)
        without += refractedPath(w, eye, {along, -1.2f, -0.1f}).exact ? 0 : 1;
    EXPECT_GT(withPath, 4);
    EXPECT_GT(without, 0);
}

TEST(ChainPath, AnUnfoldedChainWithoutAPathGoesOnAsItsStackWithAMarginThatEndsWhereItsPathsDo) {
    // Points 20 cm below the bottom of the top, side and bottom chain, in 1 cm steps along x:
    // a band of them has a path (x from 0 to 0.5 or so), and beside it the chain's order
    // breaks. Every one has the margin; it is positive exactly where there is a path, and where
    // that changes, its zero (interpolated between the steps) lies within 0.1 mm of where the
    // path ends (bisected). The warp goes on without a jump: no step moves the warped point
    // by more than twice the largest step inside the band.
    const WarpInterfaces w = topSideAndBottom({0.0f, 1.0f, 0.0f});
    const glm::vec3 eye(-1.0f, 1.0f, 0.2f);
    const auto at = [&](float along) { return refractedPath(w, eye, {along, -1.2f, -0.1f}); };
    const auto bisected = [&](float a, float b) {
        const bool exactAtA = at(a).exact;
        for (int i = 0; i < 30; ++i) {
            const float m = 0.5f * (a + b);
            (at(m).exact == exactAtA ? a : b) = m;
        }
        return 0.5f * (a + b);
    };
    int ends = 0, withPath = 0;
    float stepInBand = 0.0f, stepOutside = 0.0f;
    RefractedPath previous = at(-1.0f);
    for (int i = 1; i <= 200; ++i) {
        const float along = -1.0f + 0.01f * static_cast<float>(i);
        const RefractedPath path = at(along);
        ASSERT_TRUE(path.margin.has_value()) << along;
        ASSERT_TRUE(previous.margin.has_value());
        EXPECT_EQ(*path.margin > 0.0, path.exact) << along << " margin " << *path.margin;
        withPath += path.exact ? 1 : 0;
        // Nor does its final direction (mirrored back across the side face without a path too).
        EXPECT_GT(glm::dot(path.direction, previous.direction), 0.99f) << along;
        const float step = glm::distance(path.warped, previous.warped);
        (path.exact && previous.exact ? stepInBand : stepOutside) =
            std::max(step, path.exact && previous.exact ? stepInBand : stepOutside);
        if (path.exact != previous.exact) {
            ++ends;
            const double a = *previous.margin, b = *path.margin;
            const float zero = along - 0.01f + 0.01f * static_cast<float>(a / (a - b));
            EXPECT_NEAR(zero, bisected(along - 0.01f, along), 1e-4f) << along;
        }
        previous = path;
    }
    EXPECT_EQ(ends, 2);
    EXPECT_GT(withPath, 20);
    EXPECT_LT(stepOutside, 2.0f * stepInBand);
}

TEST(ChainPath, WithoutAPathFallsBackToTheFirstInterface) {
    // Above the water line behind the side face: light from the top goes down, never up
    // there; and beyond the critical angle at the side face (n = 1.5 after a top entry).
    for (const auto& [w, x] : {std::pair{topAndSide(1.333f), glm::vec3(1.2f, 0.5f, 0.0f)},
                               std::pair{topAndSide(1.5f), glm::vec3(1.2f, -0.5f, 0.0f)}}) {
        const glm::vec3 eye(-1.0f, 1.0f, 0.0f);
        const RefractedPath path = refractedPath(w, eye, x);
        EXPECT_FALSE(path.exact);
        EXPECT_FALSE(path.margin);
        WarpInterfaces first = w;
        first.count = 1;
        first.parallel = true;
        expectNear(path.warped, refractedPath(first, eye, x).warped, 1e-6f);
    }
    // Through the top, the side x = 1 reflecting and the side z = -1 (a chain Gauss-Newton
    // solves: unfolded, that side stays perpendicular to the top), to x mirrored back across
    // the reflecting side: near where a path would put x. Above the top: the light goes down.
    WarpInterfaces reflecting = topAndSide(1.5f);
    reflecting.count = 3;
    reflecting.reflections = 1 << 1;
    reflecting.indices[2] = 1.5f;
    reflecting.normals[2] = {0.0f, 0.0f, 1.0f};
    reflecting.offsets[2] = 1.0f;
    reflecting.indices[3] = 1.0f;
    ASSERT_FALSE(unfoldedChain(reflecting));
    const glm::vec3 eye(-1.0f, 1.0f, 0.0f), x(0.5f, 0.5f, -1.5f);
    const RefractedPath path = refractedPath(reflecting, eye, x);
    EXPECT_FALSE(path.exact);
    WarpInterfaces first = reflecting;
    first.count = 1;
    first.parallel = true;
    first.reflections = 0;
    expectNear(path.warped, refractedPath(first, eye, {2.0f - x.x, x.y, x.z}).warped, 1e-6f);
}

TEST(VertexTessellation, AnEdgeAcrossWhereAChainsPathsEndGetsPixelLongSegments) {
    // The water box's top and side (Gauss-Newton, no margin): behind the side face below the
    // water line the chain has a path, above it none. An edge from one to the other is cut
    // where its vertices' paths end, so it gets a segment per
    // kTessellationBoundarySegmentPixels, not per kTessellationSegmentPixels.
    const WarpInterfaces w = topAndSide(1.333f);
    const glm::vec3 eye(-2.0f, 0.4f, 0.1f), a(1.2f, -0.9f, -0.2f), b(1.2f, 0.5f, -0.2f);
    const RefractedPath pa = refractedPath(w, eye, a), pb = refractedPath(w, eye, b);
    ASSERT_TRUE(pa.exact);
    ASSERT_FALSE(pb.exact || pb.margin);
    const glm::mat4 viewProjection = glm::perspective(1.0f, 1.0f, 0.1f, 100.0f) *
                                     glm::lookAt(eye, pa.warped, glm::vec3(0.0f, 1.0f, 0.0f));
    const glm::vec2 size(512.0f);
    const auto pixel = [&](const glm::vec3& p) {
        const glm::vec4 c = viewProjection * glm::vec4(p, 1.0f);
        return 0.5f * size * glm::vec2(c) / c.w;
    };
    const float length = glm::distance(pixel(pa.warped), pixel(pb.warped));
    ASSERT_LT(length / kTessellationSegmentPixels, kMaxTessellationLevel);
    const float level = vertexTessellationLevel(w, eye, viewProjection, size, a, b);
    EXPECT_GE(level, std::min(kMaxTessellationLevel,
                              std::ceil(length / kTessellationBoundarySegmentPixels)))
        << length << " px";
    EXPECT_GT(level, std::ceil(length / kTessellationSegmentPixels));
}

// With the identity as the image's matrix, world x and y from -1 to 1 cover an image of 100 x 50
// texels: texel (50 (x + 1), 25 (y + 1)).
TEST(HullEdgesInImage, EdgesPointInwardAndMeasureTexelsInsideThem) {
    // A square's corners in turn, a point inside it, and its corners again: the hull is the
    // square, whatever the order (a mirror's image reverses it).
    const std::vector<glm::vec3> points = {{-0.5f, -0.5f, 0.0f}, {0.5f, 0.5f, 0.0f},
                                           {0.5f, -0.5f, 0.0f},  {0.0f, 0.1f, 0.0f},
                                           {-0.5f, 0.5f, 0.0f},  {0.5f, 0.5f, 0.0f}};
    const std::vector<glm::vec3> edges =
        hullEdgesInImage(points, glm::mat4(1.0f), glm::vec2(100.0f, 50.0f), 16);
    ASSERT_EQ(edges.size(), 4u);
    // The square spans texels 25 to 75 across and 12.5 to 37.5 up; its centre (50, 25) lies 25
    // texels inside the left and right edges and 12.5 inside the others.
    std::vector<float> inside;
    for (const glm::vec3& e : edges) {
        EXPECT_NEAR(glm::length(glm::vec2(e)), 1.0f, 1e-6f);
        inside.push_back(glm::dot(glm::vec2(e), glm::vec2(50.0f, 25.0f)) + e.z);
    }
    std::sort(inside.begin(), inside.end());
    EXPECT_NEAR(inside[0], 12.5f, 1e-4f);
    EXPECT_NEAR(inside[1], 12.5f, 1e-4f);
    EXPECT_NEAR(inside[2], 25.0f, 1e-4f);
    EXPECT_NEAR(inside[3], 25.0f, 1e-4f);
    // A texel beyond the right edge is outside it by as much.
    float least = 1e9f;
    for (const glm::vec3& e : edges)
        least = std::min(least, glm::dot(glm::vec2(e), glm::vec2(78.0f, 25.0f)) + e.z);
    EXPECT_NEAR(least, -3.0f, 1e-4f);
}

TEST(HullEdgesInImage, NoneForTooManyEdgesAPointBehindTheEyeOrAFlatHull) {
    const glm::vec2 texels(64.0f, 64.0f);
    std::vector<glm::vec3> octagon;
    for (int i = 0; i < 8; ++i) {
        const float a = glm::two_pi<float>() * static_cast<float>(i) / 8.0f;
        octagon.emplace_back(0.5f * std::cos(a), 0.5f * std::sin(a), 0.0f);
    }
    EXPECT_EQ(hullEdgesInImage(octagon, glm::mat4(1.0f), texels, 8).size(), 8u);
    EXPECT_TRUE(hullEdgesInImage(octagon, glm::mat4(1.0f), texels, 7).empty());
    // A perspective image whose eye sits at the origin looking down -z: a point at z > 0 lies
    // behind it.
    const glm::mat4 perspective = glm::perspective(1.0f, 1.0f, 0.1f, 10.0f);
    const std::vector<glm::vec3> ahead = {{-1, -1, -2}, {1, -1, -2}, {0, 1, -2}};
    EXPECT_EQ(hullEdgesInImage(ahead, perspective, texels, 8).size(), 3u);
    std::vector<glm::vec3> behind = ahead;
    behind[2].z = 1.0f;
    EXPECT_TRUE(hullEdgesInImage(behind, perspective, texels, 8).empty());
    EXPECT_TRUE(hullEdgesInImage({{0, 0, 0}, {0.5f, 0.5f, 0}, {-0.5f, -0.5f, 0}}, glm::mat4(1.0f),
                                 texels, 8)
                    .empty());
}

} // namespace
} // namespace vitrum
