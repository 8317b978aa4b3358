#include "support/golden.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace vitrum::test {

std::string GoldenComparison::describe() const {
    if (!sameSize)
        return "the images differ in size";
    char text[160];
    std::snprintf(text, sizeof text, "%ld of %ld pixels (%.3f %%) off by more than %d, at most %d",
                  failing, pixels, pixels ? 100.0 * static_cast<double>(failing) / pixels : 0.0,
                  kGoldenChannelTolerance, largestDifference);
    return text;
}

namespace {

int largestChannelDifference(const Image8& a, const Image8& b, std::size_t pixel) {
    int largest = 0;
    for (std::size_t c = 0; c < 4; ++c)
        largest =
            std::max(largest, std::abs(int{a.rgba[4 * pixel + c]} - int{b.rgba[4 * pixel + c]}));
    return largest;
}

} // namespace

GoldenComparison compareToGolden(const Image8& golden, const Image8& actual) {
    GoldenComparison result;
    result.sameSize = golden.width == actual.width && golden.height == actual.height;
    if (!result.sameSize)
        return result;
    result.pixels = static_cast<long>(golden.width) * golden.height;
    for (std::size_t p = 0; p < static_cast<std::size_t>(result.pixels); ++p) {
        const int difference = largestChannelDifference(golden, actual, p);
        result.largestDifference = std::max(result.largestDifference, difference);
        if (difference > kGoldenChannelTolerance)
            ++result.failing;
    }
    return result;
}

Image8 goldenDifference(const Image8& golden, const Image8& actual) {
    Image8 out{actual.width, actual.height, std::vector<std::uint8_t>(actual.rgba.size(), 0)};
    if (golden.width != actual.width || golden.height != actual.height)
        return out;
    for (std::size_t p = 0; p < actual.rgba.size() / 4; ++p) {
        const int difference = largestChannelDifference(golden, actual, p);
        const bool fails = difference > kGoldenChannelTolerance;
        const auto grey = static_cast<std::uint8_t>(difference * 128 / kGoldenChannelTolerance);
        out.rgba[4 * p + 0] = fails ? 255 : grey;
        out.rgba[4 * p + 1] = fails ? 0 : grey;
        out.rgba[4 * p + 2] = fails ? 0 : grey;
        out.rgba[4 * p + 3] = 255;
    }
    return out;
}

std::vector<GoldenView> readGoldenViews(const std::filesystem::path& file) {
    std::ifstream in(file);
    std::vector<GoldenView> views;
    std::string line;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#')
            continue;
        std::istringstream fields(line);
        GoldenView view;
        std::string size;
        fields >> view.name >> view.scene >> view.camera >> size;
        if (std::sscanf(size.c_str(), "%dx%d", &view.width, &view.height) != 2) {
            std::fprintf(stderr, "%s: bad line: %s\n", file.c_str(), line.c_str());
            std::abort();
        }
        views.push_back(view);
    }
    return views;
}

} // namespace vitrum::test
