#include "vitrum/metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace vitrum {
namespace {

// A textured image whose codes stay within [20, 220], so offsets of a few codes never clip.
Image8 pattern(int width, int height) {
    Image8 image{width, height, std::vector<std::uint8_t>(static_cast<size_t>(width) * height * 4)};
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            std::uint8_t* p = image.pixel(x, y);
            p[0] = static_cast<std::uint8_t>(20 + (x * 7 + y * 3) % 200);
            p[1] = static_cast<std::uint8_t>(20 + (x * x + y * 11) % 200);
            p[2] = static_cast<std::uint8_t>(20 + (x * 5 + y * y) % 200);
            p[3] = 255;
        }
    return image;
}

Image8 offset(Image8 image, int codes) {
    for (size_t i = 0; i < image.rgba.size(); ++i)
        if (i % 4 != 3)
            image.rgba[i] = static_cast<std::uint8_t>(image.rgba[i] + codes);
    return image;
}

Image8 withNoise(Image8 image, int amplitude) {
    std::mt19937 random(7);
    std::uniform_int_distribution<int> noise(-amplitude, amplitude);
    for (size_t i = 0; i < image.rgba.size(); ++i)
        if (i % 4 != 3)
            image.rgba[i] =
                static_cast<std::uint8_t>(std::clamp(image.rgba[i] + noise(random), 0, 255));
    return image;
}

// A mask with the rectangle [x0, x1) x [y0, y1) in.
Image8 rectangleMask(int width, int height, int x0, int y0, int x1, int y1) {
    Image8 mask{width, height, std::vector<std::uint8_t>(static_cast<size_t>(width) * height * 4)};
    for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) {
            std::uint8_t* p = mask.pixel(x, y);
            p[0] = p[1] = p[2] = p[3] = 255;
        }
    return mask;
}

TEST(ImageMetrics, PsnrOfAConstantOffsetIsTwentyLogOf255OverTheOffset) {
    const Image8 a = pattern(40, 30);
    for (int k : {1, 2, 5, 17}) {
        Result<ImageMetrics> m = compareImages(a, offset(a, k));
        ASSERT_TRUE(m) << m.error().message;
        EXPECT_NEAR(m->psnr, 20 * std::log10(255.0 / k), 1e-9) << "offset " << k;
        EXPECT_DOUBLE_EQ(m->meanAbsError, k);
        EXPECT_DOUBLE_EQ(m->maxAbsError, k);
        EXPECT_EQ(m->pixels, 40u * 30u);
    }
}

TEST(ImageMetrics, AlphaIsIgnored) {
    const Image8 a = pattern(16, 16);
    Image8 b = a;
    for (size_t i = 3; i < b.rgba.size(); i += 4)
        b.rgba[i] = 0;
    EXPECT_TRUE(std::isinf(compareImages(a, b)->psnr));
}

TEST(ImageMetrics, IdenticalImagesHaveInfinitePsnrAndSsimOne) {
    const Image8 a = pattern(32, 24);
    Result<ImageMetrics> m = compareImages(a, a);
    ASSERT_TRUE(m) << m.error().message;
    EXPECT_TRUE(std::isinf(m->psnr) && m->psnr > 0);
    EXPECT_EQ(m->mse, 0);
    EXPECT_DOUBLE_EQ(m->ssim, 1.0);
    EXPECT_EQ(m->meanAbsError, 0);
    EXPECT_EQ(m->maxAbsError, 0);
    // Window centres whose 11 x 11 window fits: (32 - 10) x (24 - 10).
    EXPECT_EQ(m->ssimPixels, 22u * 14u);
}

TEST(ImageMetrics, SsimDropsAsNoiseGrows) {
    const Image8 a = pattern(48, 48);
    const double slight = compareImages(a, withNoise(a, 4))->ssim;
    const double strong = compareImages(a, withNoise(a, 40))->ssim;
    EXPECT_LT(slight, 1.0);
    EXPECT_LT(strong, slight);
    EXPECT_GT(strong, 0.0);
}

TEST(ImageMetrics, SsimOfAnImageSmallerThanTheWindowIsUndefined) {
    const Image8 a = pattern(10, 40);
    Result<ImageMetrics> m = compareImages(a, a);
    ASSERT_TRUE(m);
    EXPECT_TRUE(std::isnan(m->ssim));
    EXPECT_EQ(m->ssimPixels, 0u);
}

TEST(ImageMetrics, MaskedMetricsIgnorePixelsOutsideTheMask) {
    const Image8 a = pattern(40, 40);
    const Image8 mask = rectangleMask(40, 40, 0, 0, 20, 40); // the left half
    Image8 b = a;
    for (int y = 0; y < 40; ++y)
        for (int x = 20; x < 40; ++x)
            b.pixel(x, y)[1] = static_cast<std::uint8_t>(255 - b.pixel(x, y)[1]);

    Result<ImageMetrics> masked = compareImages(a, b, &mask);
    ASSERT_TRUE(masked) << masked.error().message;
    EXPECT_TRUE(std::isinf(masked->psnr));
    EXPECT_EQ(masked->maxAbsError, 0);
    EXPECT_DOUBLE_EQ(masked->ssim, 1.0);
    EXPECT_EQ(masked->pixels, 20u * 40u);

    Result<ImageMetrics> whole = compareImages(a, b);
    EXPECT_TRUE(std::isfinite(whole->psnr));
    EXPECT_LT(whole->ssim, 1.0);
}

TEST(ImageMetrics, MaskedSsimUsesOnlyCentresWhoseWholeWindowIsInTheMask) {
    const Image8 a = pattern(64, 64);
    const Image8 b = withNoise(a, 10);
    // 20 x 20 mask: eroded by the 11 x 11 window it leaves 10 x 10 centres.
    const Image8 mask = rectangleMask(64, 64, 20, 20, 40, 40);
    Result<ImageMetrics> m = compareImages(a, b, &mask);
    ASSERT_TRUE(m) << m.error().message;
    EXPECT_EQ(m->pixels, 400u);
    EXPECT_EQ(m->ssimPixels, 100u);
    EXPECT_LT(m->ssim, 1.0);

    // Pixels outside the mask lie in no window that SSIM averages over.
    Image8 changedOutside = b;
    changedOutside.pixel(5, 5)[0] = 0;
    changedOutside.pixel(45, 30)[2] = 255;
    EXPECT_DOUBLE_EQ(compareImages(a, changedOutside, &mask)->ssim, m->ssim);

    // A mask smaller than the window leaves no centre: SSIM is undefined, PSNR still defined.
    const Image8 small = rectangleMask(64, 64, 20, 20, 30, 30);
    Result<ImageMetrics> tiny = compareImages(a, b, &small);
    ASSERT_TRUE(tiny);
    EXPECT_TRUE(std::isnan(tiny->ssim));
    EXPECT_EQ(tiny->ssimPixels, 0u);
    EXPECT_EQ(tiny->pixels, 100u);
    EXPECT_TRUE(std::isfinite(tiny->psnr));
}

TEST(ImageMetrics, AnEmptyMaskLeavesEveryMetricUndefined) {
    const Image8 a = pattern(16, 16);
    const Image8 none = rectangleMask(16, 16, 0, 0, 0, 0);
    Result<ImageMetrics> m = compareImages(a, a, &none);
    ASSERT_TRUE(m);
    EXPECT_EQ(m->pixels, 0u);
    EXPECT_TRUE(std::isnan(m->psnr));
    EXPECT_TRUE(std::isnan(m->meanAbsError));
    EXPECT_TRUE(std::isnan(m->ssim));
}

TEST(ImageMetrics, SizeMismatchesNameBothImagesAndBothSizes) {
    const ImageNames names{"a.png", "b.png", "m.png"};
    Result<ImageMetrics> sizes = compareImages(pattern(8, 6), pattern(6, 8), nullptr, names);
    ASSERT_FALSE(sizes);
    EXPECT_EQ(sizes.error().message,
              "b.png is 6x8 but a.png is 8x6: the images must be the same size");

    const Image8 mask = rectangleMask(4, 4, 0, 0, 4, 4);
    Result<ImageMetrics> masked = compareImages(pattern(8, 6), pattern(8, 6), &mask, names);
    ASSERT_FALSE(masked);
    EXPECT_EQ(masked.error().message, "m.png: the mask is 4x4 but the images are 8x6");

    EXPECT_FALSE(diffHeatMap(pattern(8, 6), pattern(6, 8), nullptr, names));
}

TEST(DiffHeatMap, IsBlackWhereEqualBrightAtFullScaleAndDimGreyOutsideTheMask) {
    const Image8 a = pattern(8, 8);
    Image8 b = a;
    b.pixel(1, 1)[0] = static_cast<std::uint8_t>(a.pixel(1, 1)[0] + kHeatMapFullScale + 10);
    b.pixel(2, 1)[2] = static_cast<std::uint8_t>(a.pixel(2, 1)[2] + kHeatMapFullScale / 2);
    b.pixel(6, 3)[1] = static_cast<std::uint8_t>(a.pixel(6, 3)[1] + 40);
    const Image8 mask = rectangleMask(8, 8, 0, 0, 4, 8);

    Result<Image8> masked = diffHeatMap(a, b, &mask);
    ASSERT_TRUE(masked) << masked.error().message;
    const auto rgb = [](const Image8& image, int x, int y) {
        const std::uint8_t* p = image.pixel(x, y);
        return std::vector<int>{p[0], p[1], p[2], p[3]};
    };
    EXPECT_EQ(rgb(*masked, 0, 0), (std::vector<int>{0, 0, 0, 255}));
    EXPECT_EQ(rgb(*masked, 1, 1), (std::vector<int>{252, 255, 164, 255})); // clamped top
    EXPECT_EQ(rgb(*masked, 2, 1), (std::vector<int>{186, 54, 85, 255}));   // half scale
    // Outside the mask: A's Rec. 709 luma at 25 %, whatever B holds there.
    const std::uint8_t* p = a.pixel(6, 3);
    const int grey =
        static_cast<int>(std::lround(0.25 * (0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2])));
    EXPECT_EQ(rgb(*masked, 6, 3), (std::vector<int>{grey, grey, grey, 255}));
}

// Points on the plane z = 0 at 1 cm a pixel: x = u * 0.01, y = v * 0.01, drawn shifted by
// (du, dv) pixels, so that pixel p of the drawn image shows truth's point at p - (du, dv).
PointImage planePoints(int width, int height, double du = 0, double dv = 0) {
    PointImage points{width, height, std::vector<float>(static_cast<size_t>(width) * height * 3)};
    for (int v = 0; v < height; ++v)
        for (int u = 0; u < width; ++u) {
            float* p = points.pixel(u, v);
            p[0] = static_cast<float>((u - du) * 0.01);
            p[1] = static_cast<float>((v - dv) * 0.01);
            p[2] = 0;
        }
    return points;
}

TEST(GeometricError, AFieldShiftedByWholePixelsIsOffByTheShift) {
    const PointImage truth = planePoints(48, 40);
    Result<GeometricError> e = geometricError(planePoints(48, 40, 3.0, -2.0), truth, nullptr, 8);
    ASSERT_TRUE(e) << e.error().message;
    EXPECT_NEAR(e->mean, std::hypot(3.0, 2.0), 0.05); // 3.606
    EXPECT_NEAR(e->p95, std::hypot(3.0, 2.0), 0.05);
    EXPECT_NEAR(e->max, std::hypot(3.0, 2.0), 0.05);
    // Drawn pixel p shows truth's point at p - (3, -2). Those two pixels or more beyond truth's
    // edge (at u = -3 and -2, and at v = 41) are not in it; those one pixel beyond (u = -1,
    // v = 40) are found by the step from the edge pixel.
    EXPECT_EQ(e->unmatched, 2u * 40u + 1u * 48u - 2u);
    EXPECT_EQ(e->measured + e->unmatched, 48u * 40u);
}

TEST(GeometricError, SubPixelShiftsAreFoundByTheLeastSquaresStep) {
    // The mask keeps to pixels whose points lie well inside truth: near its edge the clamped
    // step may stop short of a point beyond it.
    const PointImage truth = planePoints(40, 40);
    const Image8 interior = rectangleMask(40, 40, 4, 4, 36, 36);
    Result<GeometricError> e = geometricError(planePoints(40, 40, 2.5, -1.25), truth, &interior, 6);
    ASSERT_TRUE(e) << e.error().message;
    EXPECT_EQ(e->measured, 32u * 32u);
    EXPECT_EQ(e->unmatched, 0u);
    EXPECT_NEAR(e->mean, std::hypot(2.5, 1.25), 1e-4);
    EXPECT_NEAR(e->max, std::hypot(2.5, 1.25), 1e-4);
}

TEST(GeometricError, APointNowhereInTheTruthIsUnmatchedNotAnError) {
    const PointImage truth = planePoints(20, 20);
    PointImage drawn = truth;
    float* stray = drawn.pixel(10, 10);
    stray[0] = 50.0f;
    stray[1] = -3.0f;
    stray[2] = 7.0f;
    // A point hovering 5 cm (5 pixel footprints) off the plane is not on truth's surface.
    drawn.pixel(4, 4)[2] = 0.05f;
    Result<GeometricError> e = geometricError(drawn, truth, nullptr, 4);
    ASSERT_TRUE(e) << e.error().message;
    EXPECT_EQ(e->unmatched, 2u);
    EXPECT_EQ(e->measured, 20u * 20u - 2u);
    EXPECT_NEAR(e->max, 0.0, 1e-6);
}

TEST(GeometricError, SkipsPixelsWithoutPointsAndOutsideTheMask) {
    const PointImage truth = planePoints(20, 20);
    PointImage drawn = planePoints(20, 20, 1.0, 0.0);
    const float nan = std::numeric_limits<float>::quiet_NaN();
    for (int x = 0; x < 20; ++x)
        std::fill_n(drawn.pixel(x, 0), 3, nan);
    const Image8 mask = rectangleMask(20, 20, 5, 0, 15, 20);
    Result<GeometricError> e = geometricError(drawn, truth, &mask, 3);
    ASSERT_TRUE(e) << e.error().message;
    EXPECT_EQ(e->measured, 10u * 19u);
    EXPECT_EQ(e->unmatched, 0u);
    // The top row's masked pixels show a point in the truth and none drawn: missing.
    EXPECT_EQ(e->missing, 10u);
    EXPECT_NEAR(e->mean, 1.0, 1e-6);
}

TEST(GeometricError, NothingMeasuredLeavesTheStatisticsUndefined) {
    PointImage empty = planePoints(12, 12);
    std::fill(empty.xyz.begin(), empty.xyz.end(), std::numeric_limits<float>::quiet_NaN());
    Result<GeometricError> e = geometricError(empty, planePoints(12, 12), nullptr, 2);
    ASSERT_TRUE(e);
    EXPECT_EQ(e->measured, 0u);
    EXPECT_TRUE(std::isnan(e->mean) && std::isnan(e->p95) && std::isnan(e->max));
}

TEST(GeometricError, RefusesMismatchedSizesAndSearchRadiiOutOfRange) {
    const PointImageNames names{"drawn.pfm", "truth.pfm", "m.png"};
    Result<GeometricError> sizes =
        geometricError(planePoints(8, 8), planePoints(8, 9), nullptr, 4, names);
    ASSERT_FALSE(sizes);
    EXPECT_EQ(sizes.error().message,
              "truth.pfm is 8x9 but drawn.pfm is 8x8: the point images must be the same size");
    const Image8 mask = rectangleMask(4, 8, 0, 0, 4, 8);
    Result<GeometricError> masked =
        geometricError(planePoints(8, 8), planePoints(8, 8), &mask, 4, names);
    ASSERT_FALSE(masked);
    EXPECT_EQ(masked.error().message, "m.png: the mask is 4x8 but the point images are 8x8");
    EXPECT_FALSE(geometricError(planePoints(8, 8), planePoints(8, 8), nullptr, 0));
    EXPECT_FALSE(
        geometricError(planePoints(8, 8), planePoints(8, 8), nullptr, kMaxSearchRadius + 1));
}

} // namespace
} // namespace vitrum
