#include "vitrum/pfm.h"

#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

namespace vitrum {
namespace {

std::uint32_t byteSwapped(std::uint32_t v) {
    return (v >> 24) | ((v >> 8) & 0xff00u) | ((v << 8) & 0xff0000u) | (v << 24);
}

// Reads the header's tokens: each is preceded by whitespace (except the first) and ends at
// whitespace; the last one is followed by exactly one whitespace byte before the pixel data.
class HeaderReader {
public:
    explicit HeaderReader(std::string_view bytes) : bytes_(bytes) {}

    std::string_view token() {
        while (pos_ < bytes_.size() && std::isspace(static_cast<unsigned char>(bytes_[pos_])))
            ++pos_;
        const size_t start = pos_;
        while (pos_ < bytes_.size() && !std::isspace(static_cast<unsigned char>(bytes_[pos_])))
            ++pos_;
        return bytes_.substr(start, pos_ - start);
    }

    // The single whitespace byte that ends the header; false if the file ends first.
    bool endOfHeader() {
        if (pos_ >= bytes_.size())
            return false;
        ++pos_;
        return true;
    }

    size_t position() const { return pos_; }

private:
    std::string_view bytes_;
    size_t pos_ = 0;
};

bool parseSide(std::string_view text, int& side) {
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), side);
    return ec == std::errc() && end == text.data() + text.size() && side >= 1 &&
           side <= kMaxPfmSide;
}

} // namespace

Status writePfm(const std::filesystem::path& path, const PointImage& points) {
    if (points.width < 1 || points.height < 1 ||
        points.xyz.size() != static_cast<size_t>(points.width) * points.height * 3)
        return Error{path.string() + ": cannot write a PFM of " + std::to_string(points.width) +
                     "x" + std::to_string(points.height) + " pixels from " +
                     std::to_string(points.xyz.size()) + " floats"};
    const std::string header =
        "PF\n" + std::to_string(points.width) + " " + std::to_string(points.height) + "\n-1.0\n";
    std::vector<std::uint8_t> bytes(header.begin(), header.end());
    const size_t rowFloats = static_cast<size_t>(points.width) * 3;
    bytes.reserve(bytes.size() + rowFloats * points.height * 4);
    for (int y = points.height - 1; y >= 0; --y) {
        const float* row = points.pixel(0, y);
        for (size_t i = 0; i < rowFloats; ++i) {
            std::uint32_t bits = std::bit_cast<std::uint32_t>(row[i]);
            if constexpr (std::endian::native == std::endian::big)
                bits = byteSwapped(bits);
            for (int b = 0; b < 4; ++b)
                bytes.push_back(static_cast<std::uint8_t>(bits >> (8 * b)));
        }
    }
    return writeFileAtomically(path, bytes);
}

Result<PointImage> readPfm(const std::filesystem::path& path) {
    const std::string name = path.string();
    // The largest a PFM may be: its header and kMaxPfmSide² pixels of three floats.
    constexpr std::uintmax_t kMaxHeaderBytes = 256;
    constexpr std::uintmax_t kMaxBytes =
        kMaxHeaderBytes + std::uintmax_t{kMaxPfmSide} * kMaxPfmSide * 12;
    Result<std::vector<std::uint8_t>> read = readRegularFile(path, kMaxBytes);
    if (!read)
        return read.error();
    const std::string_view bytes(reinterpret_cast<const char*>(read->data()), read->size());

    HeaderReader header(bytes);
    const std::string_view kind = header.token();
    if (kind == "Pf")
        return Error{name + ": a greyscale PFM ('Pf'); point images need three channels ('PF')"};
    if (kind != "PF")
        return Error{name + ": not a colour PFM file (it does not start with 'PF')"};
    PointImage points;
    const std::string_view width = header.token(), height = header.token();
    if (!parseSide(width, points.width) || !parseSide(height, points.height))
        return Error{name + ": bad PFM header: size '" + std::string(width) + " " +
                     std::string(height) + "' is not two whole numbers from 1 to " +
                     std::to_string(kMaxPfmSide)};
    const std::string scaleText(header.token());
    char* scaleEnd = nullptr;
    const double scale = std::strtod(scaleText.c_str(), &scaleEnd);
    if (scaleText.empty() || *scaleEnd != '\0' || !std::isfinite(scale) || scale == 0.0)
        return Error{name + ": bad PFM header: scale '" + scaleText + "' is not a non-zero number"};
    if (!header.endOfHeader())
        return Error{name + ": truncated: the file ends after the header"};

    const size_t floats = static_cast<size_t>(points.width) * points.height * 3;
    const size_t dataBytes = bytes.size() - header.position();
    if (dataBytes != floats * 4)
        return Error{name + ": " + (dataBytes < floats * 4 ? "truncated" : "too long") + ": " +
                     std::to_string(points.width) + "x" + std::to_string(points.height) +
                     " pixels need " + std::to_string(floats * 4) + " bytes of data, found " +
                     std::to_string(dataBytes)};

    const bool swap = (scale < 0) != (std::endian::native == std::endian::little);
    points.xyz.resize(floats);
    const char* data = bytes.data() + header.position();
    const size_t rowFloats = static_cast<size_t>(points.width) * 3;
    for (int fileRow = 0; fileRow < points.height; ++fileRow) {
        float* row = points.pixel(0, points.height - 1 - fileRow);
        for (size_t i = 0; i < rowFloats; ++i, data += 4) {
            std::uint32_t bits;
            std::memcpy(&bits, data, 4);
            row[i] = std::bit_cast<float>(swap ? byteSwapped(bits) : bits);
        }
    }
    return points;
}

} // namespace vitrum
