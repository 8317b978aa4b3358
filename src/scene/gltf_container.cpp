#include "scene/gltf_container.h"

#include "scene/gltf_refusal.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <system_error>

namespace vitrum::gltf {

namespace fs = std::filesystem;

namespace {

constexpr std::uint32_t glbMagic = 0x46546C67;  // "glTF"
constexpr std::uint32_t chunkJson = 0x4E4F534A; // "JSON"
constexpr std::uint32_t chunkBin = 0x004E4942;  // "BIN\0"
constexpr std::size_t glbHeaderBytes = 12;
constexpr std::size_t chunkHeaderBytes = 8;

std::uint32_t readU32(const std::uint8_t* p) {
    // GLB is little-endian whatever the host.
    return std::uint32_t{p[0]} | std::uint32_t{p[1]} << 8 | std::uint32_t{p[2]} << 16 |
           std::uint32_t{p[3]} << 24;
}

void appendU32(std::vector<std::uint8_t>& out, std::uint32_t v) {
    for (int shift = 0; shift < 32; shift += 8)
        out.push_back(static_cast<std::uint8_t>(v >> shift));
}

bool endsWithGlb(const std::string& name) {
    if (name.size() < 4)
        return false;
    std::string ext = name.substr(name.size() - 4);
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return ext == ".glb";
}

std::string chunkName(std::size_t index) { return "chunk " + std::to_string(index); }

Container splitGlb(std::span<const std::uint8_t> bytes) {
    const std::string glb = "GLB";
    if (bytes.size() < glbHeaderBytes)
        refuse(glb, "the file is " + std::to_string(bytes.size()) +
                        " bytes, shorter than the 12-byte header (GLB_UNEXPECTED_END_OF_HEADER)");
    if (readU32(bytes.data()) != glbMagic)
        refuse(glb, "magic is not \"glTF\" (GLB_INVALID_MAGIC)");
    const std::uint32_t version = readU32(bytes.data() + 4);
    if (version != 2)
        refuse(glb, "version " + std::to_string(version) + " is not 2 (GLB_INVALID_VERSION)");
    const std::uint64_t length = readU32(bytes.data() + 8);
    if (length > bytes.size())
        refuse(glb, "header length " + std::to_string(length) + " exceeds the file's " +
                        std::to_string(bytes.size()) +
                        " bytes: the file is truncated (GLB_LENGTH_MISMATCH)");
    if (length < bytes.size())
        refuse(glb, "header length " + std::to_string(length) + " but the file has " +
                        std::to_string(bytes.size()) + " bytes (GLB_LENGTH_MISMATCH)");

    Container c;
    c.binary = true;
    bool hasJson = false;
    bool unknownChunk1 = false;
    std::uint64_t offset = glbHeaderBytes;
    for (std::size_t index = 0; offset < length; ++index) {
        const std::uint64_t left = length - offset;
        if (left < chunkHeaderBytes)
            refuse(glb, chunkName(index) + " header is truncated: " + std::to_string(left) +
                            " bytes left of 8 (GLB_UNEXPECTED_END_OF_CHUNK_HEADER)");
        const std::uint64_t chunkLength = readU32(bytes.data() + offset);
        const std::uint32_t type = readU32(bytes.data() + offset + 4);
        if (chunkLength > left - chunkHeaderBytes)
            refuse(glb, chunkName(index) + " length " + std::to_string(chunkLength) +
                            " exceeds the " + std::to_string(left - chunkHeaderBytes) +
                            " bytes left in the file (GLB_CHUNK_TOO_BIG)");
        if (chunkLength % 4 != 0)
            refuse(glb, chunkName(index) + " length " + std::to_string(chunkLength) +
                            " is not a multiple of 4 (GLB_CHUNK_LENGTH_UNALIGNED)");
        const std::uint8_t* data = bytes.data() + offset + chunkHeaderBytes;
        if (index == 0 && type != chunkJson)
            refuse(glb, "the first chunk is not JSON (GLB_UNEXPECTED_FIRST_CHUNK)");
        if (type == chunkJson) {
            if (hasJson)
                refuse(glb, chunkName(index) + " is a second JSON chunk (GLB_DUPLICATE_CHUNK)");
            if (chunkLength == 0)
                refuse(glb, "the JSON chunk is empty (GLB_EMPTY_CHUNK)");
            hasJson = true;
            c.json = std::string_view(reinterpret_cast<const char*>(data), chunkLength);
        } else if (type == chunkBin) {
            if (c.hasBin)
                refuse(glb, chunkName(index) + " is a second BIN chunk (GLB_DUPLICATE_CHUNK)");
            if (index != 1)
                refuse(glb, "the BIN chunk is " + chunkName(index) +
                                ", not the one after JSON (GLB_UNEXPECTED_BIN_CHUNK)");
            c.hasBin = true;
            c.bin = bytes.subspan(offset + chunkHeaderBytes, chunkLength);
        } else if (index == 1) {
            unknownChunk1 = true;
        }
        offset += chunkHeaderBytes + chunkLength;
    }
    if (!hasJson)
        refuse(glb, "there is no JSON chunk (GLB_UNEXPECTED_END_OF_CHUNK_HEADER)");

    // BIN, when present, is chunk 1, so only a file with no BIN and other chunks is rewritten.
    if (unknownChunk1) {
        const auto jsonLength = static_cast<std::uint32_t>(c.json.size());
        appendU32(c.tinygltfGlb, glbMagic);
        appendU32(c.tinygltfGlb, 2);
        appendU32(c.tinygltfGlb,
                  static_cast<std::uint32_t>(glbHeaderBytes + chunkHeaderBytes) + jsonLength);
        appendU32(c.tinygltfGlb, jsonLength);
        appendU32(c.tinygltfGlb, chunkJson);
        c.tinygltfGlb.insert(c.tinygltfGlb.end(), c.json.begin(), c.json.end());
    }
    return c;
}

bool isBase64Char(char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '+' || c == '/';
}

// What tinygltf's urldecode does to a URI before asking for the file, so that the file checked
// here is the file it reads ('+' becomes a space, as in form encoding).
std::string percentDecode(const std::string& uri) {
    auto hexValue = [](char c) -> int {
        if (c >= '0' && c <= '9')
            return c - '0';
        if (c >= 'a' && c <= 'f')
            return c - 'a' + 10;
        if (c >= 'A' && c <= 'F')
            return c - 'A' + 10;
        return -1;
    };
    std::string out;
    for (std::size_t i = 0; i < uri.size(); ++i) {
        if (uri[i] == '+') {
            out += ' ';
        } else if (uri[i] == '%' && i + 2 < uri.size()) {
            const int hi = hexValue(uri[i + 1]);
            const int lo = hexValue(uri[i + 2]);
            out += static_cast<char>(((hi < 0 ? 0 : hi) << 4) | (lo < 0 ? 0 : lo));
            i += 2;
        } else {
            out += uri[i];
        }
    }
    return out;
}

// RFC 3986: scheme = ALPHA *( ALPHA / DIGIT / "+" / "-" / "." ) ":"; also catches "C:".
std::optional<std::string> uriScheme(const std::string& uri) {
    if (uri.empty() || !std::isalpha(static_cast<unsigned char>(uri[0])))
        return std::nullopt;
    for (std::size_t i = 1; i < uri.size(); ++i) {
        const char c = uri[i];
        if (c == ':')
            return uri.substr(0, i + 1);
        if (!std::isalnum(static_cast<unsigned char>(c)) && c != '+' && c != '-' && c != '.')
            return std::nullopt;
    }
    return std::nullopt;
}

bool isInside(const fs::path& folder, const fs::path& path) {
    auto [f, p] = std::mismatch(folder.begin(), folder.end(), path.begin(), path.end());
    // A trailing separator in `folder` shows up as one last empty element.
    return f == folder.end() || (std::next(f) == folder.end() && f->empty());
}

} // namespace

std::vector<std::uint8_t> readSceneFile(const fs::path& path) {
    std::error_code ec;
    const fs::file_status status = fs::status(path, ec);
    if (status.type() == fs::file_type::not_found)
        refuse("file", "not found");
    if (ec)
        refuse("file", "cannot be read (" + ec.message() + ")");
    if (status.type() != fs::file_type::regular)
        refuse("file", "not a regular file");
    const std::uintmax_t size = fs::file_size(path, ec);
    if (ec)
        refuse("file", "cannot be read (" + ec.message() + ")");
    if (size > maxFileBytes)
        refuse("file", std::to_string(size) + " bytes is more than the limit of 2 GiB");
    std::ifstream in(path, std::ios::binary);
    std::vector<std::uint8_t> bytes(size);
    if (!in || !in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(size)))
        refuse("file", std::string("cannot be read (") + std::strerror(errno) + ")");
    return bytes;
}

Container splitContainer(std::span<const std::uint8_t> bytes, const std::string& name) {
    if (bytes.size() >= 4 && readU32(bytes.data()) == glbMagic)
        return splitGlb(bytes);
    if (endsWithGlb(name))
        return splitGlb(bytes);
    std::size_t start = 0;
    if (bytes.size() >= 3 && bytes[0] == 0xEF && bytes[1] == 0xBB && bytes[2] == 0xBF)
        start = 3;
    while (start < bytes.size() && std::isspace(bytes[start]))
        ++start;
    if (start == bytes.size() || bytes[start] != '{')
        refuse("file", "not glTF: neither a JSON object nor binary glTF (GLB)");
    Container c;
    c.json = std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size());
    return c;
}

UriSandbox::UriSandbox(const fs::path& folder) {
    if (folder.empty())
        return;
    std::error_code ec;
    folder_ = fs::weakly_canonical(fs::absolute(folder, ec), ec);
    if (ec)
        folder_.clear();
}

std::optional<fs::path> UriSandbox::resolveFile(const fs::path& path, std::string* why) const {
    if (folder_.empty()) {
        *why = "no folder to read files from (the scene was loaded from memory)";
        return std::nullopt;
    }
    if (!path.is_absolute() || !isInside(folder_, path.lexically_normal())) {
        *why = "leaves the scene's folder";
        return std::nullopt;
    }
    std::error_code ec;
    const fs::path canonical = fs::weakly_canonical(path, ec);
    if (ec || !isInside(folder_, canonical)) {
        *why = "leaves the scene's folder through a symbolic link";
        return std::nullopt;
    }
    const fs::file_status status = fs::status(canonical, ec);
    if (status.type() == fs::file_type::not_found) {
        *why = "file not found";
        return std::nullopt;
    }
    if (ec || status.type() != fs::file_type::regular) {
        *why = "not a regular file";
        return std::nullopt;
    }
    return canonical;
}

std::optional<fs::path> UriSandbox::resolveUri(const std::string& uri, std::string* why) const {
    if (uri.empty()) {
        *why = "empty uri";
        return std::nullopt;
    }
    if (const auto scheme = uriScheme(uri)) {
        *why = "scheme " + quoted(*scheme) + " is not allowed (only relative paths and data:)";
        return std::nullopt;
    }
    const std::string decoded = percentDecode(uri);
    if (decoded.find('\0') != std::string::npos) {
        *why = "holds a NUL character";
        return std::nullopt;
    }
    if (decoded[0] == '/' || decoded[0] == '\\') {
        *why = "is an absolute path (only relative paths and data: are allowed)";
        return std::nullopt;
    }
    if (folder_.empty()) {
        *why = "no folder to read files from (the scene was loaded from memory)";
        return std::nullopt;
    }
    return resolveFile(folder_ / decoded, why);
}

std::optional<std::uint64_t> base64DecodedLength(std::string_view uri) {
    const std::size_t comma = uri.find(',');
    if (comma == std::string_view::npos)
        return std::nullopt;
    const std::string_view payload = uri.substr(comma + 1);
    std::size_t chars = 0;
    while (chars < payload.size() && isBase64Char(payload[chars]))
        ++chars;
    std::size_t padding = chars;
    while (padding < payload.size() && payload[padding] == '=')
        ++padding;
    if (padding != payload.size() || padding - chars > 2 || chars % 4 == 1)
        return std::nullopt;
    return std::uint64_t{chars} * 3 / 4;
}

std::optional<std::string> dataUriMediaType(std::string_view uri) {
    const std::string_view prefix = "data:";
    const std::string_view suffix = ";base64,";
    if (uri.substr(0, prefix.size()) != prefix)
        return std::nullopt;
    const std::size_t end = uri.find(suffix);
    if (end == std::string_view::npos || uri.find(',') < end)
        return std::nullopt;
    return std::string(uri.substr(prefix.size(), end - prefix.size()));
}

} // namespace vitrum::gltf
