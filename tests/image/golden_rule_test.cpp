// The golden-image rule itself (tests/support/golden.h): where a pixel and an image pass.
#include "support/golden.h"

#include <gtest/gtest.h>

namespace vitrum::test {
namespace {

Image8 grey(int width, int height, std::uint8_t code) {
    Image8 image{width, height, std::vector<std::uint8_t>(4 * width * height, code)};
    for (std::size_t p = 3; p < image.rgba.size(); p += 4)
        image.rgba[p] = 255;
    return image;
}

TEST(GoldenRule, APixelFailsOnlyBeyondFiveCodesInSomeChannel) {
    const Image8 golden = grey(10, 10, 100);
    Image8 actual = golden;
    actual.rgba[0] = 105; // 5 off: within
    actual.rgba[5] = 95;
    GoldenComparison within = compareToGolden(golden, actual);
    EXPECT_EQ(within.failing, 0);
    EXPECT_EQ(within.largestDifference, 5);
    actual.rgba[2] = 106; // 6 off in blue of the first pixel
    GoldenComparison beyond = compareToGolden(golden, actual);
    EXPECT_EQ(beyond.failing, 1);
    EXPECT_EQ(beyond.largestDifference, 6);
}

TEST(GoldenRule, AnImageFailsWhenMoreThanATenthOfAPercentOfItsPixelsFail) {
    const Image8 golden = grey(100, 100, 50); // 10,000 pixels: 10 may fail
    Image8 actual = golden;
    for (std::size_t p = 0; p < 10; ++p)
        actual.rgba[4 * p] = 0;
    EXPECT_TRUE(compareToGolden(golden, actual).passes());
    actual.rgba[4 * 10] = 0;
    const GoldenComparison failing = compareToGolden(golden, actual);
    EXPECT_FALSE(failing.passes());
    EXPECT_EQ(failing.describe(), "11 of 10000 pixels (0.110 %) off by more than 5, at most 50");
    EXPECT_FALSE(compareToGolden(golden, grey(100, 99, 50)).passes());
}

TEST(GoldenRule, TheDifferenceImageShowsFailingPixelsInRed) {
    const Image8 golden = grey(2, 1, 10);
    Image8 actual = golden;
    actual.rgba[4] = 30; // the second pixel, 20 off
    const Image8 difference = goldenDifference(golden, actual);
    EXPECT_EQ(difference.rgba, (std::vector<std::uint8_t>{0, 0, 0, 255, 255, 0, 0, 255}));
}

} // namespace
} // namespace vitrum::test
