// glTF 2.0 to vitrum::Scene by ../shared/SCENES.md. tinygltf 2.7 parses; it does not validate,
// so the file is checked before it parses (gltf_container, checkBeforeParsing) and the parsed
// model before any data is read through it (checkModel). tinygltf reads files only through the
// callbacks here, which keep to the scene's folder, and never decodes an image.
//
// Choices this file makes where SCENES.md leaves them open:
// - Points and lines are refused (gltf_validate.cpp), as are sparse accessors and orthographic
//   cameras.
// - A primitive without NORMAL gets flat normals (as glTF says): its triangles stop sharing
//   vertices.
// - A primitive without a material gets Scene::materials' "default", a lit white material
//   appended once after the file's own.
// - Cameras, lights and instances are named after their node, or "nodes[i]" when it has none.
// - extras.vitrum.bounds is an axis-aligned box in world space; several boxes of one cell are
//   joined. When the scene names cells, instances outside all of them go to a cell named "".
// - extras.vitrum.resolution and .refraction (Instance::portalSettings) apply to the portals of
//   the node's own mesh, not its children's, and are refused on a node without a mesh.
#include "vitrum/scene_io.h"

#include "scene/gltf_container.h"
#include "scene/gltf_refusal.h"
#include "scene/gltf_validate.h"
#include "vitrum/image.h"
#include "vitrum/layers.h"
#include "vitrum/limits.h"

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <array>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <new>

namespace vitrum {

namespace {

using gltf::objectName;
using gltf::quoted;
using gltf::refuse;
using nlohmann::json;
namespace fs = std::filesystem;

// What all of a file's images and meshes may make the loader allocate is LoadLimits'
// (scene_io.h); each image's side, the image room's (imageSize, decodeImage).

// A limit as set: whole MiB as such, anything else in bytes.
std::string mebibytes(std::uint64_t bytes) {
    constexpr std::uint64_t kMiB = std::uint64_t{1} << 20;
    return bytes >= kMiB && bytes % kMiB == 0 ? std::to_string(bytes / kMiB) + " MiB"
                                              : std::to_string(bytes) + " bytes";
}
// extras.vitrum.resolution: GL 4.5 guarantees textures of kMaxImageSide a side, no more.
constexpr int maxPortalResolution = kMaxImageSide;

// ---- What tinygltf may read ----

bool fileExists(const std::string& path, void* sandbox) {
    std::string why;
    return static_cast<const gltf::UriSandbox*>(sandbox)->resolveFile(path, &why).has_value();
}

// No "~" or environment expansion: paths stay what the file says, under the folder.
std::string expandFilePath(const std::string& path, void*) { return path; }

bool readWholeFile(std::vector<unsigned char>* out, std::string* err, const std::string& path,
                   void* sandbox) {
    std::string why;
    const auto file = static_cast<const gltf::UriSandbox*>(sandbox)->resolveFile(path, &why);
    if (!file) {
        *err = why;
        return false;
    }
    std::error_code ec;
    const std::uintmax_t size = fs::file_size(*file, ec);
    if (ec || size > gltf::maxFileBytes) {
        *err = ec ? ec.message() : "larger than 2 GiB";
        return false;
    }
    std::ifstream in(*file, std::ios::binary);
    out->resize(size);
    if (!in.read(reinterpret_cast<char*>(out->data()), static_cast<std::streamsize>(size))) {
        *err = "cannot be read";
        return false;
    }
    return true;
}

bool refuseWriting(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
    *err = "the loader writes no files";
    return false;
}

// tinygltf 2.7 calls this for an image with a bufferView with a pointer it formed without
// checking the view, so those bytes are never touched here: they are decoded once checkModel
// has checked the view. For an image with a uri the bytes are the file or the data: payload,
// kept to be decoded later.
bool keepImageBytes(tinygltf::Image* image, int, std::string*, std::string*, int, int,
                    const unsigned char* bytes, int size, void*) {
    if (image->bufferView == -1 && bytes != nullptr && size > 0)
        image->image.assign(bytes, bytes + size);
    return true;
}

std::string firstLine(const std::string& text) {
    std::string line = text.substr(0, text.find('\n'));
    for (char& c : line)
        if (static_cast<unsigned char>(c) < 0x20)
            c = ' ';
    return line.empty() ? "failed without a message" : line;
}

// nlohmann's messages start with "[json.exception.parse_error.101] ", no use to a reader.
std::string withoutJsonPrefix(const std::string& what) {
    const std::size_t end = what.find("] ");
    return firstLine(what.rfind("[json.exception.", 0) == 0 && end != std::string::npos
                         ? what.substr(end + 2)
                         : what);
}

// ---- Raw JSON access (extras and the KHR extensions) ----

const json* member(const json* object, const char* key) {
    if (object == nullptr || !object->is_object())
        return nullptr;
    const auto it = object->find(key);
    return it == object->end() ? nullptr : &*it;
}

const json* element(const json* array, std::size_t index) {
    return array != nullptr && array->is_array() && index < array->size() ? &(*array)[index]
                                                                          : nullptr;
}

std::optional<double> number(const json* value) {
    if (value == nullptr || !value->is_number())
        return std::nullopt;
    return value->get<double>();
}

bool isFloat(double v) { return std::isfinite(static_cast<float>(v)); }

// A number in [lo, hi] (default when absent); refuses anything else naming `what`.
float numberIn(const std::string& object, const json* parent, const char* key, double lo, double hi,
               double fallback, const std::string& what) {
    const json* value = member(parent, key);
    if (value == nullptr)
        return static_cast<float>(fallback);
    const auto v = number(value);
    if (!v || !isFloat(*v) || *v < lo || *v > hi)
        refuse(object,
               what + " must be a number in [" + formatNumber(lo) + ", " + formatNumber(hi) + "]");
    return static_cast<float>(*v);
}

std::optional<glm::vec3> vec3Of(const json* value) {
    if (value == nullptr || !value->is_array() || value->size() != 3)
        return std::nullopt;
    glm::vec3 v;
    for (int i = 0; i < 3; ++i) {
        const auto x = number(&(*value)[static_cast<std::size_t>(i)]);
        if (!x || !isFloat(*x))
            return std::nullopt;
        v[i] = static_cast<float>(*x);
    }
    return v;
}

// The extras.vitrum object of a glTF object, or nullptr.
const json* vitrumExtras(const std::string& object, const json* gltfObject) {
    const json* vitrum = member(member(gltfObject, "extras"), "vitrum");
    if (vitrum != nullptr && !vitrum->is_object())
        refuse(object, "extras.vitrum must be an object");
    return vitrum;
}

// ---- Accessor data (every range checked by checkModel) ----

struct AccessorView {
    const std::uint8_t* base = nullptr;
    std::size_t stride = 0;
    std::size_t count = 0;
    int componentType = 0;
    int componentSize = 0;
    std::string object;

    // checkModel lets attributes be only float, or normalized unsigned bytes or shorts.
    float component(std::size_t i, int c) const {
        const std::uint8_t* p = base + i * stride + static_cast<std::size_t>(c * componentSize);
        if (componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE)
            return *p / 255.0f;
        if (componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT) {
            std::uint16_t s;
            std::memcpy(&s, p, 2);
            return s / 65535.0f;
        }
        float f;
        std::memcpy(&f, p, 4);
        return f;
    }

    std::uint32_t index(std::size_t i) const {
        const std::uint8_t* p = base + i * stride;
        if (componentSize == 1)
            return *p;
        if (componentSize == 2) {
            std::uint16_t s;
            std::memcpy(&s, p, 2);
            return s;
        }
        std::uint32_t u;
        std::memcpy(&u, p, 4);
        return u;
    }

    template <int N> glm::vec<N, float> vec(std::size_t i) const {
        glm::vec<N, float> v;
        for (int c = 0; c < N; ++c) {
            v[c] = component(i, c);
            if (!std::isfinite(v[c]))
                refuse(object, "element " + std::to_string(i) +
                                   " is not a finite number (ACCESSOR_INVALID_FLOAT)");
        }
        return v;
    }
};

AccessorView accessorView(const tinygltf::Model& model, int index) {
    const tinygltf::Accessor& a = model.accessors[static_cast<std::size_t>(index)];
    const tinygltf::BufferView& v = model.bufferViews[static_cast<std::size_t>(a.bufferView)];
    AccessorView view;
    view.componentSize = gltf::componentBytes(a.componentType);
    view.base =
        model.buffers[static_cast<std::size_t>(v.buffer)].data.data() + v.byteOffset + a.byteOffset;
    const int components = a.type == TINYGLTF_TYPE_SCALAR ? 1
                           : a.type == TINYGLTF_TYPE_VEC2 ? 2
                           : a.type == TINYGLTF_TYPE_VEC3 ? 3
                                                          : 4;
    view.stride = v.byteStride != 0 ? v.byteStride
                                    : static_cast<std::size_t>(view.componentSize * components);
    view.count = a.count;
    view.componentType = a.componentType;
    view.object = objectName("accessors", static_cast<std::size_t>(index), a.name);
    return view;
}

// ---- The builder ----

struct NodeExtras {
    std::optional<std::string> cell;
    std::optional<Bounds> bounds;
    std::optional<std::array<std::string, 2>> portalCells;
    PortalSettings portalSettings;
    int light = -1;
};

struct PortalNode {
    int node;
    glm::mat4 world;
    std::array<std::string, 2> cells;
};

class SceneBuilder {
public:
    SceneBuilder(const tinygltf::Model& model, const json& root, const LoadLimits& limits,
                 Scene& scene)
        : model_(model), root_(root), scene_(scene), limits_(limits) {}

    void build() {
        buildImagesAndTextures();
        buildMaterials();
        buildLights();
        for (std::size_t i = 0; i < model_.meshes.size(); ++i)
            meshes_.push_back(buildMesh(i));
        readNodeExtras();
        const int sceneIndex = model_.defaultScene != -1 ? model_.defaultScene
                               : model_.scenes.empty()   ? -1
                                                         : 0;
        readSettings(sceneIndex);
        if (sceneIndex != -1)
            for (int root : model_.scenes[static_cast<std::size_t>(sceneIndex)].nodes)
                visit(root);
        assignCells();
        for (const PortalNode& portal : portalNodes_)
            scene_.cellPortals.push_back(buildCellPortal(portal));
    }

private:
    std::string nodeName(std::size_t i) const {
        const std::string& name = model_.nodes[i].name;
        return name.empty() ? "nodes[" + std::to_string(i) + "]" : name;
    }

    // The encoded bytes of images[i], checked: its format matches its mimeType and its
    // header passes the image room's rules (imageSize).
    std::span<const std::uint8_t> encodedImage(std::size_t i, ImageSize& size) const {
        const tinygltf::Image& image = model_.images[i];
        const std::string object = objectName("images", i, image.name);
        std::span<const std::uint8_t> data(image.image);
        if (image.bufferView != -1) {
            const tinygltf::BufferView& v =
                model_.bufferViews[static_cast<std::size_t>(image.bufferView)];
            data = std::span(model_.buffers[static_cast<std::size_t>(v.buffer)].data)
                       .subspan(v.byteOffset, v.byteLength);
        }
        if (data.size() > static_cast<std::size_t>(INT_MAX))
            refuse(object, "more than 2 GiB of encoded image");
        // tinygltf gives a data URI's media type as the image's mimeType too.
        if (const char* format = imageMimeType(data);
            format != nullptr && !image.mimeType.empty() && image.mimeType != format)
            refuse(object, "mimeType " + quoted(image.mimeType) + " but the data is " +
                               quoted(format) + " (IMAGE_MIME_TYPE_INVALID)");
        Result<ImageSize> header = imageSize(data, object);
        if (!header)
            refuseImage(i, header.error());
        size = *header;
        return data;
    }

    // The image room's error about images[i] as the loader's refusal: its messages start with
    // the name they were given, here the object's.
    [[noreturn]] void refuseImage(std::size_t i, const Error& error) const {
        const std::string object = objectName("images", i, model_.images[i].name);
        refuse(object, error.message.substr(object.size() + 2));
    }

    void buildImagesAndTextures() {
        // Every header first: what all images decode to is refused before any is decoded.
        std::vector<std::span<const std::uint8_t>> encoded;
        std::uint64_t decodedBytes = 0;
        for (std::size_t i = 0; i < model_.images.size(); ++i) {
            ImageSize size;
            encoded.push_back(encodedImage(i, size));
            decodedBytes += 4 * static_cast<std::uint64_t>(size.width) *
                            static_cast<std::uint64_t>(size.height);
            if (decodedBytes > limits_.imageBytes)
                refuse(objectName("images", i, model_.images[i].name),
                       "the images decode to more than " + mebibytes(limits_.imageBytes) +
                           " (LoadLimits::imageBytes; vitrum --max-image-mib)");
        }
        for (std::size_t i = 0; i < model_.images.size(); ++i) {
            const tinygltf::Image& image = model_.images[i];
            Result<Image8> pixels = decodeImage(encoded[i], objectName("images", i, image.name));
            if (!pixels)
                refuseImage(i, pixels.error());
            TextureImage decoded;
            decoded.name = !image.name.empty()  ? image.name
                           : !image.uri.empty() ? image.uri
                                                : "images[" + std::to_string(i) + "]";
            decoded.width = pixels->width;
            decoded.height = pixels->height;
            decoded.rgba = std::move(pixels->rgba);
            scene_.images.push_back(std::move(decoded));
        }
        for (const tinygltf::Texture& t : model_.textures) {
            Texture texture;
            texture.image = t.source;
            if (t.sampler != -1) {
                const tinygltf::Sampler& s = model_.samplers[static_cast<std::size_t>(t.sampler)];
                if (s.magFilter != -1)
                    texture.sampler.magFilter = s.magFilter;
                if (s.minFilter != -1)
                    texture.sampler.minFilter = s.minFilter;
                texture.sampler.wrapS = s.wrapS;
                texture.sampler.wrapT = s.wrapT;
            }
            scene_.textures.push_back(texture);
        }
    }

    void buildMaterials() {
        const json* rawMaterials = member(&root_, "materials");
        for (std::size_t i = 0; i < model_.materials.size(); ++i) {
            const tinygltf::Material& m = model_.materials[i];
            const std::string object = objectName("materials", i, m.name);
            const json* raw = element(rawMaterials, i);
            const json* pbr = member(raw, "pbrMetallicRoughness");
            Material material;
            material.name = m.name.empty() ? "materials[" + std::to_string(i) + "]" : m.name;
            material.doubleSided = m.doubleSided;

            const std::vector<double>& factor = m.pbrMetallicRoughness.baseColorFactor;
            if (factor.size() != 4)
                refuse(object, "baseColorFactor must have 4 numbers");
            for (int c = 0; c < 4; ++c) {
                const double v = factor[static_cast<std::size_t>(c)];
                if (!isFloat(v) || v < 0.0 || v > 1.0)
                    refuse(object, "baseColorFactor[" + std::to_string(c) +
                                       "] must be a number in [0, 1] (VALUE_NOT_IN_RANGE)");
                material.baseColorFactor[c] = static_cast<float>(v);
            }
            material.metallic =
                numberIn(object, pbr, "metallicFactor", 0.0, 1.0, 1.0, "metallicFactor");
            material.roughness =
                numberIn(object, pbr, "roughnessFactor", 0.0, 1.0, 1.0, "roughnessFactor");
            // Only TEXCOORD_0 is read: the emissive and occlusion maps are refused on another
            // set only where a layer expression reads them (below).
            const auto refuseTexCoord = [&](const char* key, int texCoord) {
                refuse(object, std::string(key) + " uses TEXCOORD_" + std::to_string(texCoord) +
                                   "; only TEXCOORD_0 is supported");
            };
            const tinygltf::TextureInfo& base = m.pbrMetallicRoughness.baseColorTexture;
            if (base.index != -1 && base.texCoord != 0)
                refuseTexCoord("baseColorTexture", base.texCoord);
            material.baseColorTexture = base.index;
            material.emissiveTexture = m.emissiveTexture.index;
            material.occlusionTexture = m.occlusionTexture.index;
            if (m.emissiveFactor.size() != 3)
                refuse(object, "emissiveFactor must have 3 numbers");
            for (int c = 0; c < 3; ++c) {
                const double v = m.emissiveFactor[static_cast<std::size_t>(c)];
                if (!isFloat(v) || v < 0.0 || v > 1.0)
                    refuse(object, "emissiveFactor[" + std::to_string(c) +
                                       "] must be a number in [0, 1] (VALUE_NOT_IN_RANGE)");
                material.emissiveFactor[c] = static_cast<float>(v);
            }
            material.hasMetallicRoughnessTexture =
                m.pbrMetallicRoughness.metallicRoughnessTexture.index != -1;

            const json* extensions = member(raw, "extensions");
            if (extensions != nullptr && !extensions->is_object())
                refuse(object, "extensions must be an object");
            auto extension = [&](const char* name) -> const json* {
                const json* e = member(extensions, name);
                if (e != nullptr && !e->is_object())
                    refuse(object, std::string("extensions.") + name + " must be an object");
                return e;
            };
            const std::string prefix = "extensions.";
            const json* transmission = extension("KHR_materials_transmission");
            material.transmission =
                numberIn(object, transmission, "transmissionFactor", 0.0, 1.0, 0.0,
                         prefix + "KHR_materials_transmission.transmissionFactor");
            const json* volume = extension("KHR_materials_volume");
            material.thickness = numberIn(object, volume, "thicknessFactor", 0.0, 1e30, 0.0,
                                          prefix + "KHR_materials_volume.thicknessFactor");
            if (const json* ior = member(extension("KHR_materials_ior"), "ior")) {
                const auto v = number(ior);
                const std::string prefix =
                    "extensions.KHR_materials_ior.ior " + (v ? formatNumber(*v) : ior->dump());
                // 0 is the extension's own value for KHR_materials_specular's full control of
                // reflection, which vitrum does not read; Snell's law needs n >= 1.
                if (v && *v == 0.0)
                    refuse(object, prefix +
                                       ": 0 serves KHR_materials_specular, which vitrum "
                                       "does not support; give the index itself (1 to " +
                                       formatNumber(kMaxIor) + ")");
                if (!v || !isFloat(*v) || *v < 1.0 || *v > kMaxIor)
                    refuse(object, prefix + " must be a number from 1 to " + formatNumber(kMaxIor) +
                                       " (below 1 KHR_materials_ior allows only 0)");
                material.ior = static_cast<float>(*v);
            }
            for (const json* e : {transmission, volume})
                for (const char* key : {"transmissionTexture", "thicknessTexture"})
                    if (const json* info = member(e, key)) {
                        const json* index = member(info, "index");
                        if (index == nullptr || !index->is_number_integer() ||
                            index->get<std::int64_t>() < 0 ||
                            index->get<std::uint64_t>() >= model_.textures.size())
                            refuse(object, std::string(key) + " " +
                                               (index ? index->dump() : "index") +
                                               " does not exist (UNRESOLVED_REFERENCE)");
                    }

            // SCENES.md "Surfaces": glass first, then unlit, then mirror, then lit.
            if (material.transmission > 0.0f)
                material.kind = MaterialKind::Glass;
            else if (extension("KHR_materials_unlit") != nullptr)
                material.kind = MaterialKind::Unlit;
            else if (material.metallic >= 0.99f && material.roughness <= 0.01f &&
                     !material.hasMetallicRoughnessTexture)
                material.kind = MaterialKind::Mirror;
            else
                material.kind = MaterialKind::Lit;
            if (const json* layers = member(vitrumExtras(object, raw), "layers")) {
                if (!layers->is_string())
                    refuse(object, "extras.vitrum.layers must be a string: a layer expression "
                                   "(README \"Layer expressions\")");
                material.layers = layers->get<std::string>();
                const LayerParse parse = parseLayers(material.layers);
                const std::optional<LayerProblem> problem =
                    parse.problem ? parse.problem
                                  : checkLayers(parse.expression, material, model_.textures.size());
                if (problem)
                    refuse(object, describeLayerProblem(*problem));
                for (const LayerNode& node : parse.expression.nodes)
                    if (node.op == LayerOp::Emissive && m.emissiveTexture.index != -1 &&
                        m.emissiveTexture.texCoord != 0)
                        refuseTexCoord("emissiveTexture", m.emissiveTexture.texCoord);
                    else if (node.op == LayerOp::Occlusion && m.occlusionTexture.index != -1 &&
                             m.occlusionTexture.texCoord != 0)
                        refuseTexCoord("occlusionTexture", m.occlusionTexture.texCoord);
            }
            scene_.materials.push_back(material);
        }
    }

    int defaultMaterial() {
        if (defaultMaterial_ == -1) {
            Material material;
            material.name = "default";
            material.kind = MaterialKind::Lit;
            material.metallic = 0.0f;
            defaultMaterial_ = static_cast<int>(scene_.materials.size());
            scene_.materials.push_back(material);
        }
        return defaultMaterial_;
    }

    void buildLights() {
        const json* lights =
            member(member(member(&root_, "extensions"), "KHR_lights_punctual"), "lights");
        if (lights == nullptr)
            return;
        if (!lights->is_array())
            refuse("extensions.KHR_lights_punctual", "lights must be an array");
        for (std::size_t i = 0; i < lights->size(); ++i) {
            const json* raw = &(*lights)[i];
            const json* name = member(raw, "name");
            const std::string object =
                objectName("KHR_lights_punctual.lights", i,
                           name != nullptr && name->is_string() ? name->get<std::string>() : "");
            if (!raw->is_object())
                refuse(object, "not an object (TYPE_MISMATCH)");
            Light light;
            const json* type = member(raw, "type");
            const std::string typeName = type && type->is_string() ? type->get<std::string>() : "";
            if (typeName == "directional")
                light.type = LightType::Directional;
            else if (typeName == "point")
                light.type = LightType::Point;
            else if (typeName == "spot")
                light.type = LightType::Spot;
            else
                refuse(object, "type must be \"directional\", \"point\" or \"spot\"");
            if (const json* color = member(raw, "color")) {
                const auto c = vec3Of(color);
                if (!c || glm::any(glm::lessThan(*c, glm::vec3(0.0f))))
                    refuse(object, "color must be an array of 3 non-negative numbers");
                light.color = *c;
            }
            light.intensity = numberIn(object, raw, "intensity", 0.0, 1e30, 1.0, "intensity");
            if (member(raw, "range") != nullptr) {
                const float range = numberIn(object, raw, "range", 0.0, 1e30, 0.0, "range");
                if (range <= 0.0f)
                    refuse(object, "range must be greater than 0");
                light.range = range;
            }
            if (light.type == LightType::Spot) {
                const json* spot = member(raw, "spot");
                const double quarter = 0.7853981633974483, half = 1.5707963267948966;
                light.innerConeAngle =
                    numberIn(object, spot, "innerConeAngle", 0.0, half, 0.0, "spot.innerConeAngle");
                light.outerConeAngle = numberIn(object, spot, "outerConeAngle", 0.0, half, quarter,
                                                "spot.outerConeAngle");
                if (light.innerConeAngle >= light.outerConeAngle)
                    refuse(object, "spot.innerConeAngle must be less than outerConeAngle");
            }
            lights_.push_back(light);
        }
    }

    void spendGeometry(std::uint64_t bytes, const std::string& object) {
        geometryBytes_ += bytes;
        if (geometryBytes_ > limits_.geometryBytes)
            refuse(object, "the meshes need more than " + mebibytes(limits_.geometryBytes) +
                               " of vertices and indices (LoadLimits::geometryBytes; vitrum "
                               "--max-geometry-mib)");
    }

    Primitive buildPrimitive(const tinygltf::Primitive& p, const std::string& object) {
        const auto& attributes = p.attributes;
        const AccessorView positions = accessorView(model_, attributes.at("POSITION"));
        const std::size_t n = positions.count;
        const std::size_t corners =
            p.indices == -1 ? n : model_.accessors[static_cast<std::size_t>(p.indices)].count;
        const bool flat = attributes.find("NORMAL") == attributes.end();
        // Strips and fans give up to three corners per index; flat normals a vertex per corner.
        const std::uint64_t triangleCorners =
            p.mode == TINYGLTF_MODE_TRIANGLES ? corners : 3 * std::uint64_t{corners};
        // Vertices, the file's indices and the unrolled triangle list; flat normals give a
        // vertex a corner.
        spendGeometry(n * sizeof(Vertex) + (corners + triangleCorners) * sizeof(std::uint32_t) +
                          (flat ? triangleCorners * sizeof(Vertex) : 0),
                      object);
        std::vector<Vertex> vertices(n);
        for (std::size_t i = 0; i < n; ++i)
            vertices[i].position = positions.vec<3>(i);
        if (!flat) {
            const AccessorView normals = accessorView(model_, attributes.at("NORMAL"));
            for (std::size_t i = 0; i < n; ++i) {
                const glm::vec3 v = normals.vec<3>(i);
                const float length = glm::length(v);
                vertices[i].normal = length > 0.0f ? v / length : glm::vec3(0.0f, 0.0f, 1.0f);
            }
        }
        if (const auto uv = attributes.find("TEXCOORD_0"); uv != attributes.end()) {
            const AccessorView uvs = accessorView(model_, uv->second);
            for (std::size_t i = 0; i < n; ++i)
                vertices[i].uv = uvs.vec<2>(i);
        }
        if (const auto color = attributes.find("COLOR_0"); color != attributes.end()) {
            const AccessorView colors = accessorView(model_, color->second);
            const bool rgba = model_.accessors[static_cast<std::size_t>(color->second)].type ==
                              TINYGLTF_TYPE_VEC4;
            for (std::size_t i = 0; i < n; ++i)
                vertices[i].color = rgba ? colors.vec<4>(i) : glm::vec4(colors.vec<3>(i), 1.0f);
        }

        std::vector<std::uint32_t> order(n);
        if (p.indices != -1) {
            const AccessorView indices = accessorView(model_, p.indices);
            order.resize(indices.count);
            for (std::size_t i = 0; i < indices.count; ++i)
                order[i] = indices.index(i);
        } else {
            for (std::size_t i = 0; i < n; ++i)
                order[i] = static_cast<std::uint32_t>(i);
        }

        // Strips and fans unrolled by the glTF specification's formulas, keeping its winding.
        Primitive primitive;
        primitive.material = p.material;
        std::vector<std::uint32_t>& triangles = primitive.indices;
        if (p.mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
            for (std::size_t i = 0; i + 2 < order.size(); ++i) {
                const std::size_t odd = i % 2;
                triangles.insert(triangles.end(),
                                 {order[i], order[i + 1 + odd], order[i + 2 - odd]});
            }
        } else if (p.mode == TINYGLTF_MODE_TRIANGLE_FAN) {
            for (std::size_t i = 0; i + 2 < order.size(); ++i)
                triangles.insert(triangles.end(), {order[i + 1], order[i + 2], order[0]});
        } else {
            triangles = std::move(order);
        }
        if (!flat) {
            primitive.vertices = std::move(vertices);
            return primitive;
        }
        // Flat normals: every corner gets a vertex of its own with its face's normal.
        primitive.vertices.reserve(triangles.size());
        for (std::size_t t = 0; t + 2 < triangles.size(); t += 3) {
            Vertex face[3] = {vertices[triangles[t]], vertices[triangles[t + 1]],
                              vertices[triangles[t + 2]]};
            const glm::vec3 cross = glm::cross(face[1].position - face[0].position,
                                               face[2].position - face[0].position);
            const float length = glm::length(cross);
            for (Vertex& corner : face) {
                if (length > 0.0f && std::isfinite(length))
                    corner.normal = cross / length;
                primitive.vertices.push_back(corner);
            }
        }
        for (std::size_t i = 0; i < triangles.size(); ++i)
            triangles[i] = static_cast<std::uint32_t>(i);
        return primitive;
    }

    Mesh buildMesh(std::size_t index) {
        const tinygltf::Mesh& m = model_.meshes[index];
        Mesh mesh;
        mesh.name = m.name.empty() ? "meshes[" + std::to_string(index) + "]" : m.name;
        for (std::size_t p = 0; p < m.primitives.size(); ++p)
            mesh.primitives.push_back(
                buildPrimitive(m.primitives[p], objectName("meshes", index, m.name) +
                                                    " primitives[" + std::to_string(p) + "]"));
        return mesh;
    }

    int sceneMesh(int gltfMesh) {
        auto [it, added] =
            sceneMeshes_.try_emplace(gltfMesh, static_cast<int>(scene_.meshes.size()));
        if (added) {
            Mesh mesh = meshes_[static_cast<std::size_t>(gltfMesh)];
            for (Primitive& primitive : mesh.primitives)
                if (primitive.material == -1)
                    primitive.material = defaultMaterial();
            scene_.meshes.push_back(std::move(mesh));
        }
        return it->second;
    }

    void readNodeExtras() {
        const json* rawNodes = member(&root_, "nodes");
        nodeExtras_.resize(model_.nodes.size());
        for (std::size_t i = 0; i < model_.nodes.size(); ++i) {
            const std::string object = objectName("nodes", i, model_.nodes[i].name);
            const json* raw = element(rawNodes, i);
            NodeExtras& extras = nodeExtras_[i];
            if (const json* light =
                    member(member(member(raw, "extensions"), "KHR_lights_punctual"), "light")) {
                if (!light->is_number_integer() || light->get<std::int64_t>() < 0 ||
                    light->get<std::uint64_t>() >= lights_.size())
                    refuse(object, "KHR_lights_punctual light " + light->dump() +
                                       " does not exist (UNRESOLVED_REFERENCE)");
                extras.light = light->get<int>();
            }
            const json* vitrum = vitrumExtras(object, raw);
            if (const json* cell = member(vitrum, "cell")) {
                if (!cell->is_string() || cell->get<std::string>().empty())
                    refuse(object, "extras.vitrum.cell must be a non-empty string");
                extras.cell = cell->get<std::string>();
            }
            if (const json* bounds = member(vitrum, "bounds")) {
                const auto lo = vec3Of(element(bounds, 0));
                const auto hi = vec3Of(element(bounds, 1));
                if (!lo || !hi || bounds->size() != 2 || glm::any(glm::greaterThan(*lo, *hi)))
                    refuse(object, "extras.vitrum.bounds must be [[x0, y0, z0], [x1, y1, z1]] "
                                   "with x0 <= x1, y0 <= y1, z0 <= z1");
                if (!extras.cell)
                    refuse(object, "extras.vitrum.bounds needs extras.vitrum.cell beside it");
                Bounds box;
                box.add(*lo);
                box.add(*hi);
                extras.bounds = box;
            }
            if (const json* portal = member(vitrum, "portal")) {
                const json* cells = member(portal, "cells");
                const json* a = element(cells, 0);
                const json* b = element(cells, 1);
                if (!a || !b || cells->size() != 2 || !a->is_string() || !b->is_string() ||
                    *a == *b)
                    refuse(object, "extras.vitrum.portal must be {\"cells\": [\"A\", \"B\"]} "
                                   "with two different cell names");
                if (model_.nodes[i].mesh == -1)
                    refuse(object, "extras.vitrum.portal needs a mesh: its polygon");
                extras.portalCells =
                    std::array<std::string, 2>{a->get<std::string>(), b->get<std::string>()};
            }
            extras.portalSettings = readPortalSettings(object, vitrum, model_.nodes[i].mesh != -1);
        }
    }

    // A node's own portal settings; its children do not inherit them, as each mesh's portals
    // need their own image size and refraction.
    static PortalSettings readPortalSettings(const std::string& object, const json* vitrum,
                                             bool hasMesh) {
        PortalSettings settings;
        const json* resolution = member(vitrum, "resolution");
        const json* refraction = member(vitrum, "refraction");
        const json* range = member(vitrum, "range");
        if (!hasMesh && (resolution != nullptr || refraction != nullptr || range != nullptr))
            refuse(object, std::string("extras.vitrum.") +
                               (resolution != nullptr   ? "resolution"
                                : refraction != nullptr ? "refraction"
                                                        : "range") +
                               " needs a mesh: the portals it applies to");
        if (range != nullptr) {
            const auto v = number(range);
            if (!v || !(*v > 0.0 && *v <= 1e9))
                refuse(object, "extras.vitrum.range " + range->dump() +
                                   ": must be a distance in metres above 0 and at most 1e9");
            settings.range = static_cast<float>(*v);
        }
        if (resolution != nullptr) {
            const auto v = number(resolution);
            if (!v || *v != std::floor(*v) || *v < 1.0 || *v > maxPortalResolution)
                refuse(object, "extras.vitrum.resolution " + resolution->dump() +
                                   ": must be an integer from 1 to " +
                                   std::to_string(maxPortalResolution));
            settings.resolution = static_cast<int>(*v);
        }
        if (refraction != nullptr) {
            RefractionMode mode = RefractionMode::Paper;
            if (!refraction->is_string() ||
                !parseRefractionMode(refraction->get<std::string>(), mode))
                refuse(object,
                       "extras.vitrum.refraction " +
                           (refraction->is_string() ? quoted(refraction->get<std::string>())
                                                    : refraction->dump()) +
                           ": expected paper, paper-center, axis, apparent-depth, vertex or none");
            settings.refraction = mode;
        }
        return settings;
    }

    void readSettings(int sceneIndex) {
        std::string object = "top level";
        const json* vitrum = nullptr;
        if (sceneIndex != -1) {
            const json* scene =
                element(member(&root_, "scenes"), static_cast<std::size_t>(sceneIndex));
            object = objectName("scenes", static_cast<std::size_t>(sceneIndex),
                                model_.scenes[static_cast<std::size_t>(sceneIndex)].name);
            vitrum = vitrumExtras(object, scene);
        }
        if (vitrum == nullptr) {
            object = "top level";
            vitrum = vitrumExtras(object, &root_);
        }
        SceneSettings& settings = scene_.settings;
        for (const char* key : {"background", "ambient"}) {
            const json* value = member(vitrum, key);
            if (value == nullptr)
                continue;
            const auto rgb = vec3Of(value);
            if (!rgb || glm::any(glm::lessThan(*rgb, glm::vec3(0.0f))))
                refuse(object, std::string("extras.vitrum.") + key +
                                   " must be an array of 3 non-negative numbers (linear RGB)");
            (std::string(key) == "background" ? settings.background : settings.ambient) = *rgb;
        }
        if (const json* fresnel = member(vitrum, "fresnel")) {
            if (*fresnel == "schlick")
                settings.fresnel = FresnelMode::Schlick;
            else if (*fresnel == "none")
                settings.fresnel = FresnelMode::None;
            else
                refuse(object, "extras.vitrum.fresnel must be \"schlick\" or \"none\"");
        }
    }

    glm::mat4 localMatrix(const tinygltf::Node& node) const {
        if (node.matrix.size() == 16) {
            glm::mat4 m;
            for (int i = 0; i < 16; ++i)
                glm::value_ptr(m)[i] = static_cast<float>(node.matrix[static_cast<std::size_t>(i)]);
            return m;
        }
        glm::mat4 m(1.0f);
        if (node.translation.size() == 3)
            m = glm::translate(
                m, glm::vec3(node.translation[0], node.translation[1], node.translation[2]));
        if (node.rotation.size() == 4) {
            // glTF stores x, y, z, w; glm's constructor takes w first.
            const glm::quat q = glm::normalize(glm::quat(
                static_cast<float>(node.rotation[3]), static_cast<float>(node.rotation[0]),
                static_cast<float>(node.rotation[1]), static_cast<float>(node.rotation[2])));
            m *= glm::mat4_cast(q);
        }
        if (node.scale.size() == 3)
            m = glm::scale(m, glm::vec3(node.scale[0], node.scale[1], node.scale[2]));
        return m;
    }

    int cellFor(const std::string& name) {
        auto [it, added] = cellIndex_.try_emplace(name, static_cast<int>(scene_.cells.size()));
        if (added)
            scene_.cells.push_back(Cell{name, Bounds{}, false});
        return it->second;
    }

    // The node tree under `root`, depth first in glTF's order, with an explicit stack: a
    // chain of nodes thousands deep must not exhaust the call stack.
    void visit(int root) {
        struct Pending {
            int node;
            glm::mat4 parentWorld;
            int cell;
        };
        std::vector<Pending> stack{{root, glm::mat4(1.0f), -1}};
        while (!stack.empty()) {
            const Pending next = stack.back();
            stack.pop_back();
            const auto [world, cell] = visitOne(next.node, next.parentWorld, next.cell);
            const std::vector<int>& children =
                model_.nodes[static_cast<std::size_t>(next.node)].children;
            for (auto child = children.rbegin(); child != children.rend(); ++child)
                stack.push_back({*child, world, cell});
        }
    }

    // One node of the tree: its instance, camera or light; returns its world matrix and cell,
    // which its children start from.
    std::pair<glm::mat4, int> visitOne(int nodeIndex, const glm::mat4& parentWorld, int cell) {
        const auto i = static_cast<std::size_t>(nodeIndex);
        const tinygltf::Node& node = model_.nodes[i];
        const std::string object = objectName("nodes", i, node.name);
        const glm::mat4 world = parentWorld * localMatrix(node);
        for (int c = 0; c < 16; ++c)
            if (!std::isfinite(glm::value_ptr(world)[c]))
                refuse(object, "its world matrix is not finite");
        const NodeExtras& extras = nodeExtras_[i];
        if (extras.cell) {
            cell = cellFor(*extras.cell);
            if (extras.bounds) {
                Cell& c = scene_.cells[static_cast<std::size_t>(cell)];
                if (!c.explicitBounds)
                    c.bounds = Bounds{};
                c.bounds.add(*extras.bounds);
                c.explicitBounds = true;
            }
        }
        if (extras.portalCells) {
            portalNodes_.push_back({nodeIndex, world, *extras.portalCells});
        } else if (node.mesh != -1) {
            Instance instance;
            instance.name = nodeName(i);
            instance.node = nodeIndex;
            instance.mesh = sceneMesh(node.mesh);
            instance.world = world;
            instance.cell = cell;
            instance.portalSettings = extras.portalSettings;
            scene_.instances.push_back(instance);
        }
        if (node.camera != -1)
            scene_.cameras.push_back(buildCamera(i, world));
        if (extras.light != -1) {
            Light light = lights_[static_cast<std::size_t>(extras.light)];
            light.name = nodeName(i);
            light.position = glm::vec3(world[3]);
            const glm::vec3 minusZ = -glm::vec3(world[2]);
            if (!(glm::length(minusZ) > 0.0f))
                refuse(object, "a light's node must not have a zero scale");
            light.direction = glm::normalize(minusZ);
            scene_.lights.push_back(light);
        }
        return {world, cell};
    }

    Camera buildCamera(std::size_t nodeIndex, const glm::mat4& world) const {
        const std::string object = objectName("nodes", nodeIndex, model_.nodes[nodeIndex].name);
        const tinygltf::Camera& c =
            model_.cameras[static_cast<std::size_t>(model_.nodes[nodeIndex].camera)];
        // Scale (and any shear) removed by Gram-Schmidt, keeping the viewing direction -Z.
        const glm::vec3 z(world[2]);
        const glm::vec3 y(world[1]);
        if (!(glm::length(z) > 0.0f))
            refuse(object, "a camera's node must not have a zero scale");
        const glm::vec3 zAxis = glm::normalize(z);
        const glm::vec3 yOrtho = y - glm::dot(y, zAxis) * zAxis;
        if (!(glm::length(yOrtho) > 0.0f))
            refuse(object, "a camera's node must not have a zero or degenerate scale");
        const glm::vec3 yAxis = glm::normalize(yOrtho);
        const glm::vec3 xAxis = glm::cross(yAxis, zAxis);
        Camera camera;
        camera.name = nodeName(nodeIndex);
        camera.world = glm::mat4(glm::vec4(xAxis, 0.0f), glm::vec4(yAxis, 0.0f),
                                 glm::vec4(zAxis, 0.0f), world[3]);
        camera.yfov = static_cast<float>(c.perspective.yfov);
        camera.znear = static_cast<float>(c.perspective.znear);
        if (c.perspective.zfar > 0.0)
            camera.zfar = static_cast<float>(c.perspective.zfar);
        if (c.perspective.aspectRatio > 0.0)
            camera.aspectRatio = static_cast<float>(c.perspective.aspectRatio);
        return camera;
    }

    void assignCells() {
        if (scene_.cells.empty())
            return;
        for (Instance& instance : scene_.instances)
            if (instance.cell == -1)
                instance.cell = cellFor("");
        for (const Instance& instance : scene_.instances) {
            Cell& cell = scene_.cells[static_cast<std::size_t>(instance.cell)];
            if (cell.explicitBounds)
                continue;
            for (const Primitive& primitive :
                 scene_.meshes[static_cast<std::size_t>(instance.mesh)].primitives)
                for (const Vertex& v : primitive.vertices)
                    cell.bounds.add(glm::vec3(instance.world * glm::vec4(v.position, 1.0f)));
        }
    }

    CellPortal buildCellPortal(const PortalNode& portal) {
        const auto nodeIndex = static_cast<std::size_t>(portal.node);
        const std::string object = objectName("nodes", nodeIndex, model_.nodes[nodeIndex].name);
        CellPortal result;
        result.name = nodeName(nodeIndex);
        for (int k = 0; k < 2; ++k) {
            const auto it = cellIndex_.find(portal.cells[static_cast<std::size_t>(k)]);
            if (it == cellIndex_.end() || it->first.empty())
                refuse(object, "extras.vitrum.portal: cell " +
                                   quoted(portal.cells[static_cast<std::size_t>(k)]) +
                                   " is not a cell of the scene");
            result.cells[k] = it->second;
        }

        // The polygon: every triangle of the mesh in world space, one plane, one convex outline.
        std::vector<glm::vec3> points;
        glm::vec3 areaNormal(0.0f);
        float area = 0.0f;
        Bounds box;
        for (const Primitive& primitive :
             meshes_[static_cast<std::size_t>(model_.nodes[nodeIndex].mesh)].primitives) {
            for (std::size_t t = 0; t + 2 < primitive.indices.size(); t += 3) {
                glm::vec3 corner[3];
                for (std::size_t k = 0; k < 3; ++k) {
                    const glm::vec3 local = primitive.vertices[primitive.indices[t + k]].position;
                    corner[k] = glm::vec3(portal.world * glm::vec4(local, 1.0f));
                    points.push_back(corner[k]);
                    box.add(corner[k]);
                }
                const glm::vec3 cross = glm::cross(corner[1] - corner[0], corner[2] - corner[0]);
                areaNormal += cross;
                area += 0.5f * glm::length(cross);
            }
        }
        const float extent = box.extent();
        if (!(glm::length(areaNormal) > 1e-12f * extent * extent))
            refuse(object, "extras.vitrum.portal: its mesh has no area");
        const glm::vec3 normal = glm::normalize(areaNormal);
        glm::vec3 center(0.0f);
        for (const glm::vec3& p : points)
            center += p / static_cast<float>(points.size());
        result.plane = Plane::fromPointNormal(center, normal);
        const float tolerance = 1e-4f * extent;
        for (const glm::vec3& p : points)
            if (std::abs(result.plane.signedDistance(p)) > tolerance)
                refuse(object, "extras.vitrum.portal: its mesh is not flat (a vertex lies " +
                                   formatNumber(std::abs(result.plane.signedDistance(p))) +
                                   " m off its plane)");

        // Convex hull in the plane (Andrew's monotone chain), counter-clockwise seen from the
        // front; the mesh is one convex polygon when its triangles cover the whole hull.
        const glm::vec3 u =
            glm::normalize(std::abs(normal.x) < 0.9f ? glm::cross(normal, glm::vec3(1, 0, 0))
                                                     : glm::cross(normal, glm::vec3(0, 1, 0)));
        const glm::vec3 v = glm::cross(normal, u);
        std::vector<std::pair<glm::vec2, glm::vec3>> flat;
        for (const glm::vec3& p : points)
            flat.push_back({glm::vec2(glm::dot(p - center, u), glm::dot(p - center, v)),
                            p - result.plane.signedDistance(p) * normal});
        std::sort(flat.begin(), flat.end(), [](const auto& a, const auto& b) {
            return a.first.x < b.first.x || (a.first.x == b.first.x && a.first.y < b.first.y);
        });
        auto turn = [](const glm::vec2& o, const glm::vec2& a, const glm::vec2& b) {
            return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
        };
        std::vector<std::pair<glm::vec2, glm::vec3>> hull(2 * flat.size());
        std::size_t k = 0;
        for (std::size_t i = 0; i < flat.size(); ++i) {
            while (k >= 2 && turn(hull[k - 2].first, hull[k - 1].first, flat[i].first) <= 0.0f)
                --k;
            hull[k++] = flat[i];
        }
        for (std::size_t i = flat.size() - 1, lower = k + 1; i-- > 0;) {
            while (k >= lower && turn(hull[k - 2].first, hull[k - 1].first, flat[i].first) <= 0.0f)
                --k;
            hull[k++] = flat[i];
        }
        hull.resize(k - 1);
        float hullArea = 0.0f;
        for (std::size_t i = 0; i < hull.size(); ++i) {
            const glm::vec2& a = hull[i].first;
            const glm::vec2& b = hull[(i + 1) % hull.size()].first;
            hullArea += 0.5f * (a.x * b.y - a.y * b.x);
        }
        if (std::abs(area - hullArea) > 1e-3f * hullArea)
            refuse(object, "extras.vitrum.portal: its mesh is not one convex polygon (its "
                           "triangles cover " +
                               formatNumber(area) +
                               " m² of its convex "
                               "hull's " +
                               formatNumber(hullArea) + " m²)");
        for (const auto& corner : hull)
            result.polygon.push_back(corner.second);
        return result;
    }

    const tinygltf::Model& model_;
    const json& root_;
    Scene& scene_;
    std::vector<Mesh> meshes_;       // every glTF mesh, by glTF index, materials still glTF's
    std::map<int, int> sceneMeshes_; // glTF mesh index to Scene::meshes index
    std::vector<Light> lights_;      // KHR_lights_punctual.lights, placed by their nodes
    std::vector<NodeExtras> nodeExtras_;
    std::vector<PortalNode> portalNodes_;
    std::map<std::string, int> cellIndex_;
    int defaultMaterial_ = -1;
    LoadLimits limits_;
    std::uint64_t geometryBytes_ = 0; // spent of limits_.geometryBytes
};

// JSON that nests arrays and objects deeper than this is refused before any parser sees it:
// parsers recurse (tinygltf's overflowed the stack at about 20,000 levels), and glTF needs a
// handful (extras perhaps a few more).
constexpr std::size_t kMaxJsonNesting = 256;

void checkJsonNesting(std::string_view text) {
    std::size_t depth = 0;
    bool inString = false, escaped = false;
    for (std::size_t i = 0; i < text.size(); ++i) {
        const char c = text[i];
        if (inString) {
            if (escaped)
                escaped = false;
            else if (c == '\\')
                escaped = true;
            else if (c == '"')
                inString = false;
        } else if (c == '"') {
            inString = true;
        } else if (c == '[' || c == '{') {
            if (++depth > kMaxJsonNesting)
                refuse("JSON", "arrays and objects nest deeper than " +
                                   std::to_string(kMaxJsonNesting) + " levels (at byte " +
                                   std::to_string(i) + ")");
        } else if ((c == ']' || c == '}') && depth > 0) {
            --depth;
        }
    }
}

// Where in the document a JSON parse failed, as a SAX pass over it finds: the members and
// elements open at the failure, `nodes`, `0`, `translation`, `0`.
class JsonPathAtError : public nlohmann::json_sax<json> {
public:
    std::vector<std::string> path() const {
        std::vector<std::string> out;
        for (const Level& level : levels_)
            if (level.array)
                out.push_back("[" + std::to_string(level.index) + "]");
            else if (!level.key.empty())
                out.push_back(level.key);
        return out;
    }

    bool null() override { return value(); }
    bool boolean(bool) override { return value(); }
    bool number_integer(number_integer_t) override { return value(); }
    bool number_unsigned(number_unsigned_t) override { return value(); }
    bool number_float(number_float_t, const string_t&) override { return value(); }
    bool string(string_t&) override { return value(); }
    bool binary(binary_t&) override { return value(); }
    bool start_object(std::size_t) override {
        levels_.push_back({false, 0, {}});
        return true;
    }
    bool key(string_t& key) override {
        levels_.back().key = key;
        return true;
    }
    bool end_object() override {
        levels_.pop_back();
        return value();
    }
    bool start_array(std::size_t) override {
        levels_.push_back({true, 0, {}});
        return true;
    }
    bool end_array() override {
        levels_.pop_back();
        return value();
    }
    bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) override {
        return false;
    }

private:
    struct Level {
        bool array;
        std::size_t index; // elements of an array finished
        std::string key;   // the member of an object being read
    };
    bool value() {
        if (!levels_.empty() && levels_.back().array)
            ++levels_.back().index;
        return true;
    }
    std::vector<Level> levels_;
};

// A JSON parse error refused naming where it lies: inside a top-level object's element the
// glTF object (`nodes[0]: translation[0]: number overflow ...`), else the path after the
// message.
[[noreturn]] void refuseJsonError(std::string_view text, const std::string& message) {
    JsonPathAtError where;
    json::sax_parse(text.begin(), text.end(), &where);
    const std::vector<std::string> path = where.path();
    auto join = [&](std::size_t from) {
        std::string out;
        for (std::size_t i = from; i < path.size(); ++i)
            out += (out.empty() || path[i][0] == '[' ? "" : ".") + path[i];
        return out;
    };
    if (path.size() >= 3 && path[1][0] == '[')
        refuse(path[0] + path[1], join(2) + ": " + message);
    refuse("JSON", path.empty() ? message : message + " (in " + join(0) + ")");
}

Result<Scene> load(const std::vector<std::uint8_t>& bytes, const std::string& name,
                   const fs::path& folder, const LoadLimits& limits) {
    if (bytes.size() > gltf::maxFileBytes)
        refuse("file", "more than the limit of 2 GiB");
    gltf::Container container = gltf::splitContainer(bytes, name);
    checkJsonNesting(container.json);
    json root;
    try {
        root = json::parse(container.json.begin(), container.json.end());
    } catch (const json::exception& e) {
        refuseJsonError(container.json, withoutJsonPrefix(e.what()));
    }
    if (!root.is_object())
        refuse("JSON", "the top level is not an object");
    const gltf::UriSandbox sandbox(folder);
    gltf::checkBeforeParsing(root, container, sandbox);

    tinygltf::TinyGLTF parser;
    parser.SetFsCallbacks({&fileExists, &expandFilePath, &readWholeFile, &refuseWriting,
                           const_cast<gltf::UriSandbox*>(&sandbox)});
    parser.SetImageLoader(&keepImageBytes, nullptr);
    tinygltf::Model model;
    std::string err, warn;
    const std::string baseDir = sandbox.folder().string();
    bool parsed = false;
    if (container.binary) {
        const std::vector<std::uint8_t>& glb =
            container.tinygltfGlb.empty() ? bytes : container.tinygltfGlb;
        parsed = parser.LoadBinaryFromMemory(&model, &err, &warn, glb.data(),
                                             static_cast<unsigned int>(glb.size()), baseDir);
    } else {
        parsed =
            parser.LoadASCIIFromString(&model, &err, &warn, container.json.data(),
                                       static_cast<unsigned int>(container.json.size()), baseDir);
    }
    if (!parsed)
        refuse("glTF", "tinygltf: " + firstLine(err));
    gltf::checkModel(model);

    Scene scene;
    scene.source = name;
    SceneBuilder(model, root, limits, scene).build();
    if (Status status = finalizeScene(scene); !status)
        return status.error();
    return scene;
}

Result<Scene> loadGuarded(const std::string& name, const auto& body) {
    try {
        return body();
    } catch (const gltf::Refusal& refusal) {
        return Error{name + ": " + refusal.object + ": " + refusal.reason};
    } catch (const std::bad_alloc&) {
        return Error{name + ": file: out of memory while loading"};
    } catch (const std::exception& e) {
        return Error{name + ": glTF: " + withoutJsonPrefix(e.what())};
    } catch (...) {
        return Error{name + ": glTF: unexpected failure while loading"};
    }
}

} // namespace

Result<Scene> loadScene(const fs::path& path, const LoadLimits& limits) {
    const std::string name = path.string();
    return loadGuarded(name, [&]() -> Result<Scene> {
        const std::vector<std::uint8_t> bytes = gltf::readSceneFile(path);
        const fs::path folder = path.has_parent_path() ? path.parent_path() : fs::path(".");
        return load(bytes, name, folder, limits);
    });
}

Result<Scene> loadSceneFromMemory(const std::vector<std::uint8_t>& bytes, const std::string& name,
                                  const fs::path& folder, const LoadLimits& limits) {
    return loadGuarded(name, [&]() -> Result<Scene> { return load(bytes, name, folder, limits); });
}

} // namespace vitrum
