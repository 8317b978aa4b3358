// Portable Float Map files for point images: "PF" (three channels), a width and a height, a
// scale whose sign gives the byte order (negative: little-endian), then 32-bit floats with the
// rows from the bottom of the image to the top. NaN ("no surface") is stored as is.
#pragma once

#include "vitrum/error.h"
#include "vitrum/image.h"
#include "vitrum/limits.h"

#include <filesystem>

namespace vitrum {

// The largest width and height readPfm accepts, as for renders.
constexpr int kMaxPfmSide = kMaxImageSide;

// Writes little-endian (scale -1.0), the whole file or nothing; the error names the file.
Status writePfm(const std::filesystem::path& path, const PointImage& points);

// Reads "PF" files of either byte order. Fails, naming the file and the reason, on a missing
// file, a bad header (not "PF", sizes not 1 to kMaxPfmSide, scale zero or not a number) or pixel
// data that is not exactly width x height x 3 floats long.
Result<PointImage> readPfm(const std::filesystem::path& path);

} // namespace vitrum
