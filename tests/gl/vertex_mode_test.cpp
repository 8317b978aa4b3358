// Vertex mode (RefractionMode::Vertex): markers behind flat interfaces land on the pixel where
// exact refraction (the CPU's refractedPath, itself checked against a brute-force solve and the
// slab formula in the unit tests) puts them.
#include "gl/gl_environment.h"
#include "math/portal_math.h"
#include "plan/view_tree.h"
#include "support/test_scenes.h"
#include "vitrum/renderer.h"

#include <cstdio>

namespace vitrum {
namespace {

using test::lookingAt;
using test::place;
using test::translation;

constexpr int kSize = 256;

Image8 render(const Scene& scene, const Camera& camera, RefractionMode mode,
              float exactReflectionMinWorth = kDefaultExactReflectionMinWorth) {
    RenderSettings s;
    s.exactReflectionMinWorth = exactReflectionMinWorth;
    s.width = s.height = kSize;
    s.portalResolution = 512;
    s.refraction = mode;
    s.fresnel = FresnelMode::None;
    Result<std::unique_ptr<Renderer>> renderer = Renderer::create(scene);
    EXPECT_TRUE(renderer) << renderer.error().message;
    Result<FrameStats> drawn = (*renderer)->renderFrame(camera, s);
    EXPECT_TRUE(drawn) << drawn.error().message;
    EXPECT_NO_GL_ERROR();
    return toSrgb8((*renderer)->readFrame());
}

// The centroid of the red pixels (within `radius` pixels of `near` where given), in pixels
// (row 0 at the top); (-1, -1) when there are none.
glm::vec2 redCentroid(const Image8& image, glm::vec2 near = glm::vec2(0.0f), float radius = 1e9f) {
    glm::vec2 sum(0.0f);
    int count = 0;
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x)
            if (glm::distance(glm::vec2(x + 0.5f, y + 0.5f), near) <= radius &&
                image.pixel(x, y)[0] > 128 && image.pixel(x, y)[1] < 64 &&
                image.pixel(x, y)[2] < 64) {
                sum += glm::vec2(x + 0.5f, y + 0.5f);
                ++count;
            }
    return count > 4 ? sum / static_cast<float>(count) : glm::vec2(-1.0f);
}

glm::vec2 pixelOf(const Scene& scene, const Camera& camera, glm::vec3 p) {
    const glm::vec4 clip =
        cameraProjection(scene, camera, kSize, kSize) * cameraView(camera) * glm::vec4(p, 1.0f);
    return {(0.5f * clip.x / clip.w + 0.5f) * kSize, (0.5f - 0.5f * clip.y / clip.w) * kSize};
}

// A 10 cm red square at `centre` facing +Y (or -Y), unlit.
void marker(Scene& scene, glm::vec3 centre, bool facingUp = true) {
    place(scene, "marker", makeQuad(0.1f, 0.1f, 0), test::unlitMaterial({1, 0, 0}),
          glm::rotate(translation(centre), glm::radians(facingUp ? -90.0f : 90.0f),
                      glm::vec3(1, 0, 0)));
}

Scene pool() {
    Scene scene;
    scene.source = "pool";
    place(scene, "water", makeBox({6.0f, 2.0f, 6.0f}, 0), test::glassVolume(1.333f),
          translation({0.0f, -1.0f, 0.0f}));
    return scene;
}

WarpInterfaces poolSurface(float eyeSide) {
    WarpInterfaces w;
    w.count = 1;
    w.normal = {0.0f, eyeSide, 0.0f};
    w.indices[0] = eyeSide > 0.0f ? 1.0f : 1.333f;
    w.indices[1] = eyeSide > 0.0f ? 1.333f : 1.0f;
    return w;
}

void expectAt(const Image8& image, glm::vec2 expected, float tolerance, const char* what) {
    const glm::vec2 seen = redCentroid(image);
    ASSERT_GE(seen.x, 0.0f) << what << ": no marker";
    std::printf("  %s: marker at (%.2f, %.2f), exact (%.2f, %.2f): %.2f px off\n", what, seen.x,
                seen.y, expected.x, expected.y, glm::distance(seen, expected));
    EXPECT_NEAR(seen.x, expected.x, tolerance) << what;
    EXPECT_NEAR(seen.y, expected.y, tolerance) << what;
}

TEST(VertexMode, MarkerUnderAPoolSurfaceLandsWhereExactSnellPutsIt) {
    Scene scene = pool();
    // Off the view's axis, where `axis` is off too.
    const glm::vec3 centre(-0.5f, -1.3f, 0.2f);
    marker(scene, centre);
    (void)finalizeScene(scene);
    const glm::vec3 eye(0.0f, 1.2f, 1.5f);
    const Camera camera = lookingAt(eye, {0.2f, -0.6f, -0.5f}, 60.0f);
    const glm::vec2 exact =
        pixelOf(scene, camera, refractedPath(poolSurface(1.0f), eye, centre).warped);
    expectAt(render(scene, camera, RefractionMode::Vertex), exact, 0.75f, "vertex");
    // The test tells the modes apart: `axis` and straight lines put it elsewhere.
    const float axisError =
        glm::distance(redCentroid(render(scene, camera, RefractionMode::Axis)), exact);
    std::printf("  axis: %.2f px off\n", axisError);
    EXPECT_GT(axisError, 2.0f);
    EXPECT_GT(glm::distance(pixelOf(scene, camera, centre), exact), 10.0f);
}

TEST(VertexMode, MarkerAboveTheSurfaceSeenFromUnderWaterLandsWhereExactSnellPutsIt) {
    Scene scene = pool();
    const glm::vec3 centre(0.3f, 0.6f, -0.9f);
    marker(scene, centre, false);
    (void)finalizeScene(scene);
    const glm::vec3 eye(0.0f, -1.0f, 1.0f);
    const Camera camera = lookingAt(eye, {0.2f, 0.5f, -0.5f}, 60.0f);
    const glm::vec2 exact =
        pixelOf(scene, camera, refractedPath(poolSurface(-1.0f), eye, centre).warped);
    expectAt(render(scene, camera, RefractionMode::Vertex), exact, 0.75f, "vertex");
    EXPECT_GT(glm::distance(pixelOf(scene, camera, centre), exact), 10.0f);
}

TEST(VertexMode, MarkerBelowAGlassSlabIsShiftedAsTheSlabFormulaSays) {
    // A 30 cm slab of n = 1.5 between y = 0 and y = -0.3, the marker 30 cm below it: seen
    // through the entry face, then the parallel exit face (two interfaces, exact).
    Scene scene;
    scene.source = "slab";
    place(scene, "slab", makeBox({4.0f, 0.3f, 4.0f}, 0), test::glassVolume(1.5f),
          translation({0.0f, -0.15f, 0.0f}));
    const glm::vec3 centre(0.3f, -0.6f, -0.4f);
    marker(scene, centre);
    (void)finalizeScene(scene);
    const glm::vec3 eye(0.0f, 1.0f, 1.2f);
    const Camera camera = lookingAt(eye, {0.2f, -0.5f, -0.4f}, 60.0f);
    WarpInterfaces slab = poolSurface(1.0f);
    slab.count = 2;
    slab.offsets[1] = 0.3f;
    slab.indices[1] = 1.5f;
    slab.indices[2] = 1.0f;
    const RefractedPath path = refractedPath(slab, eye, centre);
    const glm::vec2 exact = pixelOf(scene, camera, path.warped);
    const Image8 image = render(scene, camera, RefractionMode::Vertex);
    expectAt(image, exact, 0.75f, "vertex");
    // The shift from where it would be without the slab, in pixels, as measured and as the
    // slab formula predicts (the unit tests check refractedPath against t sin(θ1-θ2)/cos θ2).
    const glm::vec2 straight = pixelOf(scene, camera, centre);
    EXPECT_NEAR(glm::distance(redCentroid(image), straight), glm::distance(exact, straight), 0.75f);
    EXPECT_GT(glm::distance(exact, straight), 5.0f);
}

// Where the pixels of a small square (centre, half-size `half`, spanned by unit u and v) land
// under the CPU's warp: the area centroid, in pixels, of its warped image, from a grid of
// cells (the warp bends the square, so its centre's image is not quite its centroid).
glm::vec2 warpedCentroid(const Scene& scene, const Camera& camera, const WarpInterfaces& w,
                         glm::vec3 eye, glm::vec3 centre, glm::vec3 u, glm::vec3 v, float half) {
    constexpr int kCells = 16;
    auto at = [&](int i, int j) {
        const glm::vec3 x =
            centre + half * ((2.0f * i / kCells - 1.0f) * u + (2.0f * j / kCells - 1.0f) * v);
        const RefractedPath path = refractedPath(w, eye, x);
        EXPECT_TRUE(path.exact);
        return pixelOf(scene, camera, path.warped);
    };
    glm::vec2 sum(0.0f);
    float area = 0.0f;
    for (int i = 0; i < kCells; ++i)
        for (int j = 0; j < kCells; ++j) {
            const glm::vec2 a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
            const float cell =
                0.5f * std::abs((c.x - a.x) * (d.y - b.y) - (d.x - b.x) * (c.y - a.y));
            sum += cell * 0.25f * (a + b + c + d);
            area += cell;
        }
    return sum / area;
}

// A 2 x 1 x 2 m box of index `n` (top y = 0, bottom y = -1, sides x and z = ±1) and a red
// square marker of half-size `half` at `centre`, turned a quarter about `turn` from facing +Z.
Scene boxAndMarker(float n, glm::vec3 centre, float half, glm::vec3 turn) {
    Scene scene;
    scene.source = "box";
    place(scene, "box", makeBox({2.0f, 1.0f, 2.0f}, 0), test::glassVolume(n),
          translation({0.0f, -0.5f, 0.0f}));
    place(scene, "marker", makeQuad(2.0f * half, 2.0f * half, 0), test::unlitMaterial({1, 0, 0}),
          glm::rotate(translation(centre), glm::radians(-90.0f), turn));
    (void)finalizeScene(scene);
    return scene;
}

// That box's top and its side x = 1 (its normal towards the light arriving from inside), the
// light leaving there: a chain of two planes of their own.
WarpInterfaces boxTopAndSide(float n) {
    WarpInterfaces chain;
    chain.count = 2;
    chain.parallel = false;
    chain.normal = chain.normals[0] = {0.0f, 1.0f, 0.0f};
    chain.normals[1] = {-1.0f, 0.0f, 0.0f};
    chain.offsets[1] = 1.0f;
    chain.indices[1] = n;
    return chain;
}

// That box's top, its side x = 1 reflecting (totally, from inside), then its bottom, y = -1,
// the light leaving there: a chain that unfolds parallel (unfoldedChain).
WarpInterfaces boxTopSideAndBottom(float n) {
    WarpInterfaces chain = boxTopAndSide(n);
    chain.count = 3;
    chain.reflections = 1 << 1;
    chain.indices[2] = n;
    chain.normals[2] = {0.0f, 1.0f, 0.0f};
    chain.offsets[2] = 1.0f;
    chain.indices[3] = 1.0f;
    return chain;
}

TEST(VertexMode, MarkerBehindASideFaceSeenThroughTheTopLandsWhereTheChainSolverPutsIt) {
    // A 2 x 1 x 2 m box of water (top y = 0, side x = 1), a low eye outside it: light enters
    // the top and leaves through the perpendicular side x = 1 (a two-plane chain, Gauss-Newton);
    // the marker stands 30 cm behind that side, facing it.
    const glm::vec3 centre(1.3f, -0.95f, 0.1f);
    const float half = 0.02f;
    const Scene scene = boxAndMarker(1.333f, centre, half, {0, 1, 0});
    const glm::vec3 eye(-1.5f, 0.5f, 0.3f);
    const WarpInterfaces chain = boxTopAndSide(1.333f);
    const RefractedPath path = refractedPath(chain, eye, centre);
    ASSERT_TRUE(path.exact);
    // Looking past the marker (off the view's axis, where `axis` is off too).
    const Camera camera =
        lookingAt(eye, glm::normalize(path.warped - eye) + glm::vec3(0.0f, 0.05f, 0.15f), 40.0f);
    const glm::vec2 exact =
        warpedCentroid(scene, camera, chain, eye, centre, {0, 1, 0}, {0, 0, 1}, half);
    expectAt(render(scene, camera, RefractionMode::Vertex), exact, 0.5f, "vertex");
    // The solver's path is a real one: Snell at both planes (the unit tests), and here the
    // marker is far from where the first interface alone or `axis` put it.
    WarpInterfaces first = chain;
    first.count = 1;
    first.parallel = true;
    const glm::vec2 firstOnly = pixelOf(scene, camera, refractedPath(first, eye, centre).warped);
    std::printf("  through the top alone: %.2f px off\n", glm::distance(firstOnly, exact));
    EXPECT_GT(glm::distance(firstOnly, exact), 10.0f);
    const glm::vec2 axis = redCentroid(render(scene, camera, RefractionMode::Axis));
    std::printf("  axis: %.2f px off\n", glm::distance(axis, exact));
    EXPECT_GT(glm::distance(axis, exact), 2.0f);
}

TEST(VertexMode, MarkerBelowAGlassBoxSeenByASideFacesReflectionLandsWhereItsUnfoldedPathPutsIt) {
    // A 2 x 1 x 2 m box of glass (top y = 0, bottom y = -1), the eye above it on the -x side:
    // light entering the top is totally reflected by the side x = 1 and leaves through the
    // bottom, towards a marker 30 cm below it. Unfolded across the side face the bottom is
    // parallel to the top (unfoldedChain): the exact reflection's refraction child warps by
    // this chain, solved as that stack in the shader (with its mirror 1 cm off, the marker
    // landed 0.62 px away). The marker is seen straight through the top and the bottom too,
    // 15 degrees away: only the red pixels near the reflected image count. A black backdrop
    // 1 cm behind the marker: where the exact view shows nothing, its fallback (the `axis`
    // reflection) fills in, and with nothing around the marker its own copy of it, a pixel or
    // two away, would be counted too.
    const glm::vec3 centre(0.4f, -1.3f, 0.1f);
    const float half = 0.02f;
    Scene scene = boxAndMarker(1.5f, centre, half, {1, 0, 0});
    place(scene, "backdrop", makeQuad(1.0f, 1.0f, 0), test::unlitMaterial({0, 0, 0}),
          glm::rotate(translation(centre - glm::vec3(0.0f, 0.01f, 0.0f)), glm::radians(-90.0f),
                      glm::vec3(1.0f, 0.0f, 0.0f)));
    ASSERT_TRUE(finalizeScene(scene));
    const glm::vec3 eye(-1.5f, 1.2f, 0.3f);
    const WarpInterfaces chain = boxTopSideAndBottom(1.5f);
    ASSERT_TRUE(unfoldedChain(chain));
    const RefractedPath path = refractedPath(chain, eye, centre);
    ASSERT_TRUE(path.exact);
    const Camera camera = lookingAt(eye, path.warped + glm::vec3(0.0f, 0.05f, 0.05f), 40.0f);
    const glm::vec2 exact =
        warpedCentroid(scene, camera, chain, eye, centre, {1, 0, 0}, {0, 0, 1}, half);
    const Image8 image = render(scene, camera, RefractionMode::Vertex, 0.0f);
    const glm::vec2 seen = redCentroid(image, exact, 25.0f);
    ASSERT_GE(seen.x, 0.0f) << "no reflected marker";
    std::printf("  reflected marker at (%.2f, %.2f), exact (%.2f, %.2f): %.2f px off\n", seen.x,
                seen.y, exact.x, exact.y, glm::distance(seen, exact));
    EXPECT_LT(glm::distance(seen, exact), 0.4f);
    // The straight image is elsewhere, and the bottom's bending is seen: the marker mirrored
    // across the side face through the top alone (the Gauss-Newton's start) lands elsewhere.
    WarpInterfaces slab = poolSurface(1.0f);
    slab.count = 2;
    slab.offsets[1] = 1.0f;
    slab.indices[1] = 1.5f;
    EXPECT_GT(glm::distance(pixelOf(scene, camera, refractedPath(slab, eye, centre).warped), exact),
              50.0f);
    const glm::vec3 mirrored(2.0f - centre.x, centre.y, centre.z);
    WarpInterfaces top = poolSurface(1.0f);
    top.indices[1] = 1.5f;
    const glm::vec2 topAlone = pixelOf(scene, camera, refractedPath(top, eye, mirrored).warped);
    std::printf("  mirrored through the top alone: %.2f px off\n", glm::distance(topAlone, exact));
    EXPECT_GT(glm::distance(topAlone, exact), 5.0f);
}

TEST(VertexMode, AnUnfoldedChainsViewIsCutWhereItsPathsEnd) {
    // The glass box's top, its side x = 1 (totally reflecting) and its bottom, over a red floor
    // 30 cm below the bottom: a floor of two triangles, most of whose tessellated vertices have
    // no path through the chain. Where the chain's order breaks (the reflection would meet the
    // side below the bottom, or above the top), the unfolded stack's path goes on, and the
    // triangles are cut where the chain's order (RefractedPath::margin) crosses 0. Every texel
    // of the exact view's image whose ray (traced on the CPU) has a path to the floor must show
    // it, and every other none, but for the texels next to where that changes. Cut at whole
    // tessellated triangles instead (the coverage view's vertices without a path clipped
    // away, as before the margin), 2,134 of the 63,504 texels judged here were wrong.
    Scene scene = boxAndMarker(1.5f, {0.0f, -1.3f, 0.0f}, 3.0f, {1, 0, 0});
    const glm::vec3 eye(-1.5f, 1.2f, 0.3f);
    const WarpInterfaces chain = boxTopSideAndBottom(1.5f);
    const RefractedPath path = refractedPath(chain, eye, {0.4f, -1.3f, 0.1f});
    ASSERT_TRUE(path.exact);
    const Camera camera = lookingAt(eye, path.warped, 40.0f);
    RenderSettings s;
    s.exactReflectionMinWorth = 0.0f;
    s.width = s.height = kSize;
    s.portalResolution = 256;
    s.refraction = RefractionMode::Vertex;
    s.fresnel = FresnelMode::None;
    s.keepViewImages = true;
    const ViewTree tree = planViews(scene, camera, s);
    int exactView = -1;
    for (size_t i = 0; i < tree.views.size(); ++i) {
        const WarpInterfaces& w = tree.views[i].warp;
        if (tree.views[i].coverage && w.count == 3 && w.reflections == chain.reflections &&
            w.planeNormal(2).y > 0.99f)
            exactView = static_cast<int>(i);
    }
    ASSERT_GE(exactView, 0) << "no exact view through the top, the side and the bottom";
    const View& view = tree.views[static_cast<size_t>(exactView)];
    Result<std::unique_ptr<Renderer>> renderer = Renderer::create(scene);
    ASSERT_TRUE(renderer) << renderer.error().message;
    ASSERT_TRUE((*renderer)->renderFrame(camera, s));
    const std::string prefix = "view-" + std::to_string(exactView) + "-";
    const LinearImage* image = nullptr;
    for (const ViewImage& v : (*renderer)->viewImages())
        if (v.name.rfind(prefix, 0) == 0)
            image = &v.image;
    ASSERT_NE(image, nullptr);
    // Whether texel (x, y) (row 0 at the top) sees the floor through the chain.
    const glm::mat4 toWorld = glm::inverse(view.projection * view.view);
    const auto seesFloor = [&](int x, int y) {
        const glm::vec4 near =
            toWorld * glm::vec4(2.0f * (x + 0.5f) / image->width - 1.0f,
                                1.0f - 2.0f * (y + 0.5f) / image->height, -1.0f, 1.0f);
        const glm::dvec3 direction = glm::dvec3(glm::vec3(near) / near.w - view.eye);
        const glm::dvec3 from(view.eye), n0(view.warp.planeNormal(0));
        const double towards = -glm::dot(n0, direction);
        const double height = glm::dot(n0, from) + view.warp.offsets[0];
        glm::dvec3 exit, bent;
        double length = 0.0;
        if (!(towards > 0.0) ||
            !traceChain(view.warp, from, from + direction * (height / towards), exit, bent, length))
            return false;
        const double t = (-1.3 - exit.y) / bent.y;
        const glm::dvec3 floor = exit + t * bent;
        return t > 0.0 && std::abs(floor.x) < 3.0 && std::abs(floor.z) < 3.0;
    };
    std::vector<char> expected(static_cast<size_t>(image->width) * image->height);
    int seen = 0;
    for (int y = 0; y < image->height; ++y)
        for (int x = 0; x < image->width; ++x)
            seen += expected[static_cast<size_t>(y) * image->width + x] = seesFloor(x, y);
    int judged = 0, wrong = 0;
    for (int y = 1; y + 1 < image->height; ++y)
        for (int x = 1; x + 1 < image->width; ++x) {
            const char e = expected[static_cast<size_t>(y) * image->width + x];
            bool uniform = true;
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx)
                    uniform = uniform &&
                              expected[static_cast<size_t>(y + dy) * image->width + x + dx] == e;
            if (!uniform)
                continue;
            ++judged;
            const float* texel = image->pixel(x, y);
            const bool drawn = texel[3] > 0.5f && texel[0] > 0.5f;
            wrong += drawn != static_cast<bool>(e);
        }
    std::printf("  %dx%d texels, %d see the floor; %d judged, %d wrong\n", image->width,
                image->height, seen, judged, wrong);
    // The chain has paths to part of the image only, and its order breaks inside it.
    EXPECT_GT(seen, image->width * image->height / 10);
    EXPECT_LT(seen, image->width * image->height * 9 / 10);
    EXPECT_EQ(wrong, 0);
}

} // namespace
} // namespace vitrum
