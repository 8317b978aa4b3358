// Writes a Scene as one binary glTF 2.0 file. The JSON is built directly (not through
// tinygltf's writer) so that every field the Khronos validator checks is under our control:
// accessor bounds, aligned buffer views, TRS transforms and the material extensions.
#include "vitrum/scene_io.h"

#include "vitrum/image.h"

#define GLM_ENABLE_EXPERIMENTAL
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <glm/gtx/matrix_decompose.hpp>
#include <nlohmann/json.hpp>

#include <cstring>

namespace vitrum {
namespace {

using nlohmann::json;

constexpr int kFloat = 5126;
constexpr int kUnsignedInt = 5125;
constexpr int kArrayBuffer = 34962;
constexpr int kElementArrayBuffer = 34963;

class GlbWriter {
public:
    explicit GlbWriter(const Scene& scene) : scene_(scene) {}

    std::vector<std::uint8_t> write() {
        doc_["asset"] = {{"version", "2.0"}, {"generator", "vitrum"}};
        writeImagesAndTextures();
        writeMaterials();
        writeMeshes();
        writeNodes();
        std::vector<std::string> used{"KHR_materials_transmission", "KHR_materials_volume",
                                      "KHR_materials_ior", "KHR_materials_unlit"};
        if (!scene_.lights.empty())
            used.push_back("KHR_lights_punctual");
        doc_["extensionsUsed"] = used;
        doc_["buffers"] = json::array({{{"byteLength", bin_.size()}}});
        return pack();
    }

private:
    // Appends bytes to the binary chunk, 4-byte aligned, and returns a new buffer view.
    int bufferView(const void* data, size_t size, int target) {
        while (bin_.size() % 4 != 0)
            bin_.push_back(0);
        json view = {{"buffer", 0}, {"byteOffset", bin_.size()}, {"byteLength", size}};
        if (target)
            view["target"] = target;
        const auto* bytes = static_cast<const std::uint8_t*>(data);
        bin_.insert(bin_.end(), bytes, bytes + size);
        doc_["bufferViews"].push_back(view);
        return static_cast<int>(doc_["bufferViews"].size()) - 1;
    }

    int accessor(const std::vector<float>& values, int components, const char* type,
                 bool withBounds) {
        json a = {
            {"bufferView", bufferView(values.data(), values.size() * sizeof(float), kArrayBuffer)},
            {"componentType", kFloat},
            {"count", values.size() / components},
            {"type", type}};
        if (withBounds) {
            std::vector<float> lo(components, std::numeric_limits<float>::max());
            std::vector<float> hi(components, -std::numeric_limits<float>::max());
            for (size_t i = 0; i < values.size(); ++i) {
                lo[i % components] = std::min(lo[i % components], values[i]);
                hi[i % components] = std::max(hi[i % components], values[i]);
            }
            a["min"] = lo;
            a["max"] = hi;
        }
        doc_["accessors"].push_back(a);
        return static_cast<int>(doc_["accessors"].size()) - 1;
    }

    void writeImagesAndTextures() {
        for (const TextureImage& image : scene_.images) {
            const std::vector<std::uint8_t> png =
                encodePng(Image8{image.width, image.height, image.rgba});
            doc_["images"].push_back({{"name", image.name},
                                      {"mimeType", "image/png"},
                                      {"bufferView", bufferView(png.data(), png.size(), 0)}});
        }
        for (const Texture& texture : scene_.textures) {
            const Sampler& s = texture.sampler;
            doc_["samplers"].push_back({{"magFilter", s.magFilter},
                                        {"minFilter", s.minFilter},
                                        {"wrapS", s.wrapS},
                                        {"wrapT", s.wrapT}});
            doc_["textures"].push_back(
                {{"source", texture.image}, {"sampler", doc_["samplers"].size() - 1}});
        }
    }

    void writeMaterials() {
        for (const Material& m : scene_.materials) {
            json pbr = {{"baseColorFactor",
                         {m.baseColorFactor.r, m.baseColorFactor.g, m.baseColorFactor.b,
                          m.baseColorFactor.a}},
                        {"metallicFactor", m.metallic},
                        {"roughnessFactor", m.roughness}};
            if (m.baseColorTexture >= 0)
                pbr["baseColorTexture"] = {{"index", m.baseColorTexture}};
            json material = {{"name", m.name}, {"pbrMetallicRoughness", pbr}};
            if (m.emissiveFactor != glm::vec3(0.0f))
                material["emissiveFactor"] = {m.emissiveFactor.r, m.emissiveFactor.g,
                                              m.emissiveFactor.b};
            if (m.emissiveTexture >= 0)
                material["emissiveTexture"] = {{"index", m.emissiveTexture}};
            if (m.occlusionTexture >= 0)
                material["occlusionTexture"] = {{"index", m.occlusionTexture}};
            if (m.doubleSided)
                material["doubleSided"] = true;
            json extensions = json::object();
            if (m.kind == MaterialKind::Unlit)
                extensions["KHR_materials_unlit"] = json::object();
            if (m.transmission > 0.0f)
                extensions["KHR_materials_transmission"] = {{"transmissionFactor", m.transmission}};
            if (m.thickness > 0.0f)
                extensions["KHR_materials_volume"] = {{"thicknessFactor", m.thickness}};
            if (m.kind == MaterialKind::Glass)
                extensions["KHR_materials_ior"] = {{"ior", m.ior}};
            if (!extensions.empty())
                material["extensions"] = extensions;
            if (!m.layers.empty())
                material["extras"] = {{"vitrum", {{"layers", m.layers}}}};
            doc_["materials"].push_back(material);
        }
    }

    void writeMeshes() {
        for (const Mesh& mesh : scene_.meshes) {
            json primitives = json::array();
            for (const Primitive& p : mesh.primitives) {
                std::vector<float> positions, normals, uvs, colours;
                bool coloured = false;
                for (const Vertex& v : p.vertices) {
                    positions.insert(positions.end(), {v.position.x, v.position.y, v.position.z});
                    normals.insert(normals.end(), {v.normal.x, v.normal.y, v.normal.z});
                    uvs.insert(uvs.end(), {v.uv.x, v.uv.y});
                    colours.insert(colours.end(), {v.color.r, v.color.g, v.color.b, v.color.a});
                    coloured |= v.color != glm::vec4(1.0f);
                }
                json attributes = {{"POSITION", accessor(positions, 3, "VEC3", true)},
                                   {"NORMAL", accessor(normals, 3, "VEC3", false)},
                                   {"TEXCOORD_0", accessor(uvs, 2, "VEC2", false)}};
                if (coloured)
                    attributes["COLOR_0"] = accessor(colours, 4, "VEC4", false);
                doc_["accessors"].push_back(
                    {{"bufferView",
                      bufferView(p.indices.data(), p.indices.size() * 4, kElementArrayBuffer)},
                     {"componentType", kUnsignedInt},
                     {"count", p.indices.size()},
                     {"type", "SCALAR"}});
                primitives.push_back({{"attributes", attributes},
                                      {"indices", doc_["accessors"].size() - 1},
                                      {"material", p.material},
                                      {"mode", 4}});
            }
            doc_["meshes"].push_back({{"name", mesh.name}, {"primitives", primitives}});
        }
    }

    // Nodes carry TRS (the validator refuses matrices it cannot decompose).
    json node(const std::string& name, const glm::mat4& world) {
        glm::vec3 scale(1.0f), translation(0.0f), skew(0.0f);
        glm::vec4 perspective(0.0f, 0.0f, 0.0f, 1.0f);
        glm::quat rotation(1.0f, 0.0f, 0.0f, 0.0f);
        glm::decompose(world, scale, rotation, translation, skew, perspective);
        rotation = glm::normalize(rotation);
        json n = {{"name", name}};
        if (translation != glm::vec3(0.0f))
            n["translation"] = {translation.x, translation.y, translation.z};
        if (rotation != glm::quat(1.0f, 0.0f, 0.0f, 0.0f))
            n["rotation"] = {rotation.x, rotation.y, rotation.z, rotation.w};
        if (glm::any(glm::greaterThan(glm::abs(scale - glm::vec3(1.0f)), glm::vec3(1e-6f))))
            n["scale"] = {scale.x, scale.y, scale.z};
        return n;
    }

    void writeNodes() {
        json roots = json::array();
        auto add = [&](json n) {
            doc_["nodes"].push_back(std::move(n));
            roots.push_back(doc_["nodes"].size() - 1);
        };
        for (const Instance& instance : scene_.instances) {
            json n = node(instance.name, instance.world);
            n["mesh"] = instance.mesh;
            const PortalSettings& portal = instance.portalSettings;
            if (portal.resolution)
                n["extras"]["vitrum"]["resolution"] = *portal.resolution;
            if (portal.refraction)
                n["extras"]["vitrum"]["refraction"] = toString(*portal.refraction);
            if (portal.range)
                n["extras"]["vitrum"]["range"] = *portal.range;
            add(n);
        }
        for (const Camera& camera : scene_.cameras) {
            json perspective = {{"yfov", camera.yfov}, {"znear", camera.znear}};
            if (camera.zfar)
                perspective["zfar"] = *camera.zfar;
            if (camera.aspectRatio)
                perspective["aspectRatio"] = *camera.aspectRatio;
            doc_["cameras"].push_back(
                {{"name", camera.name}, {"type", "perspective"}, {"perspective", perspective}});
            json n = node(camera.name, camera.world);
            n["camera"] = doc_["cameras"].size() - 1;
            add(n);
        }
        json lights = json::array();
        for (const Light& light : scene_.lights) {
            json l = {{"name", light.name},
                      {"color", {light.color.r, light.color.g, light.color.b}},
                      {"intensity", light.intensity}};
            l["type"] = light.type == LightType::Directional ? "directional"
                        : light.type == LightType::Point     ? "point"
                                                             : "spot";
            if (light.range)
                l["range"] = *light.range;
            if (light.type == LightType::Spot)
                l["spot"] = {{"innerConeAngle", light.innerConeAngle},
                             {"outerConeAngle", light.outerConeAngle}};
            lights.push_back(l);
            // The light shines down its node's -Z.
            glm::vec3 up(0.0f, 1.0f, 0.0f);
            if (std::abs(glm::dot(up, light.direction)) > 0.99f)
                up = glm::vec3(1.0f, 0.0f, 0.0f);
            const glm::mat4 world =
                glm::inverse(glm::lookAt(light.position, light.position + light.direction, up));
            json n = node(light.name, world);
            n["extensions"] = {{"KHR_lights_punctual", {{"light", lights.size() - 1}}}};
            add(n);
        }
        if (!lights.empty())
            doc_["extensions"] = {{"KHR_lights_punctual", {{"lights", lights}}}};
        const SceneSettings& s = scene_.settings;
        json settings = {{"background", {s.background.r, s.background.g, s.background.b}},
                         {"ambient", {s.ambient.r, s.ambient.g, s.ambient.b}},
                         {"fresnel", s.fresnel == FresnelMode::None ? "none" : "schlick"}};
        doc_["scenes"] = json::array({{{"nodes", roots}, {"extras", {{"vitrum", settings}}}}});
        doc_["scene"] = 0;
    }

    // GLB container: 12-byte header, JSON chunk padded with spaces, BIN chunk padded with 0.
    std::vector<std::uint8_t> pack() {
        std::string text = doc_.dump();
        while (text.size() % 4 != 0)
            text.push_back(' ');
        while (bin_.size() % 4 != 0)
            bin_.push_back(0);
        std::vector<std::uint8_t> out;
        auto u32 = [&](std::uint32_t v) {
            for (int i = 0; i < 4; ++i)
                out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
        };
        const auto total = static_cast<std::uint32_t>(12 + 8 + text.size() + 8 + bin_.size());
        u32(0x46546C67); // "glTF"
        u32(2);
        u32(total);
        u32(static_cast<std::uint32_t>(text.size()));
        u32(0x4E4F534A); // "JSON"
        out.insert(out.end(), text.begin(), text.end());
        u32(static_cast<std::uint32_t>(bin_.size()));
        u32(0x004E4942); // "BIN\0"
        out.insert(out.end(), bin_.begin(), bin_.end());
        return out;
    }

    const Scene& scene_;
    json doc_ = json::object();
    std::vector<std::uint8_t> bin_;
};

} // namespace

Status saveSceneGlb(const Scene& scene, const std::filesystem::path& path) {
    return writeFileAtomically(path, GlbWriter(scene).write());
}

} // namespace vitrum
