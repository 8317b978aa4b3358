#include "plan/atlas.h"

#include <gtest/gtest.h>

namespace vitrum {
namespace {

// Whether rectangles a and b (origin, size) share a texel.
bool overlap(glm::ivec2 a, glm::ivec2 aSize, glm::ivec2 b, glm::ivec2 bSize) {
    return a.x < b.x + bSize.x && b.x < a.x + aSize.x && a.y < b.y + bSize.y && b.y < a.y + aSize.y;
}

TEST(Atlas, ImagesGoSideBySideInsideTheAtlasWithoutOverlapping) {
    // The default room's level 3 at 1280x720: 29 images of 16 to 144 texels a side.
    std::vector<glm::ivec2> sizes;
    for (int i = 0; i < 29; ++i)
        sizes.emplace_back(16 + 16 * (i % 9), 16 + 16 * ((i * 5) % 7));
    const AtlasLayout layout = packAtlas(sizes, 16384);
    ASSERT_GT(layout.width, 0);
    ASSERT_EQ(layout.origins.size(), sizes.size());
    EXPECT_EQ(layout.width % kAtlasTile, 0);
    EXPECT_EQ(layout.height % kAtlasTile, 0);
    long long area = 0;
    for (size_t i = 0; i < sizes.size(); ++i) {
        area += static_cast<long long>(sizes[i].x) * sizes[i].y;
        EXPECT_GE(layout.origins[i].x, 0);
        EXPECT_GE(layout.origins[i].y, 0);
        EXPECT_LE(layout.origins[i].x + sizes[i].x, layout.width);
        EXPECT_LE(layout.origins[i].y + sizes[i].y, layout.height);
        for (size_t j = 0; j < i; ++j)
            EXPECT_FALSE(overlap(layout.origins[i], sizes[i], layout.origins[j], sizes[j]))
                << i << " and " << j;
    }
    // Tight enough that clearing it costs little more than clearing each image: at least half
    // of it is images, and it is about as wide as it is high.
    EXPECT_GE(static_cast<double>(area) / (layout.width * layout.height), 0.5);
    EXPECT_LE(std::max(layout.width, layout.height), 2 * std::min(layout.width, layout.height));
}

TEST(Atlas, AnImageWiderThanTheAtlasCanBeSetsItsWidth) {
    const AtlasLayout layout = packAtlas({{1000, 16}, {16, 16}, {16, 16}}, 16384);
    ASSERT_GT(layout.width, 0);
    EXPECT_EQ(layout.width, 1024);
    EXPECT_EQ(layout.height, 64);
}

TEST(Atlas, NothingToPackOrTooLargeGivesNoLayout) {
    EXPECT_EQ(packAtlas({}, 16384).width, 0);
    EXPECT_EQ(packAtlas({{4096, 16}}, 2048).width, 0);   // too wide
    EXPECT_EQ(packAtlas({{16, 2100}}, 2048).width, 0);   // too high
    EXPECT_GT(packAtlas({{2048, 2048}}, 2048).width, 0); // exactly the limit
}

} // namespace
} // namespace vitrum
