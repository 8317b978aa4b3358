// Small glTF files made in code for the loader's tests: a JSON document that tests edit freely,
// and the bytes of buffers[0], added to one bufferView and accessor at a time.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

namespace vitrum::test {

inline std::string base64(std::string_view bytes) {
    static const char* alphabet =
        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (std::size_t i = 0; i < bytes.size(); i += 3) {
        std::uint32_t group = static_cast<std::uint8_t>(bytes[i]) << 16;
        if (i + 1 < bytes.size())
            group |= static_cast<std::uint8_t>(bytes[i + 1]) << 8;
        if (i + 2 < bytes.size())
            group |= static_cast<std::uint8_t>(bytes[i + 2]);
        out += alphabet[group >> 18 & 63];
        out += alphabet[group >> 12 & 63];
        out += i + 1 < bytes.size() ? alphabet[group >> 6 & 63] : '=';
        out += i + 2 < bytes.size() ? alphabet[group & 63] : '=';
    }
    return out;
}

template <class T> std::string bytesOf(const std::vector<T>& values) {
    std::string out(values.size() * sizeof(T), '\0');
    if (!values.empty())
        std::memcpy(out.data(), values.data(), out.size());
    return out;
}

constexpr int kUnsignedByte = 5121;
constexpr int kUnsignedShort = 5123;
constexpr int kUnsignedInt = 5125;
constexpr int kFloat = 5126;

class GltfBuilder {
public:
    nlohmann::json doc;
    std::string bin; // buffers[0]

    GltfBuilder() {
        doc["asset"] = {{"version", "2.0"}};
        doc["scene"] = 0;
        doc["scenes"] = nlohmann::json::array({{{"nodes", nlohmann::json::array()}}});
    }

    // Appends `bytes` to buffers[0] (4-byte aligned) as a new bufferView; returns its index.
    int addView(std::string_view bytes, int byteStride = 0) {
        while (bin.size() % 4 != 0)
            bin += '\0';
        nlohmann::json view = {
            {"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", bytes.size()}};
        if (byteStride != 0)
            view["byteStride"] = byteStride;
        bin += bytes;
        return push("bufferViews", view);
    }

    int addAccessor(std::string_view bytes, int componentType, const char* type, std::size_t count,
                    bool normalized = false) {
        nlohmann::json accessor = {{"bufferView", addView(bytes)},
                                   {"componentType", componentType},
                                   {"type", type},
                                   {"count", count}};
        if (normalized)
            accessor["normalized"] = true;
        return push("accessors", accessor);
    }

    int addFloats(const std::vector<float>& values, const char* type, std::size_t perElement) {
        return addAccessor(bytesOf(values), kFloat, type, values.size() / perElement);
    }

    // A mesh of one primitive; `indices` -1 for none, `material` -1 for none.
    int addMesh(int positions, int indices = -1, int material = -1, int mode = 4,
                const std::string& name = {}) {
        nlohmann::json primitive = {{"attributes", {{"POSITION", positions}}}, {"mode", mode}};
        if (indices != -1)
            primitive["indices"] = indices;
        if (material != -1)
            primitive["material"] = material;
        nlohmann::json mesh = {{"primitives", nlohmann::json::array({primitive})}};
        if (!name.empty())
            mesh["name"] = name;
        return push("meshes", mesh);
    }

    // A triangle in the XY plane facing +Z: (0,0,0), (1,0,0), (0,1,0).
    int addTriangleMesh(int material = -1) {
        return addMesh(addFloats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3", 3), -1, material);
    }

    // A closed tetrahedron, its faces wound outwards: corners at the origin and 1 m along
    // each axis. A glass volume needs a closed mesh.
    int addTetrahedronMesh(int material = -1) {
        const int positions = addFloats({0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1}, "VEC3", 3);
        const std::vector<std::uint16_t> faces = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
        return addMesh(positions, addAccessor(bytesOf(faces), 5123, "SCALAR", faces.size()),
                       material);
    }

    int addNode(const nlohmann::json& node, bool root = true) {
        const int index = push("nodes", node);
        if (root)
            doc["scenes"][0]["nodes"].push_back(index);
        return index;
    }

    int push(const char* array, const nlohmann::json& value) {
        doc[array].push_back(value);
        return static_cast<int>(doc[array].size()) - 1;
    }

    // The document with buffers[0] set to `uri` (a data: URI of the bytes when empty).
    nlohmann::json withBuffer(const std::string& uri = {}) const {
        nlohmann::json out = doc;
        if (!bin.empty() || !uri.empty())
            out["buffers"] = nlohmann::json::array(
                {{{"byteLength", bin.size()},
                  {"uri",
                   uri.empty() ? "data:application/octet-stream;base64," + base64(bin) : uri}}});
        return out;
    }

    std::string gltf() const { return withBuffer().dump(); }

    // Binary glTF with buffers[0] in the BIN chunk.
    std::string glb() const {
        nlohmann::json out = doc;
        if (!bin.empty())
            out["buffers"] = nlohmann::json::array({{{"byteLength", bin.size()}}});
        return makeGlb(out.dump(), bin);
    }

    static std::string makeGlb(std::string json, std::string binChunk) {
        while (json.size() % 4 != 0)
            json += ' ';
        while (binChunk.size() % 4 != 0)
            binChunk += '\0';
        std::string out;
        auto u32 = [&out](std::uint32_t v) {
            for (int shift = 0; shift < 32; shift += 8)
                out += static_cast<char>(v >> shift & 0xff);
        };
        const std::size_t length =
            12 + 8 + json.size() + (binChunk.empty() ? 0 : 8 + binChunk.size());
        u32(0x46546C67);
        u32(2);
        u32(static_cast<std::uint32_t>(length));
        u32(static_cast<std::uint32_t>(json.size()));
        u32(0x4E4F534A);
        out += json;
        if (!binChunk.empty()) {
            u32(static_cast<std::uint32_t>(binChunk.size()));
            u32(0x004E4942);
            out += binChunk;
        }
        return out;
    }
};

} // namespace vitrum::test
