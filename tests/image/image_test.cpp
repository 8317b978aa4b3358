#include "vitrum/image.h"

#include "support/test_files.h"
#include "support/test_images.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include <sys/stat.h>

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

using test::pngHeaderClaiming;

TEST(Png, AHeaderClaimingMoreThanTheLargestSideIsRefusedBeforeDecoding) {
    const std::vector<std::uint8_t> huge = pngHeaderClaiming(100000, 100000);
    Result<ImageSize> size = imageSize(huge, "huge.png");
    ASSERT_FALSE(size);
    EXPECT_EQ(size.error().message,
              "huge.png: a 100000x100000 image; images may be 1 to 16384 pixels a side");
    Result<Image8> decoded = decodeImage(huge, "huge.png");
    ASSERT_FALSE(decoded);
    EXPECT_EQ(decoded.error().message, size.error().message);
    Result<ImageSize> claimed = imageSize(pngHeaderClaiming(16384, 16384), "big.png");
    ASSERT_TRUE(claimed) << claimed.error().message;
    EXPECT_EQ(claimed->width, 16384); // read from the header: nothing decoded
}

TEST(Crc32, GivesTheCheckValueOfIso3309) {
    const std::string text = "123456789"; // the standard check input
    EXPECT_EQ(crc32(std::span(reinterpret_cast<const std::uint8_t*>(text.data()), text.size())),
              0xcbf43926u);
}

TEST(Png, DamagedChunksAreRefusedNamingTheChunkAndWhere) {
    const std::vector<std::uint8_t> good = encodePng(Image8{2, 1, {1, 2, 3, 4, 5, 6, 7, 8}});
    ASSERT_TRUE(imageSize(good, "good.png"));
    EXPECT_STREQ(imageMimeType(good), "image/png");
    // One bit of the pixel data flipped: stb would decode it to other pixels.
    std::vector<std::uint8_t> flipped = good;
    const auto idat = std::search(flipped.begin(), flipped.end(), std::begin("IDAT"),
                                  std::begin("IDAT") + 4);
    ASSERT_NE(idat, flipped.end());
    idat[5] ^= 1;
    Result<ImageSize> crc = imageSize(flipped, "flipped.png");
    ASSERT_FALSE(crc);
    const std::string at = std::to_string(idat - flipped.begin() - 4);
    EXPECT_EQ(crc.error().message.rfind("flipped.png: PNG chunk IDAT at byte " + at + ": CRC 0x", 0),
              0u)
        << crc.error().message;
    EXPECT_TRUE(crc.error().message.ends_with(" (IMAGE_DATA_INVALID)")) << crc.error().message;
    EXPECT_FALSE(decodeImage(flipped, "flipped.png"));
    // Cut inside IDAT, and cut before IEND.
    const std::vector<std::uint8_t> cut(good.begin(), good.begin() + (idat - flipped.begin()) + 8);
    const unsigned length = unsigned{idat[-4]} << 24 | unsigned{idat[-3]} << 16 |
                            unsigned{idat[-2]} << 8 | unsigned{idat[-1]};
    EXPECT_EQ(imageSize(cut, "cut.png").error().message,
              "cut.png: PNG chunk IDAT at byte " + at + " of " + std::to_string(length) +
                  " bytes runs past the end of the data (" + std::to_string(cut.size()) +
                  " bytes) (IMAGE_UNEXPECTED_EOS)");
    const std::vector<std::uint8_t> noEnd(good.begin(), good.end() - 12);
    EXPECT_EQ(imageSize(noEnd, "no-end.png").error().message,
              "no-end.png: PNG ends at byte " + std::to_string(noEnd.size()) +
                  " before its IEND chunk (IMAGE_UNEXPECTED_EOS)");
}

TEST(ReadRegularFile, RefusesDirectoriesFifosDevicesAndLargeFilesNamingThem) {
    const auto dir = test::makeTempDir("read-file");
    Result<std::vector<std::uint8_t>> folder = readRegularFile(dir, 1024);
    ASSERT_FALSE(folder);
    EXPECT_EQ(folder.error().message, dir.string() + ": not a regular file");
    // Opening a FIFO with no writer would block; /dev/zero would never end.
    const auto fifo = dir / "fifo";
    ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
    EXPECT_EQ(readRegularFile(fifo, 1024).error().message, fifo.string() + ": not a regular file");
    EXPECT_EQ(readRegularFile("/dev/zero", 1024).error().message, "/dev/zero: not a regular file");
    const auto file = dir / "five.bin";
    ASSERT_TRUE(writeFileAtomically(file, std::vector<std::uint8_t>{1, 2, 3, 4, 5}));
    EXPECT_EQ(readRegularFile(file, 4).error().message,
              file.string() + ": 5 bytes, more than the 4 it may have");
    Result<std::vector<std::uint8_t>> read = readRegularFile(file, 5);
    ASSERT_TRUE(read) << read.error().message;
    EXPECT_EQ(*read, (std::vector<std::uint8_t>{1, 2, 3, 4, 5}));
    EXPECT_EQ(readPng(dir).error().message, dir.string() + ": not a regular file");
}

} // namespace
} // namespace vitrum
