#include "vitrum/image.h"

#include "support/test_files.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace vitrum {
namespace {

TEST(Srgb, EncodesKnownLinearValuesToTheirCodes) {
    // Values worked out from IEC 61966-2-1: 1.055 x^(1/2.4) - 0.055, times 255, rounded.
    EXPECT_EQ(encodeSrgb8(0.0f), 0);
    EXPECT_EQ(encodeSrgb8(1.0f), 255);
    EXPECT_EQ(encodeSrgb8(0.5f), 188); // 187.52
    EXPECT_EQ(encodeSrgb8(0.1f), 89);  // 89.04
    EXPECT_EQ(encodeSrgb8(0.002f), 7); // linear segment: 12.92 * 0.002 * 255 = 6.59
    EXPECT_EQ(encodeSrgb8(2.0f), 255); // clamped
    EXPECT_EQ(encodeSrgb8(-1.0f), 0);
}

TEST(Srgb, DecodingThenEncodingGivesBackEveryCode) {
    for (int code = 0; code < 256; ++code)
        EXPECT_EQ(encodeSrgb8(decodeSrgb8(static_cast<std::uint8_t>(code))), code);
}

TEST(Srgb, ToSrgb8EncodesColourAndKeepsAlphaLinear) {
    const LinearImage linear{1, 1, {0.5f, 0.1f, 1.0f, 0.5f}};
    const Image8 encoded = toSrgb8(linear);
    EXPECT_EQ(encoded.rgba, (std::vector<std::uint8_t>{188, 89, 255, 128}));
}

TEST(Png, RoundTripsPixelsExactly) {
    Image8 image{3, 2, {}};
    for (int i = 0; i < 3 * 2 * 4; ++i)
        image.rgba.push_back(static_cast<std::uint8_t>(i * 10));
    const auto dir = test::makeTempDir("png");
    ASSERT_TRUE(writePng(dir / "a.png", image));
    Result<Image8> back = readPng(dir / "a.png");
    ASSERT_TRUE(back) << back.error().message;
    EXPECT_EQ(back->width, 3);
    EXPECT_EQ(back->height, 2);
    EXPECT_EQ(back->rgba, image.rgba);
}

TEST(Png, FailedWriteNamesTheFileAndLeavesNothingBehind) {
    const auto dir = test::makeTempDir("png-fail");
    const auto path = dir / "missing-folder" / "a.png";
    Status written = writePng(path, Image8{1, 1, {0, 0, 0, 255}});
    ASSERT_FALSE(written);
    EXPECT_NE(written.error().message.find(path.string()), std::string::npos);
    EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(Png, AtomicWriteReplacesTheOldFileAndLeavesNoTemporary) {
    const auto dir = test::makeTempDir("png-replace");
    ASSERT_TRUE(writePng(dir / "a.png", Image8{1, 1, {1, 2, 3, 255}}));
    ASSERT_TRUE(writePng(dir / "a.png", Image8{1, 1, {4, 5, 6, 255}}));
    EXPECT_EQ(readPng(dir / "a.png")->rgba, (std::vector<std::uint8_t>{4, 5, 6, 255}));
    int files = 0;
    for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir))
        ++files;
    EXPECT_EQ(files, 1);
}

TEST(Png, UnreadableFileIsAnErrorNamingIt) {
    Result<Image8> image = readPng("/nonexistent/vitrum/x.png");
    ASSERT_FALSE(image);
    EXPECT_NE(image.error().message.find("/nonexistent/vitrum/x.png"), std::string::npos);
}

} // namespace
} // namespace vitrum
