#include "plan/draw_list.h"

#include "math/portal_math.h"
#include "plan/portal_grid.h"
#include "plan/view_tree.h"
#include "support/test_scenes.h"
#include "vitrum/scene_io.h"
#include "vitrum/shapes.h"

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include <string>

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

// Every point of the scenes' own geometry that a view warped through parallel planes shows in
// its image (the exact path's point of arrival, projected) lies inside every culling plane;
// and the planes cut away most of what it does not show. The pool from three sides, the
// default room (into the cube and out through its far face), a slab at 30 and 60 degrees and a
// cube from above.
TEST(WarpCullingPlanes, KeepEveryPointAParallelWarpShowsAndCutMostOfTheRest) {
    struct Case {
        std::string scene, camera;
        glm::vec3 eye{0.0f}, target{0.0f};
    };
    const std::string dir = std::string(VITRUM_SOURCE_DIR) + "/scenes/";
    const std::vector<Case> cases = {
        {dir + "water_pool.glb", "above"},
        {dir + "water_pool.glb", "grazing"},
        {dir + "water_pool.glb", "under_water"},
        {"", "overview"},
        {dir + "glass_slab.glb", "deg30"},
        {dir + "glass_slab.glb", "deg60"},
        {dir + "glass_cube.glb", "", {0, 2.651f, 1.5f}, {0, 1.151f, 0}}};
    std::size_t views = 0, seen = 0, unseen = 0, unseenCut = 0;
    for (const Case& c : cases) {
        SCOPED_TRACE(c.scene + " " + c.camera);
        Result<Scene> loaded =
            c.scene.empty() ? Result<Scene>(makeDefaultScene()) : loadScene(c.scene);
        ASSERT_TRUE(loaded) << loaded.error().message;
        const Scene& scene = *loaded;
        RenderSettings s = test::sized(640, 360);
        s.refraction = RefractionMode::Vertex;
        s.vertexMinWorth = 0.0f; // every refraction view warped
        const Camera camera =
            c.camera.empty() ? lookingAt(c.eye, c.target, 50.0f) : *scene.findCamera(c.camera);
        const ViewTree tree = planViews(scene, camera, s);
        for (const View& view : tree.views) {
            if (view.warp.count == 0 || !view.warp.parallel)
                continue;
            ++views;
            const glm::mat4 vp = view.projection * view.view;
            const std::vector<glm::vec4> planes = warpCullingPlanes(view, frustumPlanes(vp));
            for (const Instance& instance : scene.instances)
                for (const Primitive& primitive : scene.meshes[instance.mesh].primitives) {
                    if (scene.materials[primitive.material].kind == MaterialKind::Glass)
                        continue;
                    for (std::size_t t = 0; t + 2 < primitive.indices.size(); t += 3) {
                        glm::vec3 p[3];
                        for (std::size_t k = 0; k < 3; ++k)
                            p[k] = glm::vec3(
                                instance.world *
                                glm::vec4(primitive.vertices[primitive.indices[t + k]].position,
                                          1.0f));
                        constexpr int kSteps = 12;
                        for (int i = 0; i <= kSteps; ++i)
                            for (int j = 0; i + j <= kSteps; ++j) {
                                const glm::vec3 x = p[0] + (p[1] - p[0]) * (float(i) / kSteps) +
                                                    (p[2] - p[0]) * (float(j) / kSteps);
                                if (glm::dot(view.clipPlane, glm::vec4(x, 1.0f)) < 0.0f)
                                    continue; // clipped where drawn
                                const glm::vec4 clip =
                                    vp *
                                    glm::vec4(refractedPath(view.warp, view.eye, x).warped, 1.0f);
                                const bool shown = clip.w > 0.0f && std::abs(clip.x) <= clip.w &&
                                                   std::abs(clip.y) <= clip.w;
                                bool kept = true;
                                for (const glm::vec4& plane : planes)
                                    kept = kept && glm::dot(plane, glm::vec4(x, 1.0f)) >= 0.0f;
                                if (shown) {
                                    ++seen;
                                    EXPECT_TRUE(kept)
                                        << "view " << &view - tree.views.data() << " cuts (" << x.x
                                        << ", " << x.y << ", " << x.z << "), which it shows";
                                } else {
                                    ++unseen;
                                    unseenCut += !kept;
                                }
                            }
                    }
                }
        }
    }
    EXPECT_GE(views, 10u);
    EXPECT_GT(seen, 1000u);
    EXPECT_GT(static_cast<double>(unseenCut), 0.5 * static_cast<double>(unseen))
        << unseenCut << " of " << unseen << " points out of view cut";
}

// A quad of two triangles (their shared diagonal crossing the plane x = 0.25) and a mirror
// triangle, placed by a turn about Y: the quad's kept part, in world space, with its corners
// where the plane cuts them, both triangles cut at the same point of their edge, and the
// attributes interpolated; the mirror left out; a triangle wholly on one side kept or dropped.
TEST(ClipGeometry, CutsTrianglesToThePlanesInWorldSpaceAndMeetsAlongSharedEdges) {
    Scene scene;
    Primitive quad;
    for (const glm::vec2 c :
         {glm::vec2(-1, -1), glm::vec2(1, -1), glm::vec2(1, 1), glm::vec2(-1, 1)})
        quad.vertices.push_back(
            {glm::vec3(c, 0.0f), {0, 0, 1}, 0.5f * (c + 1.0f), glm::vec4(1.0f)});
    quad.indices = {0, 1, 2, 0, 2, 3};
    // A turn of -90 degrees about Y takes +Z to -X and +X to +Z: the quad stands in x = 0.
    const glm::mat4 turn = glm::rotate(glm::mat4(1.0f), glm::radians(-90.0f), glm::vec3(0, 1, 0));
    const int opaque = place(scene, "quad", quad, test::unlitMaterial(glm::vec3(0.5f)), turn);
    Primitive pane = quad;
    pane.indices = {0, 1, 2};
    const int mirror = place(scene, "pane", pane, test::mirrorMaterial(), turn);
    ASSERT_TRUE(finalizeScene(scene));
    const std::vector<std::size_t> list = {static_cast<std::size_t>(opaque),
                                           static_cast<std::size_t>(mirror)};
    // Keep z >= 0.25 in world space (x >= 0.25 on the quad).
    const ClippedGeometry cut = clipGeometry(scene, list, {{0.0f, 0.0f, 1.0f, -0.25f}});
    ASSERT_EQ(cut.draws.size(), 1u);
    EXPECT_EQ(cut.draws[0].instance, static_cast<std::size_t>(opaque));
    ASSERT_EQ(cut.draws[0].count, cut.vertices.size());
    ASSERT_EQ(cut.vertices.size() % 3, 0u);
    float area = 0.0f;
    std::vector<glm::vec3> onDiagonal;
    for (std::size_t k = 0; k < cut.vertices.size(); k += 3) {
        const glm::vec3 a = cut.vertices[k].position, b = cut.vertices[k + 1].position,
                        c = cut.vertices[k + 2].position;
        area += 0.5f * glm::length(glm::cross(b - a, c - a));
    }
    for (const Vertex& v : cut.vertices) {
        EXPECT_NEAR(v.position.x, 0.0f, 1e-6f);
        EXPECT_GE(v.position.z, 0.25f - 1e-6f);
        EXPECT_NEAR(v.normal.x, -1.0f, 1e-6f); // +Z turned to -X
        // The quad's own x is the world's z; its uv follows it.
        EXPECT_NEAR(v.uv.x, 0.5f * (v.position.z + 1.0f), 1e-6f);
        EXPECT_NEAR(v.uv.y, 0.5f * (v.position.y + 1.0f), 1e-6f);
        if (std::abs(v.position.z - 0.25f) < 1e-6f && std::abs(v.position.y - 0.25f) < 1e-6f)
            onDiagonal.push_back(v.position);
    }
    EXPECT_NEAR(area, 0.75f * 2.0f, 1e-5f);
    // Both triangles are cut where the plane crosses their shared diagonal, at the same point.
    ASSERT_EQ(onDiagonal.size() >= 2, true);
    for (const glm::vec3& v : onDiagonal)
        EXPECT_EQ(v, onDiagonal.front());
    // Wholly inside: as it was, in world space; wholly outside: nothing.
    const ClippedGeometry all = clipGeometry(scene, list, {{0.0f, 0.0f, 1.0f, 2.0f}});
    ASSERT_EQ(all.vertices.size(), 6u);
    EXPECT_NEAR(glm::distance(all.vertices[1].position, glm::vec3(turn * glm::vec4(1, -1, 0, 1))),
                0.0f, 1e-6f);
    EXPECT_TRUE(clipGeometry(scene, list, {{0.0f, 0.0f, 1.0f, -2.0f}}).draws.empty());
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

// The chain views of the glass cube seen across its corner, with exact reflections from vertex
// mode's worth on: each an exact reflection or what lies beyond one, through 2 to 4 planes.
std::vector<View> cornerChainViews(const Scene& scene) {
    RenderSettings s;
    s.width = 480;
    s.height = 270;
    s.exactReflectionMinWorth = kDefaultVertexMinWorth; // the cube's are worth 1 to 3 %
    const ViewTree tree = planViews(scene, *scene.findCamera("corner"), s);
    std::vector<View> chains;
    for (const View& v : tree.views)
        if (v.warp.count > 1 && !v.warp.parallel)
            chains.push_back(v);
    return chains;
}

// The ray from `view`'s eye through `ndc` of its image, traced through its chain: where it
// leaves the last plane and its direction; false where it has no path.
bool tracedRay(const View& view, glm::vec2 ndc, glm::dvec3& exit, glm::dvec3& direction) {
    const glm::vec4 near = glm::inverse(view.projection * view.view) * glm::vec4(ndc, -1, 1);
    const glm::dvec3 eye(view.eye), n(view.warp.planeNormal(0));
    const glm::dvec3 d = glm::dvec3(glm::vec3(near) / near.w) - eye;
    const double towards = -glm::dot(n, d);
    if (towards <= 0.0)
        return false;
    double length = 0.0;
    return traceChain(view.warp, eye,
                      eye + d * ((glm::dot(n, eye) + view.warp.offsets[0]) / towards), exit,
                      direction, length);
}

TEST(DrawList, AChainViewsCullingPlanesKeepEveryRayItsImageShowsAndCutTheRest) {
    Result<Scene> scene = loadScene(std::string(VITRUM_SOURCE_DIR) + "/scenes/glass_cube.glb");
    ASSERT_TRUE(scene) << scene.error().message;
    const std::vector<View> chains = cornerChainViews(*scene);
    ASSERT_GE(chains.size(), 4u);
    int culling = 0;
    for (const View& view : chains) {
        const std::vector<glm::vec4> planes = chainCullingPlanes(view);
        if (planes.empty())
            continue; // too few of its image's boundary rays have a path
        ++culling;
        // Every traced ray through a 17 x 17 grid of the image, up to 10 m beyond the chain.
        int inside = 0, outside = 0, rays = 0;
        glm::dvec3 firstExit(0.0);
        for (int j = 0; j <= 16; ++j)
            for (int i = 0; i <= 16; ++i) {
                glm::dvec3 exit, direction;
                if (!tracedRay(view, glm::vec2(i, j) / 8.0f - 1.0f, exit, direction))
                    continue;
                if (rays++ == 0)
                    firstExit = exit;
                for (const double t : {0.0, 0.5, 2.0, 10.0}) {
                    const glm::vec3 x(exit + t * glm::normalize(direction));
                    bool kept = true;
                    for (const glm::vec4& p : planes)
                        kept = kept && glm::dot(glm::vec3(p), x) + p.w >= 0.0f;
                    ++(kept ? inside : outside);
                }
            }
        EXPECT_GT(rays, 0);
        EXPECT_EQ(outside, 0) << "chain view through " << view.warp.count << " planes";
        // Of the points 20 m from where the rays leave, in 26 directions, those outside the
        // bundle are cut: at least a third for the widest of these views.
        int cut = 0;
        for (int dx = -1; dx <= 1; ++dx)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dz = -1; dz <= 1; ++dz) {
                    if (dx == 0 && dy == 0 && dz == 0)
                        continue;
                    const glm::vec3 x =
                        glm::vec3(firstExit) + 20.0f * glm::normalize(glm::vec3(dx, dy, dz));
                    bool kept = true;
                    for (const glm::vec4& p : planes)
                        kept = kept && glm::dot(glm::vec3(p), x) + p.w >= 0.0f;
                    cut += kept ? 0 : 1;
                }
        EXPECT_GE(cut, 9);
    }
    EXPECT_GE(culling, 4);
}

// The area of triangle (a, b, c), and whether p (in its plane) lies inside it, to a hair.
float area(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c) {
    return 0.5f * glm::length(glm::cross(b - a, c - a));
}
bool inside(const glm::vec3& p, const glm::vec3& a, const glm::vec3& b, const glm::vec3& c) {
    const float whole = area(a, b, c);
    return whole > 0.0f &&
           area(p, b, c) + area(a, p, c) + area(a, b, p) <= whole * (1.0f + 1e-4f) + 1e-9f;
}

TEST(RefineChainGeometry, CutsTheCubesChainViewsIntoPiecesNearTheImageThatCoverWhatItShows) {
    // The cube across its corner, its chain views at 1280 x 720 (their images hundreds of
    // pixels wide), each triangle of what they draw refined on its own.
    Result<Scene> scene = loadScene(std::string(VITRUM_SOURCE_DIR) + "/scenes/glass_cube.glb");
    ASSERT_TRUE(scene) << scene.error().message;
    RenderSettings s;
    s.width = 1280;
    s.height = 720;
    s.exactReflectionMinWorth = kDefaultVertexMinWorth;
    const ViewTree tree = planViews(*scene, *scene->findCamera("corner"), s);
    const std::vector<Bounds> bounds = instanceBounds(*scene);
    int views = 0, split = 0, covered = 0;
    for (const View& view : tree.views) {
        if (view.warp.count < 2 || view.warp.parallel)
            continue;
        ++views;
        std::vector<glm::vec4> planes = cullingPlanes(view);
        const std::vector<std::size_t> list = drawList(*scene, bounds, view, planes, 1e-4f);
        planes.push_back(view.clipPlane);
        const ClippedGeometry geometry = clipGeometry(*scene, list, planes);
        const glm::mat4 viewProjection = view.projection * view.view;
        const glm::vec2 half = 0.5f * finalImageSize(view);
        // The image grown by kRegionMarginTexels a side, in NDC.
        const glm::vec2 grown =
            1.0f + 2.0f * kRegionMarginTexels /
                       glm::vec2(std::max(view.width, 1), std::max(view.height, 1));
        const auto ndc = [&](const glm::vec3& x) {
            const glm::vec4 c =
                viewProjection * glm::vec4(refractedPath(view.warp, view.eye, x).warped, 1.0f);
            return c.w > 1e-6f ? glm::vec2(c) / c.w : glm::vec2(1e9f);
        };
        for (std::size_t t = 0; t + 2 < geometry.vertices.size(); t += 3) {
            const glm::vec3 a = geometry.vertices[t].position,
                            b = geometry.vertices[t + 1].position,
                            c = geometry.vertices[t + 2].position;
            const std::vector<Vertex> pieces = refineChainTriangles(
                view, {geometry.vertices[t], geometry.vertices[t + 1], geometry.vertices[t + 2]});
            split += pieces.size() > 3 ? 1 : 0;
            // Each piece that still has a long warped edge with an end off the image was halved
            // kMaxRefineDepth times (it is at most 1/16 of its triangle).
            for (std::size_t k = 0; k + 2 < pieces.size(); k += 3)
                for (int e = 0; e < 3; ++e) {
                    const glm::vec2 p = ndc(pieces[k + e].position);
                    const glm::vec2 q = ndc(pieces[k + (e + 1) % 3].position);
                    const bool off = glm::any(glm::greaterThan(glm::abs(p), grown)) ||
                                     glm::any(glm::greaterThan(glm::abs(q), grown));
                    if (off && glm::length(half * (p - q)) > kRefineEdgePixels) {
                        EXPECT_LE(area(pieces[k].position, pieces[k + 1].position,
                                       pieces[k + 2].position),
                                  area(a, b, c) / 16.0f * 1.001f);
                    }
                }
            // Every point of the triangle that the warp puts inside the image is in a piece.
            for (int i = 0; i <= 12; ++i)
                for (int j = 0; i + j <= 12; ++j) {
                    const glm::vec3 x = a + (b - a) * (i / 12.0f) + (c - a) * (j / 12.0f);
                    if (glm::any(glm::greaterThan(glm::abs(ndc(x)), glm::vec2(1.0f))))
                        continue;
                    ++covered;
                    bool found = false;
                    for (std::size_t k = 0; k + 2 < pieces.size() && !found; k += 3)
                        found = inside(x, pieces[k].position, pieces[k + 1].position,
                                       pieces[k + 2].position);
                    EXPECT_TRUE(found) << "a point the image shows is in no piece";
                }
        }
    }
    EXPECT_GE(views, 4);
    EXPECT_GT(split, 10);
    EXPECT_GT(covered, 100);
}

// Paths through the glass cube across its corner: in through a side face, totally reflected
// by the next, out through the back face. Unfolded across the reflection the back face is
// parallel to the first (unfoldedChain), so every floor point the views show has its path, drawn
// where its ray through the image is. With the back face tilted by 0.01 rad the chain does
// not unfold and Gauss-Newton solves it: there the solver's second start
// (WarpInterfaces::start, the ray through the middle of the view's image) finds the paths that
// the first start (the unfolded first-interface guess) alone found for fewer than half.
TEST(ChainPath, TheCubeAcrossItsCornerHasAPathToEveryFloorPointItsChainViewsShow) {
    Result<Scene> scene = loadScene(std::string(VITRUM_SOURCE_DIR) + "/scenes/glass_cube.glb");
    ASSERT_TRUE(scene) << scene.error().message;
    // [0] the views' own chains, [1] the same with the last plane tilted.
    int floorPoints[2] = {}, solved[2] = {}, solvedWithoutStart = 0, chains = 0;
    for (const View& view : cornerChainViews(*scene)) {
        if (view.warp.count != 3 || !view.warp.hasStart)
            continue;
        ++chains;
        EXPECT_TRUE(unfoldedChain(view.warp));
        View tilted = view;
        const glm::vec3 n = view.warp.normals[2], onPlane = -view.warp.offsets[2] * n;
        const glm::vec3 across = glm::normalize(
            glm::cross(n, std::abs(n.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0)));
        tilted.warp.normals[2] = glm::normalize(n + 0.01f * across);
        tilted.warp.offsets[2] = -glm::dot(tilted.warp.normals[2], onPlane);
        ASSERT_FALSE(unfoldedChain(tilted.warp));
        WarpInterfaces withoutStart = tilted.warp;
        withoutStart.hasStart = false;
        for (int t = 0; t < 2; ++t) {
            const View& v = t == 0 ? view : tilted;
            for (int j = 0; j <= 8; ++j)
                for (int i = 0; i <= 8; ++i) {
                    glm::dvec3 exit, direction;
                    if (!tracedRay(v, glm::vec2(i, j) / 4.0f - 1.0f, exit, direction) ||
                        direction.y >= 0.0)
                        continue;
                    const glm::vec3 onFloor(exit - direction * (exit.y / direction.y));
                    ++floorPoints[t];
                    const RefractedPath path = refractedPath(v.warp, v.eye, onFloor);
                    if (path.exact) {
                        ++solved[t];
                        // Drawn where its ray through the image is.
                        const glm::vec4 clip = v.projection * v.view * glm::vec4(path.warped, 1);
                        EXPECT_NEAR(clip.x / clip.w, i / 4.0f - 1.0f, 1e-3f);
                        EXPECT_NEAR(clip.y / clip.w, j / 4.0f - 1.0f, 1e-3f);
                    }
                    if (t == 1)
                        solvedWithoutStart +=
                            refractedPath(withoutStart, v.eye, onFloor).exact ? 1 : 0;
                }
        }
    }
    EXPECT_GE(chains, 4);
    ASSERT_GT(floorPoints[0], 50);
    ASSERT_GT(floorPoints[1], 50);
    EXPECT_EQ(solved[0], floorPoints[0]);
    EXPECT_EQ(solved[1], floorPoints[1]);
    EXPECT_LT(solvedWithoutStart, floorPoints[1] / 2);
}

} // namespace
} // namespace vitrum
