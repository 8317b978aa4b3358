#include "vitrum/image.h"

#include <stb_image.h>
#include <stb_image_write.h>

#include <algorithm>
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

Result<Image8> decodeImage(std::span<const std::uint8_t> bytes, const std::string& what) {
    if (bytes.size() > static_cast<size_t>(INT32_MAX))
        return Error{what + ": image data of " + std::to_string(bytes.size()) +
                     " bytes is too large"};
    int width = 0, height = 0, channels = 0;
    stbi_uc* pixels = stbi_load_from_memory(bytes.data(), static_cast<int>(bytes.size()), &width,
                                            &height, &channels, 4);
    if (!pixels)
        return Error{what + ": cannot decode image (" + stbi_failure_reason() + ")"};
    Image8 image{
        width, height,
        std::vector<std::uint8_t>(pixels, pixels + static_cast<size_t>(width) * height * 4)};
    stbi_image_free(pixels);
    return image;
}

Result<Image8> readPng(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in)
        return Error{path.string() + ": cannot open (" + std::strerror(errno) + ")"};
    std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                    std::istreambuf_iterator<char>());
    return decodeImage(bytes, path.string());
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
