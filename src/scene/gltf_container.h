// What a glTF file is, checked before any parser sees it: its container (JSON text, or GLB
// chunks by the Khronos glTF-Validator's GLB_* rules), and where its URIs may lead. Refusals are
// thrown as gltf::Refusal (gltf_refusal.h).
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace vitrum::gltf {

// Files, buffers and images larger than this are refused (2 GiB; tinygltf takes 32-bit sizes).
constexpr std::uint64_t maxFileBytes = std::uint64_t{2} << 30;

// Reads a whole regular file of at most maxFileBytes; refusals name the object "file".
std::vector<std::uint8_t> readSceneFile(const std::filesystem::path& path);

// The parts of a .gltf or a .glb; the views point into the bytes given to splitContainer.
struct Container {
    bool binary = false;
    std::string_view json;
    bool hasBin = false;
    std::span<const std::uint8_t> bin; // the GLB BIN chunk
    // tinygltf 2.7 reads only "JSON chunk, then BIN chunk or nothing": a valid GLB with other
    // chunks is rewritten into that form here; empty when the original bytes already are.
    std::vector<std::uint8_t> tinygltfGlb;
};

// Treats the bytes as GLB when they start with its magic or when `name` ends in ".glb", and
// as JSON text when they start with '{' (after white space); anything else is refused.
Container splitContainer(std::span<const std::uint8_t> bytes, const std::string& name);

// Resolves URIs relative to one folder and reads only regular files inside it.
class UriSandbox {
public:
    // An empty folder lets no file be read (scenes loaded from memory without a folder).
    explicit UriSandbox(const std::filesystem::path& folder);

    // The canonical path of the regular file inside the folder that an absolute `path` names
    // (after resolving symbolic links), or nullopt with the reason in `why`.
    std::optional<std::filesystem::path> resolveFile(const std::filesystem::path& path,
                                                     std::string* why) const;

    // The same for a non-data URI of the file: refuses schemes, absolute paths, and relative
    // paths that leave the folder, lexically or through symbolic links.
    std::optional<std::filesystem::path> resolveUri(const std::string& uri, std::string* why) const;

    const std::filesystem::path& folder() const { return folder_; }

private:
    std::filesystem::path folder_; // canonical and absolute, or empty
};

// The decoded length of a base64 data URI's payload (everything after the first ','), or
// nullopt when the payload is not base64 of the form tinygltf decodes.
std::optional<std::uint64_t> base64DecodedLength(std::string_view uri);

// The media type of a "data:TYPE;base64," URI, or nullopt when it is not of that form.
std::optional<std::string> dataUriMediaType(std::string_view uri);

} // namespace vitrum::gltf
