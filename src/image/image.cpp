#include "vitrum/image.h"

#include <stb_image.h>
#include <stb_image_write.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sys/stat.h>
#include <system_error>
#include <unistd.h>

namespace vitrum {

float srgbToLinear(float encoded) {
    return encoded <= 0.04045f ? encoded / 12.92f : std::pow((encoded + 0.055f) / 1.055f, 2.4f);
}

float linearToSrgb(float linear) {
    return linear <= 0.0031308f ? 12.92f * linear : 1.055f * std::pow(linear, 1.0f / 2.4f) - 0.055f;
}

namespace {
std::uint8_t quantize(float unit) {
    return static_cast<std::uint8_t>(std::lround(std::clamp(unit, 0.0f, 1.0f) * 255.0f));
}
} // namespace

std::uint8_t encodeSrgb8(float linear) {
    // NaN would survive clamp; it means a shading bug upstream, shown as black.
    if (!(linear > 0.0f))
        return 0;
    return quantize(linearToSrgb(linear));
}

float decodeSrgb8(std::uint8_t code) { return srgbToLinear(code / 255.0f); }

Image8 toSrgb8(const LinearImage& image) {
    Image8 out{image.width, image.height, std::vector<std::uint8_t>(image.rgba.size())};
    for (size_t i = 0; i < image.rgba.size(); i += 4) {
        for (size_t c = 0; c < 3; ++c)
            out.rgba[i + c] = encodeSrgb8(image.rgba[i + c]);
        out.rgba[i + 3] = std::isnan(image.rgba[i + 3]) ? 0 : quantize(image.rgba[i + 3]);
    }
    return out;
}

Result<std::vector<std::uint8_t>> readRegularFile(const std::filesystem::path& path,
                                                  std::uintmax_t maxBytes) {
    const std::string name = path.string();
    std::error_code error;
    const std::filesystem::file_status status = std::filesystem::status(path, error);
    if (status.type() == std::filesystem::file_type::not_found)
        return Error{name + ": cannot open (" + std::strerror(ENOENT) + ")"};
    if (status.type() != std::filesystem::file_type::regular)
        return Error{name + ": not a regular file" +
                     (error ? " (" + error.message() + ")" : std::string())};
    const std::uintmax_t size = std::filesystem::file_size(path, error);
    if (error)
        return Error{name + ": cannot read its size (" + error.message() + ")"};
    if (size > maxBytes)
        return Error{name + ": " + std::to_string(size) + " bytes, more than the " +
                     std::to_string(maxBytes) + " it may have"};
    std::ifstream in(path, std::ios::binary);
    if (!in)
        return Error{name + ": cannot open (" + std::strerror(errno) + ")"};
    std::vector<std::uint8_t> bytes(static_cast<size_t>(size));
    if (!in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(size)))
        return Error{name + ": cannot read"};
    return bytes;
}

namespace {

constexpr std::uint8_t kPngSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};

bool isPng(std::span<const std::uint8_t> bytes) {
    return bytes.size() >= 8 &&
           std::equal(std::begin(kPngSignature), std::end(kPngSignature), bytes.begin());
}

bool isJpeg(std::span<const std::uint8_t> bytes) {
    return bytes.size() >= 3 && bytes[0] == 0xff && bytes[1] == 0xd8 && bytes[2] == 0xff;
}

std::uint32_t bigEndian32(std::span<const std::uint8_t> bytes, std::size_t at) {
    return std::uint32_t{bytes[at]} << 24 | std::uint32_t{bytes[at + 1]} << 16 |
           std::uint32_t{bytes[at + 2]} << 8 | std::uint32_t{bytes[at + 3]};
}

// stb_image's reason for its last failure, which it may leave unset.
std::string stbReason() {
    const char* reason = stbi_failure_reason();
    return reason != nullptr && *reason != '\0' ? reason : "unknown reason";
}

std::string hex32(std::uint32_t value) {
    char text[11];
    std::snprintf(text, sizeof text, "0x%08x", value);
    return text;
}

// stb_image decodes a PNG without looking at its CRCs or its end: a file damaged in transfer
// would give a picture of garbage. Each chunk must lie inside the data with its CRC right, up
// to IEND. The glTF validator's codes name the failures.
Status checkPngChunks(std::span<const std::uint8_t> bytes, const std::string& what) {
    std::size_t at = 8;
    while (true) {
        if (bytes.size() - at < 12)
            return Error{what + ": PNG ends at byte " + std::to_string(bytes.size()) +
                         " before its IEND chunk (IMAGE_UNEXPECTED_EOS)"};
        const std::uint32_t length = bigEndian32(bytes, at);
        const std::string type(reinterpret_cast<const char*>(&bytes[at + 4]), 4);
        const bool printable = std::all_of(type.begin(), type.end(), [](char c) {
            return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z');
        });
        const std::string name = printable ? "chunk " + type : "a chunk";
        if (length > bytes.size() - at - 12)
            return Error{what + ": PNG " + name + " at byte " + std::to_string(at) + " of " +
                         std::to_string(length) + " bytes runs past the end of the data (" +
                         std::to_string(bytes.size()) + " bytes) (IMAGE_UNEXPECTED_EOS)"};
        const std::uint32_t stored = bigEndian32(bytes, at + 8 + length);
        const std::uint32_t computed = crc32(bytes.subspan(at + 4, std::size_t{length} + 4));
        if (stored != computed)
            return Error{what + ": PNG " + name + " at byte " + std::to_string(at) + ": CRC " +
                         hex32(stored) + " does not match its data's " + hex32(computed) +
                         " (IMAGE_DATA_INVALID)"};
        at += std::size_t{length} + 12;
        if (type == "IEND")
            return {};
    }
}

} // namespace

std::uint32_t crc32(std::span<const std::uint8_t> bytes) {
    static const auto table = [] {
        std::array<std::uint32_t, 256> t{};
        for (std::uint32_t n = 0; n < 256; ++n) {
            std::uint32_t c = n;
            for (int k = 0; k < 8; ++k)
                c = c & 1 ? 0xedb88320u ^ (c >> 1) : c >> 1;
            t[n] = c;
        }
        return t;
    }();
    std::uint32_t c = 0xffffffffu;
    for (const std::uint8_t b : bytes)
        c = table[(c ^ b) & 0xff] ^ (c >> 8);
    return c ^ 0xffffffffu;
}

const char* imageMimeType(std::span<const std::uint8_t> bytes) {
    return isPng(bytes) ? "image/png" : isJpeg(bytes) ? "image/jpeg" : nullptr;
}

Result<ImageSize> imageSize(std::span<const std::uint8_t> bytes, const std::string& what) {
    if (bytes.size() > static_cast<size_t>(INT32_MAX))
        return Error{what + ": image data of " + std::to_string(bytes.size()) +
                     " bytes is too large"};
    std::uint64_t width = 0, height = 0;
    // A PNG's size is the first thing in it, read here because stb_image says only "unknown
    // image type" of sides it will not decode: the signature, then IHDR's big-endian width
    // and height.
    constexpr std::uint8_t kIhdr[8] = {0, 0, 0, 13, 'I', 'H', 'D', 'R'};
    if (isPng(bytes) && bytes.size() >= 24 &&
        std::equal(std::begin(kIhdr), std::end(kIhdr), bytes.begin() + 8)) {
        width = bigEndian32(bytes, 16);
        height = bigEndian32(bytes, 20);
    } else {
        int w = 0, h = 0, channels = 0;
        if (!stbi_info_from_memory(bytes.data(), static_cast<int>(bytes.size()), &w, &h, &channels))
            return Error{what + ": cannot decode image (" + stbReason() + ")"};
        width = static_cast<std::uint64_t>(w);
        height = static_cast<std::uint64_t>(h);
    }
    const auto side = static_cast<std::uint64_t>(kMaxImageSide);
    if (width < 1 || height < 1 || width > side || height > side)
        return Error{what + ": a " + std::to_string(width) + "x" + std::to_string(height) +
                     " image; images may be 1 to " + std::to_string(kMaxImageSide) +
                     " pixels a side"};
    if (isPng(bytes))
        if (Status chunks = checkPngChunks(bytes, what); !chunks)
            return chunks.error();
    return ImageSize{static_cast<int>(width), static_cast<int>(height)};
}

Result<Image8> decodeImage(std::span<const std::uint8_t> bytes, const std::string& what) {
    if (Result<ImageSize> size = imageSize(bytes, what); !size)
        return size.error();
    int width = 0, height = 0, channels = 0;
    stbi_uc* pixels = stbi_load_from_memory(bytes.data(), static_cast<int>(bytes.size()), &width,
                                            &height, &channels, 4);
    if (!pixels)
        return Error{what + ": cannot decode image (" + stbReason() + ")"};
    // stb may decode a size other than the one its header gave.
    if (width > kMaxImageSide || height > kMaxImageSide) {
        stbi_image_free(pixels);
        return Error{what + ": decoded to more than " + std::to_string(kMaxImageSide) +
                     " pixels a side"};
    }
    Image8 image{
        width, height,
        std::vector<std::uint8_t>(pixels, pixels + static_cast<size_t>(width) * height * 4)};
    stbi_image_free(pixels);
    return image;
}

Result<Image8> readPng(const std::filesystem::path& path) {
    Result<std::vector<std::uint8_t>> bytes = readRegularFile(path, kMaxImageFileBytes);
    if (!bytes)
        return bytes.error();
    return decodeImage(*bytes, path.string());
}

std::vector<std::uint8_t> encodePng(const Image8& image) {
    std::vector<std::uint8_t> out;
    stbi_write_png_to_func(
        [](void* context, void* data, int size) {
            auto* bytes = static_cast<std::vector<std::uint8_t>*>(context);
            auto* begin = static_cast<std::uint8_t*>(data);
            bytes->insert(bytes->end(), begin, begin + size);
        },
        &out, image.width, image.height, 4, image.rgba.data(), image.width * 4);
    return out;
}

Status writeFileAtomically(const std::filesystem::path& path, std::span<const std::uint8_t> bytes) {
    const std::string target = path.string();
    std::string temporary = target + ".tmp-XXXXXX";
    const int fd = mkstemp(temporary.data());
    if (fd < 0)
        return Error{target + ": cannot create a file here (" + std::strerror(errno) + ")"};
    size_t written = 0;
    while (written < bytes.size()) {
        const ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
        if (n < 0) {
            const std::string reason = std::strerror(errno);
            ::close(fd);
            std::remove(temporary.c_str());
            return Error{target + ": write failed (" + reason + ")"};
        }
        written += static_cast<size_t>(n);
    }
    // mkstemp makes the file private; output files get the usual permissions.
    fchmod(fd, 0644);
    if (::close(fd) != 0 || std::rename(temporary.c_str(), target.c_str()) != 0) {
        const std::string reason = std::strerror(errno);
        std::remove(temporary.c_str());
        return Error{target + ": cannot write (" + reason + ")"};
    }
    return {};
}

Status writePng(const std::filesystem::path& path, const Image8& image) {
    const std::vector<std::uint8_t> png = encodePng(image);
    if (png.empty())
        return Error{path.string() + ": PNG encoding failed"};
    return writeFileAtomically(path, png);
}

} // namespace vitrum
