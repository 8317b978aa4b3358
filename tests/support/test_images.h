// Hand-made image files for tests of the image rules.
#pragma once

#include "vitrum/image.h"

#include <cstdint>
#include <span>
#include <vector>

namespace vitrum::test {

// Appends one PNG chunk: length, type, data and CRC.
inline void appendPngChunk(std::vector<std::uint8_t>& png, const char* type,
                           const std::vector<std::uint8_t>& data) {
    for (int shift = 24; shift >= 0; shift -= 8)
        png.push_back(static_cast<std::uint8_t>(data.size() >> shift));
    const std::size_t start = png.size();
    png.insert(png.end(), type, type + 4);
    png.insert(png.end(), data.begin(), data.end());
    const std::uint32_t crc = crc32(std::span(png).subspan(start));
    for (int shift = 24; shift >= 0; shift -= 8)
        png.push_back(static_cast<std::uint8_t>(crc >> shift));
}

// A well-formed PNG of no pixel data: the signature, an IHDR chunk claiming width x height
// RGBA8, and IEND. Its size reads from the header; decoding it fails.
inline std::vector<std::uint8_t> pngHeaderClaiming(std::uint32_t width, std::uint32_t height) {
    std::vector<std::uint8_t> bytes = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    std::vector<std::uint8_t> ihdr;
    for (const std::uint32_t side : {width, height})
        for (int shift = 24; shift >= 0; shift -= 8)
            ihdr.push_back(static_cast<std::uint8_t>(side >> shift));
    ihdr.insert(ihdr.end(), {8, 6, 0, 0, 0}); // depth 8, RGBA, deflate, no filter, no interlace
    appendPngChunk(bytes, "IHDR", ihdr);
    appendPngChunk(bytes, "IEND", {});
    return bytes;
}

} // namespace vitrum::test
