// The golden-image rule (tests/golden/README.md), Filament's: a pixel fails when any of its
// channels is more than kGoldenChannelTolerance codes off, and an image fails when more than
// kGoldenFailingShare of its pixels fail (or its size differs).
#pragma once

#include "vitrum/image.h"

#include <filesystem>
#include <string>
#include <vector>

namespace vitrum::test {

inline constexpr int kGoldenChannelTolerance = 5;    // of 255
inline constexpr double kGoldenFailingShare = 0.001; // 0.1 % of the pixels

struct GoldenComparison {
    bool sameSize = false;
    long failing = 0; // pixels with a channel off by more than the tolerance
    long pixels = 0;
    int largestDifference = 0; // codes, over every channel
    bool passes() const {
        return sameSize && static_cast<double>(failing) <= kGoldenFailingShare * pixels;
    }
    std::string describe() const; // "12 of 20736 pixels (0.058 %) off by more than 5, at most 9"
};

GoldenComparison compareToGolden(const Image8& golden, const Image8& actual);

// Per pixel the largest channel difference, scaled so that the tolerance is mid-grey and more
// is red: what a reviewer opens beside the actual image.
Image8 goldenDifference(const Image8& golden, const Image8& actual);

// One line of tests/golden/goldens.txt.
struct GoldenView {
    std::string name;
    std::string scene;  // under the repository, or "default"
    std::string camera; // "-": the scene's first
    int width = 0, height = 0;
};

std::vector<GoldenView> readGoldenViews(const std::filesystem::path& file);

} // namespace vitrum::test
