// Images in memory: linear floating-point RGBA (what renderers produce) and 8-bit RGBA (what
// PNG files and glTF textures hold). Row 0 is the top of the image in both.
#pragma once

#include "vitrum/error.h"
#include "vitrum/limits.h"

#include <cstdint>
#include <filesystem>
#include <span>
#include <vector>

namespace vitrum {

// Linear RGB with alpha, 4 floats a pixel, row-major from the top row.
struct LinearImage {
    int width = 0;
    int height = 0;
    std::vector<float> rgba;

    float* pixel(int x, int y) { return &rgba[(static_cast<size_t>(y) * width + x) * 4]; }
    const float* pixel(int x, int y) const {
        return &rgba[(static_cast<size_t>(y) * width + x) * 4];
    }
};

// 8-bit RGBA, row-major from the top row. Colour channels are sRGB-encoded wherever a file or
// a glTF colour texture is involved.
struct Image8 {
    int width = 0;
    int height = 0;
    std::vector<std::uint8_t> rgba;

    std::uint8_t* pixel(int x, int y) { return &rgba[(static_cast<size_t>(y) * width + x) * 4]; }
    const std::uint8_t* pixel(int x, int y) const {
        return &rgba[(static_cast<size_t>(y) * width + x) * 4];
    }
};

// World-space points (metres), one a pixel, row-major from the top row: for each pixel, the
// surface point its primary path ends on (through mirrors and glass, as SCENES.md's rays go),
// NaN in all three where the path shows no surface (background, or the recursion limit).
struct PointImage {
    int width = 0;
    int height = 0;
    std::vector<float> xyz; // 3 floats a pixel

    float* pixel(int x, int y) { return &xyz[(static_cast<size_t>(y) * width + x) * 3]; }
    const float* pixel(int x, int y) const {
        return &xyz[(static_cast<size_t>(y) * width + x) * 3];
    }
};

// The sRGB transfer functions of IEC 61966-2-1; encoding rounds to the nearest 8-bit code.
float srgbToLinear(float encoded);
float linearToSrgb(float linear);
std::uint8_t encodeSrgb8(float linear);
float decodeSrgb8(std::uint8_t code);

// Encodes colour as sRGB and alpha linearly, both clamped to [0, 1] and rounded to nearest.
Image8 toSrgb8(const LinearImage& image);

// The largest image file readPng reads, bytes: far above any PNG of kMaxImageSide² pixels
// that compresses at all.
inline constexpr std::uintmax_t kMaxImageFileBytes = std::uintmax_t{1} << 30;

// The bytes of a regular file of at most maxBytes, read whole. Fails naming the path for what
// is not a regular file (a directory; a FIFO or a device, which could block or never end), a
// larger file, or one that cannot be read.
Result<std::vector<std::uint8_t>> readRegularFile(const std::filesystem::path& path,
                                                  std::uintmax_t maxBytes);

struct ImageSize {
    int width = 0, height = 0;
};

// The size a PNG or JPEG held in memory declares, from its header. Fails as decodeImage does
// for data that is no such image, for a side above kMaxImageSide, and for a PNG whose chunks
// run past the data, lack IEND or have a wrong CRC. Messages start with "WHAT: ".
Result<ImageSize> imageSize(std::span<const std::uint8_t> bytes, const std::string& what);

// PNG's (and zlib's) CRC-32: ISO 3309's polynomial, reflected.
std::uint32_t crc32(std::span<const std::uint8_t> bytes);

// "image/png" or "image/jpeg" by the data's signature; nullptr for anything else.
const char* imageMimeType(std::span<const std::uint8_t> bytes);

// Decodes a PNG or JPEG held in memory into RGBA8, once imageSize accepts it. `what` names the
// source in the error.
Result<Image8> decodeImage(std::span<const std::uint8_t> bytes, const std::string& what);
// readRegularFile (at most kMaxImageFileBytes), then decodeImage.
Result<Image8> readPng(const std::filesystem::path& path);

// Encodes as PNG in memory.
std::vector<std::uint8_t> encodePng(const Image8& image);

// Writes the whole file or nothing: the bytes go to a temporary file beside `path`, which is
// renamed over `path` only once it is complete. The error names the file and the reason.
Status writeFileAtomically(const std::filesystem::path& path, std::span<const std::uint8_t> bytes);
Status writePng(const std::filesystem::path& path, const Image8& image);

} // namespace vitrum
