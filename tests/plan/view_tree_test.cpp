#include "plan/view_tree.h"

#include "math/portal_math.h"
#include "support/test_scenes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <set>

namespace vitrum {
namespace {

using test::facingMirrors;
using test::lookingAt;
using test::place;
using test::translation;

RenderSettings settings(int maxDepth = 6) {
    RenderSettings s;
    s.width = 320;
    s.height = 240;
    s.maxDepth = maxDepth;
    return s;
}

// The accuracy report's frame (bench/accuracy.py): 480x270, depth 6.
RenderSettings reportSettings() {
    RenderSettings s = settings(6);
    s.width = 480;
    s.height = 270;
    return s;
}

Result<Scene> loadGlassCube() {
    return loadScene(std::string(VITRUM_SOURCE_DIR) + "/scenes/glass_cube.glb");
}

TEST(ViewTree, FacingMirrorsGiveDepthLimitPlusOneViews) {
    const Scene scene = facingMirrors();
    // Between the mirrors, looking at mirror A (z = -1.5) along -Z.
    const Camera camera = lookingAt({0.0f, 0.0f, 0.5f}, {0.0f, 0.0f, -1.5f}, 50.0f);
    for (int depth = 0; depth <= 6; ++depth) {
        const ViewTree tree = planViews(scene, camera, settings(depth));
        EXPECT_EQ(tree.views.size(), static_cast<size_t>(depth + 1)) << "depth " << depth;
        // A corridor: each view has one child, alternating mirrors, never its own portal.
        for (size_t i = 1; i < tree.views.size(); ++i) {
            EXPECT_EQ(tree.views[i].parent, static_cast<int>(i) - 1);
            EXPECT_EQ(tree.views[i].kind, ViewKind::Reflection);
            EXPECT_EQ(tree.views[i].mirrored, i % 2 == 1);
            if (i > 1) {
                EXPECT_NE(tree.views[i].portal, tree.views[i - 1].portal);
            }
        }
    }
}

TEST(ViewTree, MirrorViewIsTheMirroredCamera) {
    const Scene scene = facingMirrors();
    const Camera camera = lookingAt({0.2f, 0.1f, 0.5f}, {0.0f, 0.0f, -1.5f}, 50.0f);
    const ViewTree tree = planViews(scene, camera, settings(1));
    ASSERT_EQ(tree.views.size(), 2u);
    const View& child = tree.views[1];
    // Mirror A is the plane z = -1.5: the eye (0.2, 0.1, 0.5) mirrors to (0.2, 0.1, -3.5).
    EXPECT_NEAR(child.eye.x, 0.2f, 1e-5f);
    EXPECT_NEAR(child.eye.y, 0.1f, 1e-5f);
    EXPECT_NEAR(child.eye.z, -3.5f, 1e-5f);
    // Its view is the root's times the mirror matrix, and it keeps the front of the mirror.
    const glm::mat4 expected = tree.views[0].view * mirrorMatrix(Plane{{0, 0, 1}, 1.5f});
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            EXPECT_NEAR(child.view[c][r], expected[c][r], 1e-5f);
    EXPECT_GT(glm::dot(child.clipPlane, glm::vec4(0.0f, 0.0f, 0.0f, 1.0f)), 0.0f);
    EXPECT_LT(glm::dot(child.clipPlane, glm::vec4(0.0f, 0.0f, -2.0f, 1.0f)), 0.0f);
}

TEST(ViewTree, NarrowedFrustumMapsTheMirrorCornersOntoTheImageCorners) {
    const Scene scene = facingMirrors();
    const Camera camera = lookingAt({0.3f, 0.2f, 1.0f}, {0.0f, 0.0f, -1.5f}, 90.0f);
    const ViewTree tree = planViews(scene, camera, settings(1));
    ASSERT_EQ(tree.views.size(), 2u);
    const View& child = tree.views[1];
    const Portal& mirror = scene.portals[child.portal];
    // The whole mirror is in view; its outline is a rectangle facing the virtual eye squarely
    // in x and y, so its corners land on the image's corners, within half a pixel.
    glm::vec2 lo(1e9f), hi(-1e9f);
    for (const glm::vec3& corner : mirror.outline) {
        const glm::vec4 clip = child.projection * child.view * glm::vec4(corner, 1.0f);
        const glm::vec2 pixel = (0.5f * glm::vec2(clip) / clip.w + 0.5f) * float(child.width);
        lo = glm::min(lo, pixel);
        hi = glm::max(hi, pixel);
    }
    EXPECT_NEAR(lo.x, 0.0f, 0.5f);
    EXPECT_NEAR(lo.y, 0.0f, 0.5f);
    EXPECT_NEAR(hi.x, child.width, 0.5f);
    EXPECT_NEAR(hi.y, child.height, 0.5f);
}

TEST(ViewTree, MirrorSeenFromBehindHasNoChild) {
    const Scene scene = facingMirrors();
    // Behind mirror A, looking at its back.
    const Camera camera = lookingAt({0.0f, 0.0f, -3.0f}, {0.0f, 0.0f, -1.5f}, 50.0f);
    const ViewTree tree = planViews(scene, camera, settings());
    for (const View& view : tree.views) {
        if (view.parent == 0) {
            EXPECT_NE(scene.portals[view.portal].name, "mirror_a#0");
        }
    }
    bool found = false;
    for (const PortalDraw& draw : tree.views[0].portals)
        if (scene.portals[draw.portal].name == "mirror_a#0") {
            found = true;
            EXPECT_EQ(draw.stop, StopReason::BackFacing);
        }
    EXPECT_TRUE(found);
}

TEST(ViewTree, DarkMirrorsStopWhenThePathFallsBelowOneIn255) {
    // Tint 0.3: 0.3^4 = 0.0081 > 1/255 > 0.3^5 = 0.0024: four views below the root.
    const Scene scene = facingMirrors(0.3f);
    const Camera camera = lookingAt({0.0f, 0.0f, 0.5f}, {0.0f, 0.0f, -1.5f}, 50.0f);
    const ViewTree tree = planViews(scene, camera, settings(10));
    EXPECT_EQ(tree.views.size(), 5u);
    EXPECT_EQ(tree.views.back().portals.back().stop, StopReason::Faint);
}

TEST(ViewTree, NeverRecursesBeyondTheViewBudget) {
    // A box of six mirrors facing inwards, looked around from inside: every view sees five.
    Scene scene;
    scene.source = "mirror box";
    place(scene, "box", makeBox(glm::vec3(4.0f), 0, true), test::mirrorMaterial(), glm::mat4(1));
    (void)finalizeScene(scene);
    RenderSettings s = settings(64);
    s.maxViews = 300;
    const ViewTree tree = planViews(scene, lookingAt({0.3f, 0.2f, 0.1f}, {1, 0.5f, -1}, 100.0f), s);
    EXPECT_LE(tree.views.size(), 301u);
    EXPECT_GE(tree.views.size(), 200u);
    for (const View& view : tree.views)
        for (const PortalDraw& draw : view.portals)
            EXPECT_NE(draw.portal, view.portal); // never rendered into its own image
}

// Issue 13's bounded work: whatever the scene, a frame's views stay within the budget, the
// budget's statistics say where it cut, and the cut falls on the least valuable candidates.
void expectWithinTheBudget(const ViewTree& tree, const RenderSettings& s) {
    EXPECT_LE(tree.views.size(), static_cast<size_t>(s.maxViews) + 1);
    EXPECT_GT(tree.budget.cutByViews + tree.budget.cutByPixels, 0);
    EXPECT_GE(tree.budget.lowestPriority, tree.budget.highestCutPriority);
    EXPECT_LE(tree.budget.portalPixels, s.maxPortalPixels);
    for (const View& view : tree.views)
        EXPECT_LE(view.depth, s.maxDepth);
}

TEST(ViewTree, AHallOfAHundredFacingMirrorsStaysWithinTheBudgets) {
    // A hundred mirrors round a circle of 5 m, each facing its centre, seen from there.
    Scene scene;
    scene.source = "hall of mirrors";
    const int count = 100;
    const float radius = 5.0f;
    for (int i = 0; i < count; ++i) {
        const float a = 2.0f * glm::pi<float>() * static_cast<float>(i) / count;
        const float turn = std::atan2(-std::cos(a), -std::sin(a)); // +Z onto the inward normal
        place(scene, "mirror" + std::to_string(i),
              makeQuad(2.0f * glm::pi<float>() * radius / count, 2.0f, 0), test::mirrorMaterial(),
              glm::rotate(translation({radius * std::cos(a), 0.0f, radius * std::sin(a)}), turn,
                          glm::vec3(0, 1, 0)));
    }
    (void)finalizeScene(scene);
    ASSERT_EQ(scene.portals.size(), static_cast<size_t>(count));
    const RenderSettings s = settings(16);
    const ViewTree tree =
        planViews(scene, lookingAt({0.1f, 0.2f, 0.0f}, {1, 0.2f, 0.3f}, 90.0f), s);
    expectWithinTheBudget(tree, s);
    EXPECT_EQ(tree.views.size(), static_cast<size_t>(s.maxViews) + 1); // it fills the budget
}

TEST(ViewTree, AThousandSidedGlassCylinderStaysWithinTheBudgets) {
    Scene scene;
    scene.source = "glass cylinder";
    place(scene, "cylinder", makeCylinder(0.5f, 1.0f, 1000, 0), test::glassVolume(1.5f),
          glm::mat4(1));
    place(scene, "floor", makeQuad(10.0f, 10.0f, 0), test::unlitMaterial(glm::vec3(0.5f)),
          glm::rotate(translation({0, -1, 0}), glm::radians(-90.0f), glm::vec3(1, 0, 0)));
    (void)finalizeScene(scene);
    ASSERT_EQ(scene.portals.size(), 1002u); // the sides and the two caps
    const RenderSettings s = settings(6);
    const ViewTree tree = planViews(scene, lookingAt({0.3f, 0.8f, 3.0f}, {0, 0, 0}, 50.0f), s);
    expectWithinTheBudget(tree, s);
}

// A portal inside a portal inside a portal: three mirrors framed one inside another on one
// wall (4 m, 2 m and 1 m, each a little in front of the last) facing a fourth across the room,
// so that every view sees every mirror again, and a glass pane in front of them all.
Scene nestedPortals() {
    Scene scene;
    scene.source = "nested portals";
    for (const auto& [size, z] : {std::pair{4.0f, -3.0f}, {2.0f, -2.9f}, {1.0f, -2.8f}})
        place(scene, "mirror" + std::to_string(static_cast<int>(size)), makeQuad(size, size, 0),
              test::mirrorMaterial(0.95f), translation({0, 0, z}));
    place(scene, "facing", makeQuad(6.0f, 4.0f, 0), test::mirrorMaterial(0.95f),
          glm::rotate(translation({0, 0, 3.0f}), glm::pi<float>(), glm::vec3(0, 1, 0)));
    place(scene, "pane", makeBox({1.5f, 1.5f, 0.05f}, 0), test::glassVolume(1.5f),
          translation({0.2f, 0.1f, -1.5f}));
    (void)finalizeScene(scene);
    return scene;
}

TEST(ViewTree, PortalsInsidePortalsInsidePortalsStayWithinTheBudgets) {
    const Scene scene = nestedPortals();
    ASSERT_EQ(scene.portals.size(), 10u); // four mirrors and the pane's six faces
    const RenderSettings s; // the defaults: 128 views, depth 6, the default pixel budget
    const auto start = std::chrono::steady_clock::now();
    const ViewTree tree = planViews(scene, lookingAt({0.3f, 0.2f, 1.0f}, {0, 0, -3}, 60.0f), s);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    expectWithinTheBudget(tree, s);
    // Mirror images the size of the screen: the pixel budget (8.3 Mpx) scales them all down,
    // and it is spent.
    EXPECT_LT(tree.budget.imageScale, 1.0f);
    EXPECT_GE(tree.budget.portalPixels, s.maxPortalPixels * 9 / 10);
    // With images of a quarter texel a pixel (not 2), the view budget binds instead.
    RenderSettings small = s;
    small.portalTexelsPerPixel = 0.25f;
    const ViewTree views =
        planViews(scene, lookingAt({0.3f, 0.2f, 1.0f}, {0, 0, -3}, 60.0f), small);
    expectWithinTheBudget(views, small);
    EXPECT_EQ(views.views.size(), static_cast<size_t>(small.maxViews) + 1);
    EXPECT_GT(views.budget.cutByViews, 0);
    EXPECT_EQ(views.budget.imageScale, 1.0f);
    // Not a timing assertion: a bound a hundred times what it takes, against a planner whose
    // candidates would grow as 10^depth without the budget.
    EXPECT_LT(seconds, 5.0);
}

Scene glassCube() {
    Scene scene;
    scene.source = "glass cube";
    place(scene, "cube", makeBox(glm::vec3(1.0f), 0), test::glassVolume(1.5f), glm::mat4(1));
    place(scene, "floor", makeQuad(10.0f, 10.0f, 0), test::unlitMaterial(glm::vec3(0.5f)),
          glm::rotate(translation({0, -2, 0}), glm::radians(-90.0f), glm::vec3(1, 0, 0)));
    (void)finalizeScene(scene);
    return scene;
}

TEST(ViewTree, GlassCubeIsEnteredThroughTheFacesTowardsTheEyeAndLeftThroughTheOthers) {
    const Scene scene = glassCube();
    const Camera camera = lookingAt({2.0f, 1.5f, 3.0f}, glm::vec3(0.0f), 50.0f);
    const ViewTree tree = planViews(scene, camera, settings(2));
    const View& root = tree.views[0];
    EXPECT_EQ(root.volume, -1);
    std::set<std::string> entries;
    for (const PortalDraw& draw : root.portals) {
        const Portal& portal = scene.portals[draw.portal];
        EXPECT_GT(portal.plane.signedDistance(root.eye), 0.0f) << portal.name;
        if (draw.refraction >= 0) {
            entries.insert(portal.name);
            const View& inside = tree.views[draw.refraction];
            EXPECT_EQ(inside.kind, ViewKind::Refraction);
            EXPECT_EQ(inside.medium, 1.5f);
            // Inside, only the faces turned away from the entry are exits into air.
            for (const PortalDraw& exit : inside.portals) {
                EXPECT_NE(exit.portal, draw.portal);
                EXPECT_EQ(exit.nNear, 1.5f);
                EXPECT_EQ(exit.nFar, 1.0f);
                if (exit.refraction >= 0) {
                    EXPECT_EQ(tree.views[exit.refraction].medium, 1.0f);
                }
            }
        }
    }
    EXPECT_EQ(entries.size(), 3u); // +X, +Y, +Z face the eye
}

TEST(ViewTree, ObserverInsideAVolumeSeesFromItsMedium) {
    const Scene scene = glassCube();
    const ViewTree tree =
        planViews(scene, lookingAt({0.1f, 0.0f, 0.2f}, {0.1f, 1.0f, 0.0f}, 60.0f), settings(1));
    EXPECT_EQ(tree.views[0].volume, 0);
    EXPECT_EQ(tree.views[0].medium, 1.5f);
}

// Water 4 m deep under its surface (y = 0), 20 m wide.
Scene deepWater() {
    Scene scene;
    scene.source = "water";
    place(scene, "water", makeBox({20.0f, 4.0f, 20.0f}, 0), test::glassVolume(1.333f),
          translation({0, -2, 0}));
    (void)finalizeScene(scene);
    return scene;
}

// The root's draw of deepWater()'s surface, seen from `eye` under it `degrees` from its normal
// with a field of view of `fov` degrees, planned with `s`; null when it has none.
const PortalDraw* surfaceFromBelow(const Scene& scene, ViewTree& tree, const glm::vec3& eye,
                                   float degrees, float fov, const RenderSettings& s) {
    const glm::vec3 target =
        eye + glm::vec3(std::sin(glm::radians(degrees)), std::cos(glm::radians(degrees)), 0.0f);
    tree = planViews(scene, lookingAt(eye, target, fov), s);
    for (const PortalDraw& draw : tree.views[0].portals)
        if (scene.portals[draw.portal].plane.normal.y > 0.99f)
            return &draw;
    return nullptr;
}

TEST(ViewTree, GrazingViewFromUnderWaterIsTotallyReflected) {
    // Under a water surface (y = 0) looking at it 70° from its normal: beyond 48.6°.
    const Scene scene = deepWater();
    RenderSettings s = settings(1);
    s.fresnel = FresnelMode::None;
    ViewTree tree;
    const PortalDraw* surface = surfaceFromBelow(scene, tree, {0.0f, -1.0f, 0.0f}, 70.0f, 20.0f, s);
    ASSERT_EQ(tree.views[0].volume, 0);
    ASSERT_NE(surface, nullptr);
    EXPECT_EQ(surface->stop, StopReason::TotalInternalReflection);
    EXPECT_EQ(surface->refraction, -1);
    ASSERT_GE(surface->reflection, 0);
    EXPECT_EQ(tree.views[surface->reflection].kind, ViewKind::Reflection);
}

TEST(ViewTree, AFaceTotallyReflectedAtItsCentreStillRefractsWhereSeenNearlyHeadOn) {
    // Under a water surface (y = 0), 5 m from its centre, looking 75° from its normal with a
    // 60° field of view: the view's middle ray (75°) and the ray to the surface's centre (88°)
    // lie beyond the critical 48.6°, the frustum's upper rays (45°) inside Snell's window.
    const Scene scene = deepWater();
    for (const RefractionMode mode : {RefractionMode::Axis, RefractionMode::Paper}) {
        RenderSettings s = settings(1);
        s.fresnel = FresnelMode::None;
        s.refraction = mode;
        ViewTree tree;
        const PortalDraw* surface =
            surfaceFromBelow(scene, tree, {5.0f, -0.2f, 0.0f}, 75.0f, 60.0f, s);
        ASSERT_NE(surface, nullptr);
        // Both behaviours, each pixel taking the one its own ray calls for (surface.frag's
        // Fresnel term is 1 under total internal reflection).
        EXPECT_EQ(surface->stop, StopReason::None) << toString(mode);
        EXPECT_GE(surface->refraction, 0) << toString(mode);
        EXPECT_GE(surface->reflection, 0) << toString(mode);
    }
}

TEST(ViewTree, PerPortalRefractionModeOverridesTheGlobalOne) {
    Scene scene = glassCube();
    scene.instances[0].portalSettings.refraction = RefractionMode::Axis;
    const ViewTree tree =
        planViews(scene, lookingAt({0.0f, 0.0f, 3.0f}, glm::vec3(0)), settings(1));
    int refractions = 0;
    for (const View& view : tree.views)
        if (view.kind == ViewKind::Refraction) {
            ++refractions;
            EXPECT_EQ(view.mode, RefractionMode::Axis);
        }
    EXPECT_EQ(refractions, 1);
}

TEST(RenderSettingsValidation, NamesTheValueOutOfRange) {
    RenderSettings s;
    s.portalResolution = 0;
    EXPECT_EQ(validate(s).error().message, "portal resolution 0: must be 1 to 16384");
    s = RenderSettings{};
    s.maxDepth = -1;
    EXPECT_EQ(validate(s).error().message, "max depth -1: must be 0 to 64");
    s = RenderSettings{};
    s.mapping = {Mapping::Kind::Grid, 0};
    EXPECT_EQ(validate(s).error().message, "mapping grid:0: N must be 1 to 64");
    s = RenderSettings{};
    s.maxPortalPixels = 0;
    EXPECT_EQ(validate(s).error().message,
              "max portal pixels 0: must be 1 to 17179869184 (for no portal views: max views 0)");
    s = RenderSettings{};
    s.portalTexelsPerPixel = std::numeric_limits<float>::quiet_NaN();
    EXPECT_EQ(validate(s).error().message, "portal texels per pixel nan: must be 0.0625 to 16");
    s = RenderSettings{};
    s.vertexMinWorth = -1.0f;
    EXPECT_EQ(validate(s).error().message,
              "vertex min worth -1: must be 0 to 1 (a share of the frame's pixels)");
    s = RenderSettings{};
    s.exactReflectionMinWorth = std::numeric_limits<float>::quiet_NaN();
    EXPECT_EQ(validate(s).error().message,
              "exact reflection min worth nan: must be 0 to 1 (a share of the frame's pixels)");
    s = RenderSettings{};
    s.maxViews = 100001;
    const std::optional<SettingProblem> problem = findProblem(s);
    ASSERT_TRUE(problem);
    EXPECT_EQ(problem->setting, "maxViews");
    EXPECT_EQ(problem->value, "100001");
    EXPECT_EQ(problem->reason, "must be 0 to 100000");
    EXPECT_TRUE(validate(RenderSettings{}));
    EXPECT_FALSE(findProblem(RenderSettings{}));
}

} // namespace
} // namespace vitrum

namespace vitrum {
namespace {

// A 1 m glass cube at the origin, seen from (0.3, 0.5, 3) looking at (0.25, 0, 0): the view
// direction meets the +Z face off its centre.
ViewTree cubeFrom(RefractionMode mode) {
    Scene scene;
    scene.source = "cube";
    test::place(scene, "cube", makeBox(glm::vec3(1.0f), 0), test::glassVolume(1.5f),
                glm::mat4(1.0f));
    (void)finalizeScene(scene);
    RenderSettings s;
    s.width = s.height = 200;
    s.maxDepth = 1;
    s.refraction = mode;
    s.fresnel = FresnelMode::None;
    return planViews(scene, test::lookingAt({0.3f, 0.5f, 3.0f}, {0.25f, 0.0f, 0.0f}, 60.0f), s);
}

glm::vec3 virtualEyeOfFrontFace(const ViewTree& tree) {
    for (const View& view : tree.views)
        if (view.kind == ViewKind::Refraction &&
            std::abs(glm::dot(glm::normalize(-glm::vec3(glm::inverse(view.view)[2])),
                              glm::vec3(0, 0, 1))) > 0.5f)
            return view.eye;
    ADD_FAILURE() << "no refraction view through the +Z face";
    return glm::vec3(0.0f);
}

TEST(ViewTree, PaperCenterTurnsTheEyeAboutThePortalsCentreAndPaperAboutTheHitPoint) {
    const glm::vec3 eye(0.3f, 0.5f, 3.0f);
    auto expected = [&](glm::vec3 p) {
        const glm::vec3 vi = p - eye;
        const std::optional<glm::vec3> vref =
            refractDirection(glm::normalize(vi), {0.0f, 0.0f, 1.0f}, 1.0f / 1.5f);
        return p - glm::length(vi) * *vref;
    };
    // The view direction meets z = 0.5 at this point; the face's centre is (0, 0, 0.5).
    const glm::vec3 forward = glm::normalize(glm::vec3(0.25f, 0.0f, 0.0f) - eye);
    const glm::vec3 hit = eye + forward * ((0.5f - eye.z) / forward.z);
    const glm::vec3 paper = virtualEyeOfFrontFace(cubeFrom(RefractionMode::Paper));
    const glm::vec3 centre = virtualEyeOfFrontFace(cubeFrom(RefractionMode::PaperCenter));
    for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(paper[c], expected(hit)[c], 1e-4f);
        EXPECT_NEAR(centre[c], expected({0.0f, 0.0f, 0.5f})[c], 1e-4f);
    }
}

TEST(ViewTree, MirrorSeenNearlyEdgeOnGivesAFiniteViewOrNone) {
    const Scene scene = test::facingMirrors();
    for (float degrees : {85.0f, 89.0f, 89.9f}) {
        // From 1 m in front of mirror A's centre line, at `degrees` from its normal.
        const float a = glm::radians(degrees);
        const glm::vec3 eye(std::sin(a) * 2.0f, 0.1f, -1.5f + std::cos(a) * 2.0f);
        const ViewTree tree =
            planViews(scene, lookingAt(eye, {0.0f, 0.0f, -1.5f}, 60.0f), settings(1));
        for (const View& view : tree.views)
            for (int c = 0; c < 4; ++c)
                for (int r = 0; r < 4; ++r) {
                    ASSERT_TRUE(std::isfinite(view.projection[c][r])) << degrees;
                    ASSERT_TRUE(std::isfinite(view.view[c][r])) << degrees;
                }
    }
}

} // namespace
} // namespace vitrum

namespace vitrum {
namespace {

// A pool: a water box (n = 1.333) whose surface is y = 0, 1 m deep.
Scene waterBox() {
    Scene scene;
    scene.source = "pool";
    place(scene, "water", makeBox({4.0f, 1.0f, 4.0f}, 0), test::glassVolume(1.333f),
          translation({0.0f, -0.5f, 0.0f}));
    place(scene, "bottom", makeQuad(10.0f, 10.0f, 0), test::unlitMaterial(glm::vec3(0.5f)),
          glm::rotate(translation({0, -1.2f, 0}), glm::radians(-90.0f), glm::vec3(1, 0, 0)));
    (void)finalizeScene(scene);
    return scene;
}

const View* childThrough(const ViewTree& tree, const Scene& scene, const View& parent,
                         glm::vec3 normal) {
    for (const PortalDraw& draw : parent.portals)
        if (draw.refraction >= 0 &&
            glm::dot(scene.portals[draw.portal].plane.normal, normal) > 0.999f)
            return &tree.views[draw.refraction];
    return nullptr;
}

void expectSameMatrix(const glm::mat4& a, const glm::mat4& b) {
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            EXPECT_NEAR(a[c][r], b[c][r], 1e-6f);
}

TEST(ViewTree, VertexModeChildrenKeepTheParentsEyeAndViewAndChainTheirFaces) {
    const Scene scene = waterBox();
    RenderSettings s = settings(3);
    s.refraction = RefractionMode::Vertex;
    s.fresnel = FresnelMode::None;
    const ViewTree tree = planViews(scene, lookingAt({0.5f, 2.0f, 2.5f}, {0, -1, 0}, 60.0f), s);
    const View& root = tree.views[0];
    const View* inside = childThrough(tree, scene, root, {0, 1, 0});
    ASSERT_NE(inside, nullptr);
    EXPECT_EQ(inside->mode, RefractionMode::Vertex);
    expectSameMatrix(inside->view, root.view);
    EXPECT_EQ(inside->eye, root.eye);
    EXPECT_EQ(inside->volume, 0);
    ASSERT_EQ(inside->warp.count, 1);
    EXPECT_NEAR(inside->warp.normal.y, 1.0f, 1e-6f);
    EXPECT_NEAR(inside->warp.offsets[0], 0.0f, 1e-6f);
    EXPECT_EQ(inside->warp.indices[0], 1.0f);
    EXPECT_EQ(inside->warp.indices[1], 1.333f);
    // It keeps what lies below the surface.
    EXPECT_GT(glm::dot(inside->clipPlane, glm::vec4(0, -0.5f, 0, 1)), 0.0f);
    EXPECT_LT(glm::dot(inside->clipPlane, glm::vec4(0, 0.5f, 0, 1)), 0.0f);
    // The bottom face is parallel to the surface: still the real eye, two interfaces.
    const View* below = childThrough(tree, scene, *inside, {0, -1, 0});
    ASSERT_NE(below, nullptr);
    EXPECT_EQ(below->mode, RefractionMode::Vertex);
    expectSameMatrix(below->view, root.view);
    ASSERT_EQ(below->warp.count, 2);
    EXPECT_NEAR(below->warp.offsets[1], 1.0f, 1e-5f);
    EXPECT_EQ(below->warp.indices[2], 1.0f);
    EXPECT_EQ(below->volume, -1);
    // A side face is not parallel to the surface: still the real eye, a chain of two planes
    // of their own (the side's normal towards the light arriving from inside).
    int chains = 0;
    for (const PortalDraw& draw : inside->portals)
        if (draw.refraction >= 0 && std::abs(scene.portals[draw.portal].plane.normal.y) < 0.5f) {
            const View& side = tree.views[draw.refraction];
            const Portal& face = scene.portals[draw.portal];
            EXPECT_EQ(side.mode, RefractionMode::Vertex);
            ASSERT_EQ(side.warp.count, 2);
            EXPECT_FALSE(side.warp.parallel);
            EXPECT_NEAR(side.warp.normals[0].y, 1.0f, 1e-6f);
            EXPECT_NEAR(glm::dot(side.warp.normals[1], face.plane.normal), -1.0f, 1e-6f);
            EXPECT_EQ(side.warp.indices[1], 1.333f);
            EXPECT_EQ(side.warp.indices[2], 1.0f);
            EXPECT_EQ(side.eye, root.eye);
            expectSameMatrix(side.view, root.view);
            EXPECT_EQ(side.volume, -1);
            ++chains;
        }
    EXPECT_GT(chains, 0);
    // Reflections inside a warped view: with RenderSettings::warpReflections (the default) an
    // exact one, a reflecting plane of the view's chain, beside its fallback from the
    // approximate camera (`axis`), which alone is made without.
    EXPECT_GT(glm::distance(inside->approxEye, root.eye), 0.1f);
    int reflections = 0;
    for (const PortalDraw& draw : inside->portals)
        if (draw.reflection >= 0) {
            const View& r = tree.views[draw.reflection];
            ASSERT_EQ(r.warp.count, 2);
            EXPECT_TRUE(r.warp.reflects(1));
            EXPECT_EQ(r.eye, root.eye);
            EXPECT_NE(r.mirrored, inside->mirrored);
            EXPECT_TRUE(r.coverage);
            ASSERT_GE(draw.reflectionFallback, 0);
            const View& f = tree.views[draw.reflectionFallback];
            EXPECT_EQ(f.warp.count, 0);
            EXPECT_TRUE(f.fallback);
            EXPECT_FALSE(f.coverage);
            EXPECT_EQ(f.worth, r.worth);
            EXPECT_EQ(r.priority, 0.5f * f.priority); // the fallback goes first
            ++reflections;
        }
    EXPECT_GT(reflections, 0);
    s.warpReflections = false;
    const ViewTree approximate =
        planViews(scene, lookingAt({0.5f, 2.0f, 2.5f}, {0, -1, 0}, 60.0f), s);
    const View* inWater = childThrough(approximate, scene, approximate.views[0], {0, 1, 0});
    ASSERT_NE(inWater, nullptr);
    for (const PortalDraw& draw : inWater->portals) {
        EXPECT_LT(draw.reflectionFallback, 0);
        if (draw.reflection >= 0) {
            EXPECT_EQ(approximate.views[draw.reflection].warp.count, 0);
        }
    }
}

TEST(ViewTree, VertexModeFromUnderWaterWarpsFromTheWaterIntoTheAir) {
    const Scene scene = waterBox();
    RenderSettings s = settings(1);
    s.refraction = RefractionMode::Vertex;
    s.fresnel = FresnelMode::None;
    const ViewTree tree =
        planViews(scene, lookingAt({0.0f, -0.5f, 0.5f}, {0.3f, 1.0f, -0.5f}, 60.0f), s);
    ASSERT_EQ(tree.views[0].volume, 0);
    const View* up = childThrough(tree, scene, tree.views[0], {0, 1, 0});
    ASSERT_NE(up, nullptr);
    ASSERT_EQ(up->warp.count, 1);
    EXPECT_NEAR(up->warp.normal.y, -1.0f, 1e-6f); // towards the eye
    EXPECT_EQ(up->warp.indices[0], 1.333f);
    EXPECT_EQ(up->warp.indices[1], 1.0f);
    EXPECT_EQ(up->eye, tree.views[0].eye);
    EXPECT_EQ(up->volume, -1);
}

// Two mirrors facing a camera at the origin that looks down -Z with a 90° field of view, 2 m
// away in the plane z = -2: at 320 x 240 a metre there spans 240 / (2 * 2 * tan 45°) = 60
// pixels. The wide one (0.5 m x 0.25 m, tint 1) covers 30 x 15 = 450 pixels and is worth 450;
// the small one (0.25 m square, tint 0.8) covers 15 x 15 = 225 pixels and is worth 180.
// Coplanar, they do not see each other.
Scene twoMirrors() {
    Scene scene;
    scene.source = "two mirrors";
    place(scene, "wide", makeQuad(0.5f, 0.25f, 0), test::mirrorMaterial(1.0f),
          translation({-0.5f, 0.0f, -2.0f}));
    place(scene, "small", makeQuad(0.25f, 0.25f, 0), test::mirrorMaterial(0.8f),
          translation({0.5f, 0.0f, -2.0f}));
    (void)finalizeScene(scene);
    return scene;
}

int portalOf(const Scene& scene, const std::string& instance) {
    for (size_t p = 0; p < scene.portals.size(); ++p)
        if (scene.instances[scene.portals[p].instance].name == instance)
            return static_cast<int>(p);
    return -1;
}

const PortalDraw* drawOf(const View& view, int portal) {
    for (const PortalDraw& draw : view.portals)
        if (draw.portal == portal)
            return &draw;
    return nullptr;
}

const Camera kTowardsTheMirrors = lookingAt({0, 0, 0}, {0, 0, -1}, 90.0f);

TEST(ViewTree, AViewIsWorthThePixelsItsPortalCoversTimesItsWeight) {
    const Scene scene = twoMirrors();
    const ViewTree tree = planViews(scene, kTowardsTheMirrors, settings(1));
    ASSERT_EQ(tree.views.size(), 3u);
    // Most valuable first.
    EXPECT_EQ(tree.views[1].portal, portalOf(scene, "wide"));
    EXPECT_EQ(tree.views[2].portal, portalOf(scene, "small"));
    EXPECT_NEAR(tree.views[1].worth, 450.0f, 0.01f * 450.0f);
    EXPECT_NEAR(tree.views[2].worth, 180.0f, 0.01f * 180.0f);
    EXPECT_FLOAT_EQ(tree.views[0].worth, 320.0f * 240.0f);
    EXPECT_NEAR(tree.budget.lowestPriority, 180.0f, 0.01f * 180.0f);
}

TEST(ViewTree, TheViewBudgetCutsTheLeastValuableView) {
    const Scene scene = twoMirrors();
    RenderSettings s = settings(1);
    s.maxViews = 1;
    const ViewTree tree = planViews(scene, kTowardsTheMirrors, s);
    ASSERT_EQ(tree.views.size(), 2u);
    EXPECT_EQ(tree.views[1].portal, portalOf(scene, "wide"));
    const PortalDraw* small = drawOf(tree.views[0], portalOf(scene, "small"));
    ASSERT_NE(small, nullptr);
    EXPECT_EQ(small->reflection, -1);
    EXPECT_EQ(small->stop, StopReason::Budget);
    EXPECT_EQ(tree.budget.cutByViews, 1);
    EXPECT_EQ(tree.budget.cutByPixels, 0);
    EXPECT_NEAR(tree.budget.highestCutPriority, 180.0f, 0.01f * 180.0f);
    // The cut is said where the tree is described.
    EXPECT_NE(describe(tree, scene).find("small#0: view budget"), std::string::npos);
    EXPECT_NE(describe(tree, scene).find("cut: 1 candidates by the view budget"),
              std::string::npos);
}

TEST(ViewTree, AdaptiveImagesHaveTwoTexelsAPixelInThePortalsShape) {
    const Scene scene = twoMirrors();
    const ViewTree tree = planViews(scene, kTowardsTheMirrors, settings(1));
    ASSERT_EQ(tree.views.size(), 3u);
    // 30 x 15 pixels at 2 texels a pixel: 60 x 30, in steps of 16: 64 x 32.
    EXPECT_EQ(tree.views[1].width, 64);
    EXPECT_EQ(tree.views[1].height, 32);
    // 15 x 15 pixels: 30 x 30, so 32 x 32.
    EXPECT_EQ(tree.views[2].width, 32);
    EXPECT_EQ(tree.views[2].height, 32);
    EXPECT_EQ(tree.budget.portalPixels, 64 * 32 + 32 * 32);
    // One texel a pixel: 30 x 15 -> 32 x 16, and the smallest side is 16.
    RenderSettings s = settings(1);
    s.portalTexelsPerPixel = 1.0f;
    const ViewTree coarse = planViews(scene, kTowardsTheMirrors, s);
    EXPECT_EQ(coarse.views[1].width, 32);
    EXPECT_EQ(coarse.views[1].height, 16);
    EXPECT_EQ(coarse.views[2].width, 16);
    EXPECT_EQ(coarse.views[2].height, 16);
    // At most the GL's largest texture a side.
    s.portalTexelsPerPixel = 16.0f; // 480 x 240 wanted
    const ViewTree clamped = planViews(scene, kTowardsTheMirrors, s, 256);
    EXPECT_EQ(clamped.views[1].width, 256);
    EXPECT_EQ(clamped.views[1].height, 240);
    // A fixed resolution, for every portal.
    s.portalResolution = 100;
    const ViewTree fixed = planViews(scene, kTowardsTheMirrors, s);
    EXPECT_EQ(fixed.views[1].width, 100);
    EXPECT_EQ(fixed.views[2].height, 100);
}

// A view is blended in at its weight: under half, its image has fewer texels a pixel, along
// each axis in proportion down to a quarter.
TEST(ViewTree, AFaintViewsImageHasFewerTexelsAPixel) {
    RenderSettings s = settings(1);
    s.portalTexelsPerPixel = 8.0f; // the wide mirror's 30 x 15 pixels: 240 x 120 at full weight
    const auto imageAtTint = [&](float tint) {
        Scene scene;
        place(scene, "wide", makeQuad(0.5f, 0.25f, 0), test::mirrorMaterial(tint),
              translation({-0.5f, 0.0f, -2.0f}));
        (void)finalizeScene(scene);
        const ViewTree tree = planViews(scene, kTowardsTheMirrors, s);
        EXPECT_EQ(tree.views.size(), 2u);
        EXPECT_NEAR(tree.views.back().weight, tint, 1e-6f);
        return glm::ivec2(tree.views.back().width, tree.views.back().height);
    };
    EXPECT_EQ(imageAtTint(1.0f), glm::ivec2(240, 128));
    EXPECT_EQ(imageAtTint(0.5f), glm::ivec2(240, 128));
    EXPECT_EQ(imageAtTint(0.25f), glm::ivec2(128, 64)); // 4 texels a pixel: 120 x 60
    EXPECT_EQ(imageAtTint(0.1f), glm::ivec2(64, 32));   // the least, 2: 60 x 30
    EXPECT_EQ(imageAtTint(0.02f), glm::ivec2(64, 32));
}

TEST(ViewTree, ThePixelBudgetScalesEveryAdaptiveImageByOneFactor) {
    const Scene scene = twoMirrors();
    RenderSettings s = settings(1);
    // 16 texels a pixel: the wide mirror wants 480 x 240, the small one 240 x 240, 172,800 in
    // all; a third of that fits.
    s.portalTexelsPerPixel = 16.0f;
    s.maxPortalPixels = 57600;
    const ViewTree tree = planViews(scene, kTowardsTheMirrors, s);
    ASSERT_EQ(tree.views.size(), 3u);
    EXPECT_EQ(tree.budget.cutByPixels, 0);
    EXPECT_LE(tree.budget.portalPixels, s.maxPortalPixels);
    EXPECT_GE(tree.budget.portalPixels, s.maxPortalPixels * 9 / 10); // and it is spent
    // Both keep their shape, scaled by about the same factor (a third of the area: 0.58 a
    // side), to within a step of 16 texels; the more valuable, wide one first gets what the
    // steps leave over.
    const float scale = tree.budget.imageScale;
    EXPECT_NEAR(scale, std::sqrt(1.0f / 3.0f), 0.05f);
    const View& wide = tree.views[1];
    const View& small = tree.views[2];
    EXPECT_EQ(wide.portal, portalOf(scene, "wide"));
    EXPECT_NEAR(wide.width, 480.0f * scale, 16.0f);
    EXPECT_NEAR(wide.height, 240.0f * scale, 16.0f);
    EXPECT_NEAR(small.width, 240.0f * scale, 16.0f);
    EXPECT_EQ(small.width, small.height);
    EXPECT_GE(static_cast<float>(wide.width) / 480.0f, static_cast<float>(small.width) / 240.0f);
    // A texel still stands for the final-image pixels it covers: 30 x 15 and 15 x 15.
    EXPECT_NEAR(finalImageSize(wide).x * finalImageSize(wide).y, 30.0f * 15.0f, 0.02f * 450.0f);
    EXPECT_NEAR(finalImageSize(small).x * finalImageSize(small).y, 15.0f * 15.0f, 0.02f * 225.0f);
    // The scale is said where the tree is described.
    EXPECT_NE(describe(tree, scene).find("every adaptive image scaled to"), std::string::npos);
}

TEST(ViewTree, ThePixelBudgetCutsOnlyWhatDoesNotFitAtTheSmallestSize) {
    const Scene scene = twoMirrors();
    RenderSettings s = settings(1);
    // Unscaled, 64 x 32 and 32 x 32. Scaled until both fit, the wide one takes what is left.
    s.maxPortalPixels = 64 * 32 + 256;
    ViewTree tree = planViews(scene, kTowardsTheMirrors, s);
    ASSERT_EQ(tree.views.size(), 3u);
    EXPECT_EQ(tree.views[1].width, 64);
    EXPECT_EQ(tree.views[1].height, 32);
    EXPECT_EQ(tree.views[2].width, 16);
    EXPECT_EQ(tree.views[2].height, 16);
    EXPECT_EQ(tree.budget.portalPixels, s.maxPortalPixels);
    // Two smallest images (16 x 16) need 512 pixels: with one less the small one is cut.
    s.maxPortalPixels = 511;
    tree = planViews(scene, kTowardsTheMirrors, s);
    ASSERT_EQ(tree.views.size(), 2u);
    EXPECT_EQ(tree.views[1].width * tree.views[1].height, 256);
    EXPECT_EQ(drawOf(tree.views[0], portalOf(scene, "small"))->stop, StopReason::PixelBudget);
    EXPECT_EQ(tree.budget.cutByPixels, 1);
    // Fixed images are never scaled: the second 100 x 100 does not fit.
    s.portalResolution = 100;
    s.maxPortalPixels = 15000;
    tree = planViews(scene, kTowardsTheMirrors, s);
    ASSERT_EQ(tree.views.size(), 2u);
    EXPECT_EQ(tree.views[1].portal, portalOf(scene, "wide"));
    EXPECT_EQ(tree.views[1].width, 100);
    EXPECT_EQ(tree.budget.cutByPixels, 1);
}

TEST(ViewTree, APortalFartherThanItsRangeGetsNoView) {
    Scene scene = twoMirrors();
    // The wide mirror's nearest point, (-0.25, 0, -2), is sqrt(0.25² + 2²) = 2.0156 m away;
    // the small one's, (0.375, 0, -2), 2.0349 m.
    RenderSettings s = settings(1);
    s.portalRange = 2.01f;
    ViewTree tree = planViews(scene, kTowardsTheMirrors, s);
    EXPECT_EQ(tree.views.size(), 1u);
    EXPECT_EQ(drawOf(tree.views[0], portalOf(scene, "wide"))->stop, StopReason::OutOfRange);
    s.portalRange = 2.02f;
    tree = planViews(scene, kTowardsTheMirrors, s);
    ASSERT_EQ(tree.views.size(), 2u);
    EXPECT_EQ(tree.views[1].portal, portalOf(scene, "wide"));
    EXPECT_EQ(drawOf(tree.views[0], portalOf(scene, "small"))->stop, StopReason::OutOfRange);
    // A portal's own range wins over the global one.
    scene.instances[scene.portals[portalOf(scene, "small")].instance].portalSettings.range = 3.0f;
    tree = planViews(scene, kTowardsTheMirrors, s);
    EXPECT_EQ(tree.views.size(), 3u);
    EXPECT_NE(describe(tree, scene).find("view 2: reflection of small#0"), std::string::npos);
}

TEST(ViewTree, AChildIsNeverWorthMoreThanItsParent) {
    const Scene scene = facingMirrors();
    const Camera camera = lookingAt({0.2f, 0.1f, 0.5f}, {0.0f, 0.0f, -1.5f}, 50.0f);
    const ViewTree tree = planViews(scene, camera, settings(6));
    ASSERT_GT(tree.views.size(), 3u);
    for (size_t i = 1; i < tree.views.size(); ++i) {
        const View& view = tree.views[i];
        EXPECT_LT(view.parent, static_cast<int>(i)); // every view after its parent
        EXPECT_LE(view.worth, tree.views[view.parent].worth) << "view " << i;
    }
}

TEST(ViewTree, VertexModeGoesToTheViewsWorthIt) {
    const Scene scene = glassCube();
    const Camera camera = lookingAt({2.0f, 1.5f, 3.0f}, glm::vec3(0.0f), 50.0f);
    RenderSettings s = settings(2);
    s.refraction = RefractionMode::Vertex;
    s.vertexMinWorth = 0.0f;
    int warped = 0;
    for (const View& view : planViews(scene, camera, s).views)
        warped += view.kind == ViewKind::Refraction && view.mode == RefractionMode::Vertex;
    EXPECT_GT(warped, 0);
    // No view is worth the whole frame: all axis.
    s.vertexMinWorth = 1.0f;
    for (const View& view : planViews(scene, camera, s).views)
        if (view.kind == ViewKind::Refraction) {
            EXPECT_EQ(view.mode, RefractionMode::Axis);
            EXPECT_EQ(view.warp.count, 0);
        }
}

// Exact reflections (RenderSettings::warpReflections) under any view budget: an exact one is
// made only beside its fallback, which the budget takes first (a draw left with the fallback
// alone shows it as its reflection); under an exact reflection every child is exact too, what
// could only be approximate being left to the fallback.
TEST(ViewTree, AnExactReflectionGoesOnlyWithItsFallbackAndHasOnlyExactViewsUnderIt) {
    Result<Scene> loaded = loadGlassCube();
    ASSERT_TRUE(loaded) << loaded.error().message;
    const Scene& scene = *loaded;
    RenderSettings s = reportSettings();
    s.exactReflectionMinWorth = 0.0f; // as vertex mode: the cube's are worth 1 to 3 % of the frame
    int pairs = 0, alone = 0, leftToFallback = 0;
    // At a higher vertexMinWorth, views under exact reflections worth less are left to the
    // fallbacks.
    for (const float vertexMinWorth : {0.002f, 0.01f})
        for (const int budget : {4, 8, 16, 32, 64, 128}) {
            s.maxViews = budget;
            s.vertexMinWorth = vertexMinWorth;
            const ViewTree tree = planViews(scene, *scene.findCamera("corner"), s);
            for (const View& view : tree.views)
                for (const PortalDraw& draw : view.portals) {
                    leftToFallback += draw.stop == StopReason::LeftToFallback ? 1 : 0;
                    if (draw.reflectionFallback >= 0) {
                        ++pairs;
                        ASSERT_GE(draw.reflection, 0);
                        const View& exact = tree.views[draw.reflection];
                        EXPECT_GT(exact.warp.count, 0);
                        EXPECT_TRUE(exact.coverage);
                        EXPECT_LT(draw.reflectionFallback, draw.reflection); // made first
                        // The fallback is the reflection from the exact one's approximate camera.
                        expectSameMatrix(tree.views[draw.reflectionFallback].view,
                                         exact.approxView);
                    } else if (draw.reflection >= 0 && tree.views[draw.reflection].fallback &&
                               !view.fallback) {
                        ++alone; // a pair's fallback (not a view under one): its exact view was cut
                        EXPECT_FALSE(view.coverage);
                    }
                    if (!view.coverage)
                        continue;
                    for (const int child : {draw.reflection, draw.refraction})
                        if (child >= 0) {
                            EXPECT_GT(tree.views[child].warp.count, 0);
                            EXPECT_TRUE(tree.views[child].coverage);
                        }
                }
            EXPECT_GE(tree.budget.lowestPriority, tree.budget.highestCutPriority);
        }
    EXPECT_GT(pairs, 0);
    EXPECT_GT(alone, 0);
    EXPECT_GT(leftToFallback, 0);
}

// A reflection inside a warped view is drawn from the `axis` camera mirrored (alone, or as an
// exact reflection's fallback). `axis` is paraxial: its rays leave the plane it refracts
// through as the true ones do only near the point it turns about, so that point is where the
// view sees the reflection's middle, not where the eye looks. Checked on the glass cube from
// above (its side faces' total internal reflections seen through the top), 480x270: over a grid of
// rays through each reflection's image that meet its face, the angle between the camera's ray
// and the true path arriving at the point it sees there.
TEST(ViewTree, AReflectionInsideAWarpedViewIsSeenFromTheAxisCameraOfItsOwnMiddle) {
    // Inside the portal's (convex) outline.
    const auto onFace = [](const Portal& portal, const glm::vec3& x) {
        const std::vector<glm::vec3>& o = portal.outline;
        for (size_t k = 0; k < o.size(); ++k) {
            const glm::vec3 edge = o[(k + 1) % o.size()] - o[k];
            if (glm::dot(glm::cross(edge, x - o[k]), portal.plane.normal) < 0.0f)
                return false;
        }
        return true;
    };
    Result<Scene> loaded = loadGlassCube();
    ASSERT_TRUE(loaded) << loaded.error().message;
    const Scene& scene = *loaded;
    RenderSettings s = reportSettings();
    s.exactReflectionMinWorth = 1.0f; // every reflection the `axis` one alone
    const ViewTree tree =
        planViews(scene, lookingAt({0.0f, 2.651f, 1.5f}, {0.0f, 1.151f, 0.0f}, 40.0f), s);
    int reflections = 0, samples = 0;
    double sum = 0.0, sumOfTheViewsCamera = 0.0;
    for (const View& view : tree.views) {
        if (view.warp.count != 1 || view.warp.reflections != 0)
            continue;
        for (const PortalDraw& draw : view.portals) {
            if (draw.reflection < 0)
                continue;
            ++reflections;
            const View& reflection = tree.views[draw.reflection];
            const Plane& face = scene.portals[reflection.portal].plane;
            // The unmirrored camera's eye, against the view's own `axis` camera's.
            const glm::vec3 eye = glm::vec3(mirrorMatrix(face) * glm::vec4(reflection.eye, 1.0f));
            const glm::mat4 toWorld = glm::inverse(reflection.projection * reflection.view);
            for (int i = -2; i <= 2; ++i)
                for (int j = -2; j <= 2; ++j) {
                    // The image's ray, where it meets the face, and the true path to there.
                    const glm::vec2 ndc(0.4f * i, 0.4f * j);
                    const glm::vec4 nearPoint = toWorld * glm::vec4(ndc, -1.0f, 1.0f);
                    const glm::vec4 farPoint = toWorld * glm::vec4(ndc, 1.0f, 1.0f);
                    const glm::vec3 a = glm::vec3(nearPoint) / nearPoint.w;
                    const glm::vec3 b = glm::vec3(farPoint) / farPoint.w;
                    const float da = face.signedDistance(a), db = face.signedDistance(b);
                    ASSERT_NE(da, db);
                    const glm::vec3 x = a + (b - a) * (da / (da - db));
                    const RefractedPath path = refractedPath(view.warp, view.eye, x);
                    if (!path.exact || !onFace(scene.portals[reflection.portal], x))
                        continue;
                    const auto offPath = [&](const glm::vec3& from) {
                        const float c = glm::dot(glm::normalize(x - from), path.direction);
                        return glm::degrees(std::acos(std::clamp(c, -1.0f, 1.0f)));
                    };
                    ++samples;
                    sum += offPath(eye);
                    sumOfTheViewsCamera += offPath(view.approxEye);
                }
        }
    }
    ASSERT_GE(reflections, 3);
    ASSERT_GT(samples, 2 * reflections);
    const double mean = sum / samples, meanOfTheViewsCamera = sumOfTheViewsCamera / samples;
    std::printf("  %d reflections, %d rays: the camera %.3f degrees off the true path on "
                "average, the view's own axis camera %.3f\n",
                reflections, samples, mean, meanOfTheViewsCamera);
    // 0.83 against 1.41 degrees (152 rays of 8 reflections); with the view's own camera, as
    // before 2026-12-24, the two were the same.
    EXPECT_LT(mean, 0.7 * meanOfTheViewsCamera);
}

// The tessellation's remaining error, measured on the CPU with the level rule the control
// shader uses: for every edge segment and every small triangle of a uniform grid at the inner
// level (GL's inner pattern is rings of about that size), the distance in final-image pixels
// (finalImageSize) between where a point's exact warp lands and where the flat tessellated
// triangle draws it.
TEST(VertexTessellation, ErrorBetweenTessellatedVerticesStaysBelowAPixelOnThePool) {
    Result<Scene> loaded = loadScene(std::string(VITRUM_SOURCE_DIR) + "/scenes/water_pool.glb");
    ASSERT_TRUE(loaded) << loaded.error().message;
    const Scene& scene = *loaded;
    for (const bool warpReflections : {false, true})
        for (const char* name : {"above", "grazing", "under_water"}) {
            RenderSettings s;
            s.width = 1280;
            s.height = 720;
            s.maxDepth = 2;
            s.refraction = RefractionMode::Vertex;
            s.vertexMinWorth = 0.0f; // every refraction view warped
            s.portalResolution = 256;
            s.warpReflections = warpReflections;
            const ViewTree tree = planViews(scene, *scene.findCamera(name), s);
            double worst = 0.0, sum = 0.0;
            size_t samples = 0, views = 0, overAPixel = 0;
            for (const View& view : tree.views) {
                if (view.warp.count == 0)
                    continue;
                ++views;
                const glm::mat4 vp = view.projection * view.view;
                const glm::vec2 half = 0.5f * finalImageSize(view);
                auto warped = [&](glm::vec3 x) {
                    return refractedPath(view.warp, view.eye, x).warped;
                };
                auto pixel = [&](glm::vec3 w, bool& inside) {
                    const glm::vec4 c = vp * glm::vec4(w, 1.0f);
                    inside = c.w > 0.0f && std::abs(c.x) <= c.w && std::abs(c.y) <= c.w;
                    return half * glm::vec2(c) / c.w;
                };
                // Points a chain of planes has no path to are clipped where drawn, and so are the
                // parts of segments and triangles towards them: not measured.
                auto hasPath = [&](glm::vec3 x) {
                    return refractedPath(view.warp, view.eye, x).exact;
                };
                auto measure = [&](glm::vec3 x, glm::vec3 drawn) {
                    if (glm::dot(view.clipPlane, glm::vec4(x, 1.0f)) < 0.0f || !hasPath(x))
                        return;
                    bool a = false, b = false;
                    const float error = glm::distance(pixel(warped(x), a), pixel(drawn, b));
                    if (!a || !b)
                        return;
                    if (error > worst && std::getenv("VITRUM_TESS_DEBUG"))
                        std::printf("    view %d: x (%.3f %.3f %.3f) %.3f px\n",
                                    static_cast<int>(&view - tree.views.data()), x.x, x.y, x.z,
                                    error);
                    worst = std::max(worst, static_cast<double>(error));
                    sum += error;
                    ++samples;
                    overAPixel += error >= 1.0f;
                };
                for (const Instance& instance : scene.instances)
                    for (const Primitive& primitive : scene.meshes[instance.mesh].primitives) {
                        if (scene.materials[primitive.material].kind == MaterialKind::Glass)
                            continue; // portals: as flat polygons they warp the same way
                        for (size_t t = 0; t + 2 < primitive.indices.size(); t += 3) {
                            glm::vec3 p[3];
                            for (int k = 0; k < 3; ++k)
                                p[k] = glm::vec3(
                                    instance.world *
                                    glm::vec4(primitive.vertices[primitive.indices[t + k]].position,
                                              1));
                            float inner = 1.0f;
                            for (int e = 0; e < 3; ++e) {
                                const glm::vec3 a = p[e], b = p[(e + 1) % 3];
                                const int n = static_cast<int>(vertexTessellationLevel(
                                    view.warp, view.eye, vp, finalImageSize(view), a, b));
                                inner = std::max(inner, static_cast<float>(n));
                                for (int k = 0; k < n; ++k) {
                                    const glm::vec3 s0 = a + (b - a) * (float(k) / n);
                                    const glm::vec3 s1 = a + (b - a) * (float(k + 1) / n);
                                    const glm::vec3 w0 = warped(s0), w1 = warped(s1);
                                    if (!hasPath(s0) || !hasPath(s1))
                                        continue;
                                    for (float f : {0.25f, 0.5f, 0.75f})
                                        measure(s0 + (s1 - s0) * f, w0 + (w1 - w0) * f);
                                }
                            }
                            const int n = static_cast<int>(inner);
                            auto at = [&](int i, int j) {
                                return p[0] + (p[1] - p[0]) * (float(i) / n) +
                                       (p[2] - p[0]) * (float(j) / n);
                            };
                            for (int i = 0; i < n; ++i)
                                for (int j = 0; i + j < n; ++j) {
                                    const glm::vec3 c0 = at(i, j), c1 = at(i + 1, j),
                                                    c2 = at(i, j + 1);
                                    if (!hasPath(c0) || !hasPath(c1) || !hasPath(c2))
                                        continue;
                                    measure((c0 + c1 + c2) / 3.0f,
                                            (warped(c0) + warped(c1) + warped(c2)) / 3.0f);
                                }
                        }
                    }
            }
            ASSERT_GT(views, 0u);
            ASSERT_GT(samples, 1000u);
            std::printf("  %s: %zu warped views, %zu samples: error mean %.4f px, max %.4f px, "
                        "%zu samples at 1 px or more\n",
                        name, views, samples, sum / samples, worst, overAPixel);
            if (std::string(name) != "above" || warpReflections) {
                // Through the surface from below, the paved floor 10 cm above the water lies at
                // the Snell window's edge, where the warp's derivative diverges: a thin band there
                // stays above a pixel even at the maximum level. So do the few triangles of a
                // chain (a side face seen through the surface, from `grazing`; an exact
                // reflection's) next to where its paths end, at the edge of what it shows.
                // Elsewhere below a pixel.
                EXPECT_LT(static_cast<double>(overAPixel), 0.002 * samples) << name;
            } else {
                EXPECT_LT(worst, 1.0) << name;
            }
        }
}

} // namespace
} // namespace vitrum
