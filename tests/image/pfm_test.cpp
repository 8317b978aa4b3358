#include "vitrum/pfm.h"

#include "support/test_files.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>

namespace vitrum {
namespace {

std::string readBytes(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string floatBytes(std::initializer_list<float> values) {
    std::string bytes;
    for (float v : values) {
        char b[4];
        std::memcpy(b, &v, 4); // little-endian on the machines we build for
        bytes.append(b, 4);
    }
    return bytes;
}

TEST(Pfm, RoundTripsPointsAndNaN) {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const PointImage points{3,
                            2,
                            {0.5f, -1.25f, 3.0f, nan, nan, nan, 1e-7f, 2e6f, -0.0f, 7.0f, 8.0f,
                             9.0f, 10.5f, 11.0f, -12.0f, 13.0f, 14.0f, 15.0f}};
    const auto dir = test::makeTempDir("pfm");
    ASSERT_TRUE(writePfm(dir / "p.pfm", points));
    Result<PointImage> back = readPfm(dir / "p.pfm");
    ASSERT_TRUE(back) << back.error().message;
    EXPECT_EQ(back->width, 3);
    EXPECT_EQ(back->height, 2);
    ASSERT_EQ(back->xyz.size(), points.xyz.size());
    for (size_t i = 0; i < points.xyz.size(); ++i) {
        if (std::isnan(points.xyz[i]))
            EXPECT_TRUE(std::isnan(back->xyz[i])) << i;
        else
            EXPECT_EQ(back->xyz[i], points.xyz[i]) << i;
    }
}

TEST(Pfm, WritesALittleEndianHeaderAndTheBottomRowFirst) {
    const PointImage points{1, 2, {1.0f, 2.0f, 3.0f, 4.0f, 5.0f, 6.0f}}; // top row, bottom row
    const auto dir = test::makeTempDir("pfm-layout");
    ASSERT_TRUE(writePfm(dir / "p.pfm", points));
    EXPECT_EQ(readBytes(dir / "p.pfm"),
              "PF\n1 2\n-1.0\n" + floatBytes({4.0f, 5.0f, 6.0f, 1.0f, 2.0f, 3.0f}));
}

TEST(Pfm, ReadsBigEndianFiles) {
    const auto dir = test::makeTempDir("pfm-big");
    std::string data = floatBytes({1.0f, 2.0f, 3.0f});
    for (size_t i = 0; i < data.size(); i += 4)
        std::swap(data[i], data[i + 3]), std::swap(data[i + 1], data[i + 2]);
    test::writeFile(dir / "big.pfm", "PF\n1 1\n1.0\n" + data);
    Result<PointImage> back = readPfm(dir / "big.pfm");
    ASSERT_TRUE(back) << back.error().message;
    EXPECT_EQ(back->xyz, (std::vector<float>{1.0f, 2.0f, 3.0f}));
}

TEST(Pfm, BadFilesAreRefusedWithTheFileAndTheReason) {
    const auto dir = test::makeTempDir("pfm-bad");
    const std::string pixel = floatBytes({1.0f, 2.0f, 3.0f});
    const struct {
        const char* name;
        std::string bytes;
        std::string message;
    } cases[] = {
        {"png.pfm", "\x89PNG\r\n", "not a colour PFM file (it does not start with 'PF')"},
        {"grey.pfm", "Pf\n1 1\n-1.0\n" + floatBytes({1.0f}),
         "a greyscale PFM ('Pf'); point images need three channels ('PF')"},
        {"zero.pfm", "PF\n0 1\n-1.0\n",
         "bad PFM header: size '0 1' is not two whole numbers "
         "from 1 to 16384"},
        {"huge.pfm", "PF\n100000 100000\n-1.0\n" + pixel,
         "bad PFM header: size '100000 100000' is not two whole numbers from 1 to 16384"},
        {"words.pfm", "PF\nwide 1\n-1.0\n",
         "bad PFM header: size 'wide 1' is not two whole "
         "numbers from 1 to 16384"},
        {"scale.pfm", "PF\n1 1\n0\n" + pixel, "bad PFM header: scale '0' is not a non-zero number"},
        {"noscale.pfm", "PF\n1 1\n", "bad PFM header: scale '' is not a non-zero number"},
        {"header-only.pfm", "PF\n1 1\n-1.0", "truncated: the file ends after the header"},
        {"short.pfm", "PF\n2 1\n-1.0\n" + pixel,
         "truncated: 2x1 pixels need 24 bytes of data, found 12"},
        {"long.pfm", "PF\n1 1\n-1.0\n" + pixel + "x",
         "too long: 1x1 pixels need 12 bytes of data, found 13"},
    };
    for (const auto& c : cases) {
        test::writeFile(dir / c.name, c.bytes);
        Result<PointImage> read = readPfm(dir / c.name);
        ASSERT_FALSE(read) << c.name;
        EXPECT_EQ(read.error().message, (dir / c.name).string() + ": " + c.message);
    }
    Result<PointImage> missing = readPfm(dir / "missing.pfm");
    ASSERT_FALSE(missing);
    EXPECT_EQ(missing.error().message,
              (dir / "missing.pfm").string() + ": cannot open (No such file or directory)");
}

TEST(Pfm, RefusesToWriteAnEmptyImageAndLeavesNothingBehind) {
    const auto dir = test::makeTempDir("pfm-empty");
    Status written = writePfm(dir / "e.pfm", PointImage{});
    ASSERT_FALSE(written);
    EXPECT_NE(written.error().message.find((dir / "e.pfm").string()), std::string::npos);
    EXPECT_FALSE(std::filesystem::exists(dir / "e.pfm"));
}

} // namespace
} // namespace vitrum
