#include "render/image_cache.h"

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

namespace vitrum {
namespace {

// A mirror in the plane z = -2 (facing +Z) seen from near the origin along -Z: its view as the
// cache sees it, the eye at `eye` with a vertical field of view of `fovDegrees`.
CacheView mirrorView(glm::vec3 eye, float fovDegrees = 40.0f, int size = 64) {
    CacheView v;
    v.key = "/0r";
    v.portal = 0;
    v.reflection = true;
    v.eye = eye;
    v.viewProjection = glm::perspective(glm::radians(fovDegrees), 1.0f, 0.1f, 100.0f) *
                       glm::lookAt(eye, eye + glm::vec3(0, 0, -1), glm::vec3(0, 1, 0));
    v.portalPlane = glm::vec4(0, 0, 1, 2);
    v.focalPixels = 500.0f;
    v.width = v.height = size;
    return v;
}

TEST(ImageCache, AKeptImageStandsInWithinItsErrorBoundAndNotBeyond) {
    ImageCache<int> cache;
    (void)cache.insert(mirrorView({0, 0, 0}), 100, 1, 7, 1000);
    // 500 px per unit of tangent, 2 m to the plane: 1 mm moves a point at most 0.25 px.
    EXPECT_NEAR(reuseErrorPixels(mirrorView({0.001f, 0, 0}), {0, 0, 0}, {0, 0, 1, 2}), 0.25f,
                1e-4f);
    const auto* hit = cache.find(mirrorView({0.001f, 0, 0}, 30.0f), 0.5f, 2);
    ASSERT_NE(hit, nullptr);
    EXPECT_EQ(hit->image, 7);
    // 3 mm: 0.75 px, over the bound.
    EXPECT_EQ(cache.find(mirrorView({0.003f, 0, 0}, 30.0f), 0.5f, 2), nullptr);
    // Turning alone is no error, but the kept image must cover the view: a wider one is a miss.
    EXPECT_EQ(cache.find(mirrorView({0, 0, 0}, 60.0f), 0.5f, 2), nullptr);
    // Nor may it be much coarser than the view wants: 64 texels for 128 is a miss.
    EXPECT_EQ(cache.find(mirrorView({0, 0, 0}, 30.0f, 128), 0.5f, 2), nullptr);
    // Another path is another key.
    CacheView other = mirrorView({0, 0, 0}, 30.0f);
    other.key = "/1r";
    EXPECT_EQ(cache.find(other, 0.5f, 2), nullptr);
    EXPECT_EQ(cache.statistics().hits, 1u);
    EXPECT_EQ(cache.statistics().misses, 4u);
}

TEST(ImageCache, EvictsTheLeastRecentlyUsedFirstAndNeverOneInUse) {
    ImageCache<int> cache;
    EXPECT_TRUE(cache.insert(mirrorView({0, 0, 0}), 100, 1, 1, 300).empty());
    EXPECT_TRUE(cache.insert(mirrorView({1, 0, 0}), 100, 2, 2, 300).empty());
    EXPECT_TRUE(cache.insert(mirrorView({2, 0, 0}), 100, 3, 3, 300).empty());
    ASSERT_NE(cache.find(mirrorView({0, 0, 0}, 30.0f), 0.5f, 4), nullptr); // image 1 used again
    // Over budget: image 2 is now the least recently used.
    std::vector<int> evicted = cache.insert(mirrorView({3, 0, 0}), 100, 5, 4, 300);
    ASSERT_EQ(evicted, std::vector<int>{2});
    EXPECT_EQ(cache.statistics().evictions, 1u);
    EXPECT_EQ(cache.statistics().bytes, 300u);
    // A budget smaller than what this frame uses keeps what this frame uses.
    evicted = cache.insert(mirrorView({4, 0, 0}), 100, 5, 5, 50);
    EXPECT_EQ(evicted, (std::vector<int>{3, 1}));
    EXPECT_EQ(cache.size(), 2u);
}

TEST(ImageCache, TheLatestImageOfAPortalIsTheNewestAtItsPlaceElseTheNewestAnywhere) {
    ImageCache<int> cache;
    (void)cache.insert(mirrorView({0, 0, 0}), 10, 1, 1, 1000);
    CacheView deeper = mirrorView({5, 0, 0});
    deeper.key = "/1r/0r";
    (void)cache.insert(deeper, 10, 2, 2, 1000);
    // A frame draws the deeper view before the one that sees it: made in the same frame.
    (void)cache.insert(deeper, 10, 3, 3, 1000);
    (void)cache.insert(mirrorView({0, 0, 0}), 10, 3, 4, 1000);
    ASSERT_NE(cache.latest("/0r", 0, true, 4), nullptr);
    EXPECT_EQ(cache.latest("/0r", 0, true, 4)->image, 4);
    EXPECT_EQ(cache.latest("/1r/0r", 0, true, 4)->image, 3);
    // A place never drawn (a path cut by the depth limit): the newest of the portal.
    EXPECT_EQ(cache.latest("/1r/0r/1r/0r", 0, true, 4)->image, 4);
    EXPECT_EQ(cache.latest("/0t", 0, false, 4), nullptr); // no refraction image of it
    EXPECT_EQ(cache.latest("/1r", 1, true, 4), nullptr);
    EXPECT_EQ(cache.statistics().fallbacks, 4u);
}

} // namespace
} // namespace vitrum
