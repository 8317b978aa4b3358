#include "plan/draw_list.h"

#include "plan/portal_grid.h"
#include "support/test_scenes.h"
#include "vitrum/shapes.h"

#include <gtest/gtest.h>

namespace vitrum {
namespace {

using test::lookingAt;
using test::place;
using test::translation;

RenderSettings small() { return test::sized(320, 240); }

// Boxes along -Z in front of a camera at the origin, one behind it, and a room around it.
struct Row {
    Scene scene;
    int near = -1, far = -1, behind = -1, room = -1;
};
Row row() {
    Row r;
    const Material grey = test::unlitMaterial(glm::vec3(0.5f));
    r.far = place(r.scene, "far", makeBox(glm::vec3(0.5f), 0), grey, translation({0, 0, -6}));
    r.room = place(r.scene, "room", makeBox(glm::vec3(20.0f), 0, true), grey, glm::mat4(1.0f));
    r.near = place(r.scene, "near", makeBox(glm::vec3(0.5f), 0), grey, translation({0, 0, -2}));
    r.behind = place(r.scene, "behind", makeBox(glm::vec3(0.5f), 0), grey, translation({0, 0, 4}));
    EXPECT_TRUE(finalizeScene(r.scene));
    return r;
}

View rootView(const Scene& scene) {
    return planViews(scene, lookingAt(glm::vec3(0.0f), {0, 0, -1}, 60.0f), small()).views[0];
}

TEST(DrawList, KeepsWhatTheFrustumSeesNearestFirstAndTheRoomAroundTheEyeLast) {
    const Row r = row();
    const std::vector<std::size_t> list =
        drawList(r.scene, instanceBounds(r.scene), rootView(r.scene), 0.0f);
    const std::vector<std::size_t> expected = {static_cast<std::size_t>(r.near),
                                               static_cast<std::size_t>(r.far),
                                               static_cast<std::size_t>(r.room)};
    EXPECT_EQ(list, expected);
}

TEST(DrawList, DropsWhatLiesBehindTheClipPlane) {
    const Row r = row();
    View view = rootView(r.scene);
    view.clipPlane = glm::vec4(0.0f, 0.0f, -1.0f, -4.0f); // keeps z <= -4: a portal at z = -4
    const std::vector<std::size_t> list = drawList(r.scene, instanceBounds(r.scene), view, 0.0f);
    const std::vector<std::size_t> expected = {static_cast<std::size_t>(r.far),
                                               static_cast<std::size_t>(r.room)};
    EXPECT_EQ(list, expected);
}

TEST(DrawList, InsideAGlassVolumeKeepsOnlyWhatOverlapsIt) {
    Row r = row();
    const int glass = place(r.scene, "glass", makeBox(glm::vec3(1.0f), 0), test::glassVolume(),
                            translation({0, 0, -6}));
    ASSERT_TRUE(finalizeScene(r.scene));
    View view = rootView(r.scene);
    view.volume = glass;
    const std::vector<Bounds> bounds = instanceBounds(r.scene);
    // The far box lies inside the glass (whose near face is nearer); the near one is 3 m away
    // from it; the room holds it.
    const std::vector<std::size_t> list = drawList(r.scene, bounds, view, 0.0f);
    const std::vector<std::size_t> expected = {static_cast<std::size_t>(glass),
                                               static_cast<std::size_t>(r.far),
                                               static_cast<std::size_t>(r.room)};
    EXPECT_EQ(list, expected);
}

TEST(DrawList, InstanceBoundsAreInWorldSpace) {
    const Row r = row();
    const std::vector<Bounds> bounds = instanceBounds(r.scene);
    ASSERT_EQ(bounds.size(), r.scene.instances.size());
    EXPECT_NEAR(bounds[r.far].min.z, -6.25f, 1e-6f);
    EXPECT_NEAR(bounds[r.far].max.z, -5.75f, 1e-6f);
    EXPECT_NEAR(bounds[r.room].max.x, 10.0f, 1e-6f);
}

// The grid data of facing mirrors two views deep: every draw's data aligned and in the order
// of the views, each with its reflection view's rectangle and the image coordinates of its
// corners; the refraction layer (a mirror has none) a unit rectangle.
TEST(PortalGrid, HoldsEachDrawsRectanglesAndCornerCoordinatesAligned) {
    const Scene scene = test::facingMirrors();
    RenderSettings settings = small();
    settings.maxDepth = 2;
    const ViewTree tree =
        planViews(scene, lookingAt({0.0f, 0.0f, 0.5f}, {0.0f, 0.0f, -1.5f}, 50.0f), settings);
    ASSERT_EQ(tree.views.size(), 3u);
    const int n = 2;
    const PortalGrids grids = portalGrids(tree, n, 256);
    EXPECT_EQ(grids.bytesPerDraw, 6 * sizeof(glm::vec4) + 2 * 9 * sizeof(glm::vec2));
    std::size_t next = 0;
    for (std::size_t v = 0; v < tree.views.size(); ++v) {
        ASSERT_EQ(grids.offsets[v].size(), tree.views[v].portals.size());
        for (const std::size_t offset : grids.offsets[v]) {
            EXPECT_EQ(offset, next);
            next += 256; // bytesPerDraw (240) rounded up to the alignment
        }
    }
    EXPECT_EQ(grids.bytes.size(), next - 256 + grids.bytesPerDraw);

    std::size_t d = 0;
    while (tree.views[0].portals[d].reflection < 0)
        ++d;
    const View& child = tree.views[static_cast<size_t>(tree.views[0].portals[d].reflection)];
    const auto* frames =
        reinterpret_cast<const glm::vec4*>(grids.bytes.data() + grids.offsets[0][d]);
    EXPECT_EQ(frames[0], glm::vec4(child.gridOrigin, 1.0f));
    EXPECT_EQ(frames[1], glm::vec4(child.gridU, 0.0f));
    EXPECT_EQ(frames[2], glm::vec4(child.gridV, 0.0f));
    EXPECT_EQ(frames[3], glm::vec4(0.0f, 0.0f, 0.0f, 1.0f)); // no refraction view
    EXPECT_EQ(frames[4], glm::vec4(1.0f, 0.0f, 0.0f, 0.0f));
    const auto* coords = reinterpret_cast<const glm::vec2*>(frames + 6);
    // Corner (i, j) = (2, 1): origin + u + v/2, projected by the child's camera.
    const glm::vec4 clip = child.projection * child.view *
                           glm::vec4(child.gridOrigin + child.gridU + 0.5f * child.gridV, 1.0f);
    const glm::vec2 expected = 0.5f * glm::vec2(clip) / clip.w + 0.5f;
    EXPECT_NEAR(coords[1 * (n + 1) + 2].x, expected.x, 1e-6f);
    EXPECT_NEAR(coords[1 * (n + 1) + 2].y, expected.y, 1e-6f);
}

} // namespace
} // namespace vitrum
