#include "scene/gltf_validate.h"

#include "scene/gltf_refusal.h"
#include "vitrum/geometry.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <set>

namespace vitrum::gltf {

using nlohmann::json;

namespace {

constexpr int ubyteType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
constexpr int ushortType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
constexpr int uintType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
constexpr int floatType = TINYGLTF_COMPONENT_TYPE_FLOAT;

std::string str(std::uint64_t v) { return std::to_string(v); }

std::string unresolved(const char* what, std::int64_t index) {
    return what + std::string(" ") + std::to_string(index) +
           " does not exist (UNRESOLVED_REFERENCE)";
}

template <class T> bool inRange(int index, const std::vector<T>& array) {
    return index >= 0 && static_cast<std::size_t>(index) < array.size();
}

// A non-negative JSON integer, or nullopt.
std::optional<std::uint64_t> jsonIndex(const json& object, const char* key) {
    const auto it = object.find(key);
    if (it == object.end() || !it->is_number_integer())
        return std::nullopt;
    if (it->is_number_unsigned())
        return it->get<std::uint64_t>();
    const auto v = it->get<std::int64_t>();
    return v < 0 ? std::nullopt : std::optional<std::uint64_t>(static_cast<std::uint64_t>(v));
}

const json* jsonArray(const json& root, const char* key) {
    const auto it = root.find(key);
    return it != root.end() && it->is_array() ? &*it : nullptr;
}

std::string jsonName(const json& object) {
    const auto it = object.find("name");
    return it != object.end() && it->is_string() ? it->get<std::string>() : std::string();
}

int componentCount(int type) {
    switch (type) {
    case TINYGLTF_TYPE_SCALAR: return 1;
    case TINYGLTF_TYPE_VEC2: return 2;
    case TINYGLTF_TYPE_VEC3: return 3;
    case TINYGLTF_TYPE_VEC4: return 4;
    case TINYGLTF_TYPE_MAT2: return 4;
    case TINYGLTF_TYPE_MAT3: return 9;
    case TINYGLTF_TYPE_MAT4: return 16;
    default: return 0;
    }
}

const char* typeName(int type) {
    switch (type) {
    case TINYGLTF_TYPE_SCALAR: return "SCALAR";
    case TINYGLTF_TYPE_VEC2: return "VEC2";
    case TINYGLTF_TYPE_VEC3: return "VEC3";
    case TINYGLTF_TYPE_VEC4: return "VEC4";
    case TINYGLTF_TYPE_MAT2: return "MAT2";
    case TINYGLTF_TYPE_MAT3: return "MAT3";
    case TINYGLTF_TYPE_MAT4: return "MAT4";
    default: return "?";
    }
}

const char* componentName(int componentType) {
    switch (componentType) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: return "BYTE";
    case ubyteType: return "UNSIGNED_BYTE";
    case TINYGLTF_COMPONENT_TYPE_SHORT: return "SHORT";
    case ushortType: return "UNSIGNED_SHORT";
    case uintType: return "UNSIGNED_INT";
    case floatType: return "FLOAT";
    default: return "?";
    }
}

// Bytes of one element; matrix columns of 1- and 2-byte components are padded to 4 bytes.
std::uint64_t elementBytes(const tinygltf::Accessor& a) {
    const int bytes = componentBytes(a.componentType);
    const int rows = a.type == TINYGLTF_TYPE_MAT2 ? 2 : a.type == TINYGLTF_TYPE_MAT3 ? 3 : 0;
    if (rows != 0 && bytes < 4)
        return static_cast<std::uint64_t>(rows) * ((rows * bytes + 3) / 4 * 4);
    return static_cast<std::uint64_t>(bytes) * componentCount(a.type);
}

// ---- The raw JSON, before tinygltf ----

// The extensions the loader understands; any other one in extensionsRequired is refused.
bool isSupportedExtension(const std::string& name) {
    return name == "KHR_materials_unlit" || name == "KHR_materials_transmission" ||
           name == "KHR_materials_volume" || name == "KHR_materials_ior" ||
           name == "KHR_lights_punctual";
}

void checkDataUri(const std::string& object, const std::string& uri,
                  const std::set<std::string>& mediaTypes) {
    const auto type = dataUriMediaType(uri);
    if (!type || mediaTypes.count(*type) == 0) {
        std::string allowed;
        for (const std::string& t : mediaTypes)
            allowed += (allowed.empty() ? "" : ", ") + t;
        refuse(object, "a data: uri must be base64 with media type " + allowed +
                           " (URI_DATA_MIME_TYPE_INVALID)");
    }
    if (!base64DecodedLength(uri))
        refuse(object, "the data: uri is not valid base64 (INVALID_URI)");
}

// A URI for a message: a mangled data: URI could be megabytes long.
std::string quotedUri(const std::string& uri) {
    const std::size_t limit = 80;
    return uri.size() <= limit ? quoted(uri) : quoted(uri.substr(0, limit)) + "...";
}

std::uint64_t checkExternalFile(const std::string& object, const std::string& rawUri,
                                const UriSandbox& sandbox) {
    const std::string uri = quotedUri(rawUri);
    std::string why;
    const auto path = sandbox.resolveUri(rawUri, &why);
    if (!path)
        refuse(object, "uri " + uri + ": " + why);
    std::error_code ec;
    const std::uintmax_t size = std::filesystem::file_size(*path, ec);
    if (ec)
        refuse(object, "uri " + uri + ": cannot be read (" + ec.message() + ")");
    if (size > maxFileBytes)
        refuse(object, "uri " + uri + ": " + str(size) + " bytes is more than the limit of 2 GiB");
    return size;
}

void checkRootArrays(const json& root) {
    static const char* arrays[] = {
        "accessors", "animations", "bufferViews", "buffers",        "cameras",
        "images",    "materials",  "meshes",      "nodes",          "samplers",
        "scenes",    "skins",      "textures",    "extensionsUsed", "extensionsRequired"};
    for (const char* key : arrays) {
        const auto it = root.find(key);
        if (it == root.end())
            continue;
        if (!it->is_array())
            refuse(key, "not an array (TYPE_MISMATCH)");
        const bool ofStrings = std::strncmp(key, "extensions", 10) == 0;
        for (std::size_t i = 0; i < it->size(); ++i)
            if (ofStrings ? !(*it)[i].is_string() : !(*it)[i].is_object())
                refuse(objectName(key, i), ofStrings ? "not a string (TYPE_MISMATCH)"
                                                     : "not an object (TYPE_MISMATCH)");
    }
}

void checkAsset(const json& root) {
    const auto asset = root.find("asset");
    if (asset == root.end() || !asset->is_object())
        refuse("asset", "missing (UNDEFINED_PROPERTY)");
    const auto version = asset->find("version");
    if (version == asset->end() || !version->is_string())
        refuse("asset", "version is missing (UNDEFINED_PROPERTY)");
    const std::string v = version->get<std::string>();
    if (v.rfind("2.", 0) != 0)
        refuse("asset", "version " + quoted(v) + " is not 2.x (UNKNOWN_ASSET_MAJOR_VERSION)");
    if (const json* required = jsonArray(root, "extensionsRequired"))
        for (const json& name : *required)
            if (!isSupportedExtension(name.get<std::string>()))
                refuse("extensionsRequired", quoted(name.get<std::string>()) + " is not supported");
}

// Returns the declared byteLength of each buffer, once its data is known to have that length.
std::vector<std::uint64_t> checkBuffers(const json& root, const Container& container,
                                        const UriSandbox& sandbox) {
    std::vector<std::uint64_t> lengths;
    const json* buffers = jsonArray(root, "buffers");
    if (!buffers)
        return lengths;
    for (std::size_t i = 0; i < buffers->size(); ++i) {
        const json& b = (*buffers)[i];
        const std::string object = objectName("buffers", i, jsonName(b));
        const auto length = jsonIndex(b, "byteLength");
        if (!length || *length == 0)
            refuse(object, "byteLength must be an integer of at least 1");
        if (*length > maxFileBytes)
            refuse(object, "byteLength " + str(*length) + " is more than the limit of 2 GiB");
        const auto uriIt = b.find("uri");
        std::uint64_t actual = 0;
        std::string source;
        if (uriIt == b.end()) {
            if (!container.binary || i != 0 || !container.hasBin)
                refuse(object, "has no uri, and only buffers[0] of a .glb with a BIN chunk may "
                               "omit it (BUFFER_MISSING_GLB_DATA)");
            actual = container.bin.size();
            source = "the BIN chunk";
            // The BIN chunk may be padded by up to 3 bytes beyond byteLength.
            if (*length <= actual && actual - *length <= 3)
                actual = *length;
        } else if (!uriIt->is_string()) {
            refuse(object, "uri is not a string (TYPE_MISMATCH)");
        } else {
            const std::string uri = uriIt->get<std::string>();
            if (uri.rfind("data:", 0) == 0) {
                checkDataUri(object, uri, {"application/gltf-buffer", "application/octet-stream"});
                actual = *base64DecodedLength(uri);
                source = "its data: uri";
            } else {
                actual = checkExternalFile(object, uri, sandbox);
                source = quoted(uri);
            }
        }
        // tinygltf 2.7 needs the data to be exactly byteLength long.
        if (actual != *length)
            refuse(object, "byteLength " + str(*length) + " but " + source + " holds " +
                               str(actual) + " bytes (BUFFER_BYTE_LENGTH_MISMATCH)");
        lengths.push_back(*length);
    }
    return lengths;
}

void checkImages(const json& root, const std::vector<std::uint64_t>& bufferLengths,
                 const UriSandbox& sandbox) {
    const json* images = jsonArray(root, "images");
    if (!images)
        return;
    const json* views = jsonArray(root, "bufferViews");
    for (std::size_t i = 0; i < images->size(); ++i) {
        const json& image = (*images)[i];
        const std::string object = objectName("images", i, jsonName(image));
        const auto uriIt = image.find("uri");
        const bool hasView = image.contains("bufferView");
        if ((uriIt != image.end()) == hasView)
            refuse(object, "must have exactly one of uri and bufferView (ONE_OF_MISMATCH)");
        if (uriIt != image.end()) {
            if (!uriIt->is_string())
                refuse(object, "uri is not a string (TYPE_MISMATCH)");
            const std::string uri = uriIt->get<std::string>();
            if (uri.rfind("data:", 0) == 0)
                checkDataUri(object, uri, {"image/jpeg", "image/png"});
            else
                checkExternalFile(object, uri, sandbox);
            continue;
        }
        // tinygltf 2.7 forms a pointer into the buffer from this bufferView unchecked.
        const auto view = jsonIndex(image, "bufferView");
        if (!view || !views || *view >= views->size())
            refuse(object, "bufferView " + image["bufferView"].dump() +
                               " does not exist (UNRESOLVED_REFERENCE)");
        const json& v = (*views)[*view];
        const std::string viewObject = objectName("bufferViews", *view, jsonName(v));
        const auto buffer = jsonIndex(v, "buffer");
        if (!buffer || *buffer >= bufferLengths.size())
            refuse(viewObject, "buffer " + v.value("buffer", json()).dump() +
                                   " does not exist (UNRESOLVED_REFERENCE)");
        const auto length = jsonIndex(v, "byteLength");
        const std::uint64_t offset =
            v.contains("byteOffset") ? jsonIndex(v, "byteOffset").value_or(UINT64_MAX) : 0;
        if (!length || *length == 0 || offset == UINT64_MAX)
            refuse(viewObject, "byteOffset and byteLength must be integers, byteLength >= 1");
        if (offset > bufferLengths[*buffer] || *length > bufferLengths[*buffer] - offset)
            refuse(viewObject, "byteOffset " + str(offset) + " + byteLength " + str(*length) +
                                   " exceeds buffers[" + str(*buffer) + "] length " +
                                   str(bufferLengths[*buffer]) + " (BUFFER_VIEW_TOO_LONG)");
    }
}

// What tinygltf 2.7 refuses itself in messages that name no object: required properties and
// enumerations of accessors, buffer views, meshes and cameras.
void checkRequiredProperties(const json& root) {
    auto integer = [](const json& o, const char* key, std::uint64_t minimum) {
        const auto v = jsonIndex(o, key);
        return v && *v >= minimum;
    };
    if (const json* accessors = jsonArray(root, "accessors"))
        for (std::size_t i = 0; i < accessors->size(); ++i) {
            const json& a = (*accessors)[i];
            const std::string object = objectName("accessors", i, jsonName(a));
            static const std::set<std::int64_t> componentTypes = {5120, 5121, 5122,
                                                                  5123, 5125, 5126};
            const auto componentType = a.find("componentType");
            if (componentType == a.end() || !componentType->is_number_integer() ||
                componentTypes.count(componentType->get<std::int64_t>()) == 0)
                refuse(object, "componentType " +
                                   (componentType == a.end() ? "missing" : componentType->dump()) +
                                   " is not a glTF component type (VALUE_NOT_IN_LIST)");
            static const std::set<std::string> types = {"SCALAR", "VEC2", "VEC3", "VEC4",
                                                        "MAT2",   "MAT3", "MAT4"};
            const auto type = a.find("type");
            if (type == a.end() || !type->is_string() || types.count(type->get<std::string>()) == 0)
                refuse(object, "type " + (type == a.end() ? "missing" : type->dump()) +
                                   " is not a glTF accessor type (VALUE_NOT_IN_LIST)");
            if (!integer(a, "count", 1))
                refuse(object, "count must be an integer of at least 1");
        }
    if (const json* views = jsonArray(root, "bufferViews"))
        for (std::size_t i = 0; i < views->size(); ++i) {
            const json& v = (*views)[i];
            const std::string object = objectName("bufferViews", i, jsonName(v));
            if (!integer(v, "buffer", 0))
                refuse(object, "buffer must be the index of a buffer (UNDEFINED_PROPERTY)");
            if (!integer(v, "byteLength", 1))
                refuse(object, "byteLength must be an integer of at least 1");
        }
    if (const json* meshes = jsonArray(root, "meshes"))
        for (std::size_t m = 0; m < meshes->size(); ++m) {
            const json& mesh = (*meshes)[m];
            const std::string object = objectName("meshes", m, jsonName(mesh));
            const json* primitives = jsonArray(mesh, "primitives");
            if (!primitives || primitives->empty())
                refuse(object, "has no primitives");
            for (std::size_t p = 0; p < primitives->size(); ++p) {
                const json& primitive = (*primitives)[p];
                if (!primitive.is_object() || !primitive.contains("attributes") ||
                    !primitive["attributes"].is_object())
                    refuse(object + " primitives[" + str(p) + "]",
                           "attributes must be an object (UNDEFINED_PROPERTY)");
            }
        }
    if (const json* cameras = jsonArray(root, "cameras"))
        for (std::size_t i = 0; i < cameras->size(); ++i) {
            const json& c = (*cameras)[i];
            const auto type = c.find("type");
            if (type == c.end() || !type->is_string())
                refuse(objectName("cameras", i, jsonName(c)),
                       "type must be \"perspective\" (UNDEFINED_PROPERTY)");
        }
}

// tinygltf 2.7 refuses an indices accessor without a valid bufferView in a message of its own.
void checkPrimitiveIndices(const json& root) {
    const json* meshes = jsonArray(root, "meshes");
    if (!meshes)
        return;
    const json* accessors = jsonArray(root, "accessors");
    const json* views = jsonArray(root, "bufferViews");
    for (std::size_t m = 0; m < meshes->size(); ++m) {
        const json* primitives = jsonArray((*meshes)[m], "primitives");
        if (!primitives)
            continue;
        for (std::size_t p = 0; p < primitives->size(); ++p) {
            const json& primitive = (*primitives)[p];
            if (!primitive.is_object() || !primitive.contains("indices"))
                continue;
            const std::string object =
                objectName("meshes", m, jsonName((*meshes)[m])) + " primitives[" + str(p) + "]";
            const auto index = jsonIndex(primitive, "indices");
            if (!index || !accessors || *index >= accessors->size())
                refuse(object, "indices " + primitive["indices"].dump() +
                                   " does not exist (UNRESOLVED_REFERENCE)");
            const json& accessor = (*accessors)[*index];
            const std::string accessorObject = objectName("accessors", *index, jsonName(accessor));
            if (!accessor.contains("bufferView"))
                refuse(accessorObject, "indices without a bufferView are not supported");
            const auto view = jsonIndex(accessor, "bufferView");
            if (!view || !views || *view >= views->size())
                refuse(accessorObject, "bufferView " + accessor["bufferView"].dump() +
                                           " does not exist (UNRESOLVED_REFERENCE)");
        }
    }
}

// ---- Member types: what each glTF property vitrum reads must be (TYPE_MISMATCH) ----

// tinygltf skips a property of the wrong type and goes on with its default: a material whose
// pbrMetallicRoughness is an array would silently draw white. Every property vitrum reads is
// checked here against the glTF schema's type; unknown properties are left alone, as glTF
// allows.
enum class Kind { Index, Integer, Number, String, Boolean, Object, Array };

struct Field;
using Schema = std::vector<Field>;

struct Field {
    const char* key;
    Kind kind;
    const Schema* members = nullptr; // an object's members, or those of an array's objects
    Kind element = Kind::Object;     // an array's elements
    std::size_t length = 0;          // an array's exact length; 0: any
};

Field indexArray(const char* key) { return {key, Kind::Array, nullptr, Kind::Index}; }
Field numbers(const char* key, std::size_t length = 0) {
    return {key, Kind::Array, nullptr, Kind::Number, length};
}
Field object(const char* key, const Schema& members) { return {key, Kind::Object, &members}; }
Field objects(const char* key, const Schema& members) {
    return {key, Kind::Array, &members, Kind::Object};
}

const char* kindName(Kind kind) {
    switch (kind) {
    case Kind::Index: return "an index";
    case Kind::Integer: return "an integer";
    case Kind::Number: return "a number";
    case Kind::String: return "a string";
    case Kind::Boolean: return "a boolean";
    case Kind::Object: return "an object";
    case Kind::Array: return "an array";
    }
    return "?";
}

bool isKind(const json& value, Kind kind) {
    switch (kind) {
    case Kind::Index: // a negative or fractional index is refused as unresolved, below
    case Kind::Integer: return value.is_number_integer();
    case Kind::Number: return value.is_number();
    case Kind::String: return value.is_string();
    case Kind::Boolean: return value.is_boolean();
    case Kind::Object: return value.is_object();
    case Kind::Array: return value.is_array();
    }
    return false;
}

// At most 40 characters of the value as JSON, ASCII only (the rest escaped), so that a
// message stays short and on one line.
std::string shortDump(const json& value) {
    std::string text = value.dump(-1, ' ', true);
    if (text.size() > 40)
        text = text.substr(0, 37) + "...";
    return text;
}

void checkValue(const std::string& object, const std::string& path, const json& value, Kind kind,
                const Schema* members);

void checkMembers(const std::string& object, const std::string& prefix, const json& item,
                  const Schema& schema) {
    for (const Field& field : schema) {
        const auto it = item.find(field.key);
        if (it == item.end())
            continue;
        const std::string path = prefix.empty() ? field.key : prefix + "." + field.key;
        checkValue(object, path, *it, field.kind, field.members);
        if (field.kind != Kind::Array)
            continue;
        if (field.length != 0 && it->size() != field.length)
            refuse(object, path + " has " + str(it->size()) + " elements, not " +
                               str(field.length) + " (ARRAY_LENGTH_NOT_IN_LIST)");
        for (std::size_t i = 0; i < it->size(); ++i)
            checkValue(object, path + "[" + str(i) + "]", (*it)[i], field.element, field.members);
    }
}

void checkValue(const std::string& object, const std::string& path, const json& value, Kind kind,
                const Schema* members) {
    const std::string what = (path.empty() ? "" : path + " ") + shortDump(value);
    if (!isKind(value, kind)) {
        // A number that is no index: a reference to nothing, as a missing object is.
        const bool unresolvedIndex = kind == Kind::Index && value.is_number();
        refuse(object, what + " is not " + kindName(kind) +
                           (unresolvedIndex ? " (UNRESOLVED_REFERENCE)" : " (TYPE_MISMATCH)"));
    }
    if (kind == Kind::Index && value.is_number_integer() && !value.is_number_unsigned() &&
        value.get<std::int64_t>() < 0)
        refuse(object, what + " is not an index (UNRESOLVED_REFERENCE)");
    if (kind == Kind::Object && members)
        checkMembers(object, path, value, *members);
}

const Schema& rootSchema() {
    using K = Kind;
    static const Schema transform = {numbers("offset", 2),
                                     {"rotation", K::Number},
                                     numbers("scale", 2),
                                     {"texCoord", K::Integer}};
    static const Schema textureExtensions = {object("KHR_texture_transform", transform)};
    static const Schema textureInfo = {{"index", K::Index},
                                       {"texCoord", K::Integer},
                                       {"scale", K::Number},
                                       {"strength", K::Number},
                                       object("extensions", textureExtensions),
                                       {"extras", K::Object}};
    static const Schema pbr = {numbers("baseColorFactor", 4),
                               object("baseColorTexture", textureInfo),
                               {"metallicFactor", K::Number},
                               {"roughnessFactor", K::Number},
                               object("metallicRoughnessTexture", textureInfo)};
    static const Schema transmission = {{"transmissionFactor", K::Number},
                                        object("transmissionTexture", textureInfo)};
    static const Schema volume = {{"thicknessFactor", K::Number},
                                  object("thicknessTexture", textureInfo),
                                  {"attenuationDistance", K::Number},
                                  numbers("attenuationColor", 3)};
    static const Schema ior = {{"ior", K::Number}};
    static const Schema materialExtensions = {object("KHR_materials_transmission", transmission),
                                              object("KHR_materials_volume", volume),
                                              object("KHR_materials_ior", ior),
                                              {"KHR_materials_unlit", K::Object}};
    static const Schema material = {{"name", K::String},
                                    object("pbrMetallicRoughness", pbr),
                                    object("normalTexture", textureInfo),
                                    object("occlusionTexture", textureInfo),
                                    object("emissiveTexture", textureInfo),
                                    numbers("emissiveFactor", 3),
                                    {"alphaMode", K::String},
                                    {"alphaCutoff", K::Number},
                                    {"doubleSided", K::Boolean},
                                    object("extensions", materialExtensions),
                                    {"extras", K::Object}};
    static const Schema nodeLight = {{"light", K::Index}};
    static const Schema nodeExtensions = {object("KHR_lights_punctual", nodeLight)};
    static const Schema node = {{"name", K::String},
                                indexArray("children"),
                                {"mesh", K::Index},
                                {"camera", K::Index},
                                {"skin", K::Index},
                                numbers("matrix", 16),
                                numbers("translation", 3),
                                numbers("rotation", 4),
                                numbers("scale", 3),
                                numbers("weights"),
                                object("extensions", nodeExtensions),
                                {"extras", K::Object}};
    static const Schema attributes = {{"POSITION", K::Index},   {"NORMAL", K::Index},
                                      {"TEXCOORD_0", K::Index}, {"TEXCOORD_1", K::Index},
                                      {"COLOR_0", K::Index},    {"TANGENT", K::Index}};
    static const Schema primitive = {object("attributes", attributes),
                                     {"indices", K::Index},
                                     {"material", K::Index},
                                     {"mode", K::Integer},
                                     {"targets", K::Array},
                                     {"extras", K::Object}};
    static const Schema mesh = {{"name", K::String},
                                objects("primitives", primitive),
                                numbers("weights"),
                                {"extras", K::Object}};
    static const Schema accessor = {{"name", K::String},
                                    {"bufferView", K::Index},
                                    {"byteOffset", K::Integer},
                                    {"componentType", K::Integer},
                                    {"normalized", K::Boolean},
                                    {"count", K::Integer},
                                    {"type", K::String},
                                    numbers("max"),
                                    numbers("min"),
                                    {"sparse", K::Object}};
    static const Schema bufferView = {{"name", K::String},        {"buffer", K::Index},
                                      {"byteOffset", K::Integer}, {"byteLength", K::Integer},
                                      {"byteStride", K::Integer}, {"target", K::Integer}};
    static const Schema buffer = {
        {"name", K::String}, {"uri", K::String}, {"byteLength", K::Integer}};
    static const Schema image = {
        {"name", K::String}, {"uri", K::String}, {"mimeType", K::String}, {"bufferView", K::Index}};
    static const Schema texture = {
        {"name", K::String}, {"sampler", K::Index}, {"source", K::Index}};
    static const Schema sampler = {{"name", K::String},
                                   {"magFilter", K::Integer},
                                   {"minFilter", K::Integer},
                                   {"wrapS", K::Integer},
                                   {"wrapT", K::Integer}};
    static const Schema perspective = {
        {"yfov", K::Number}, {"znear", K::Number}, {"zfar", K::Number}, {"aspectRatio", K::Number}};
    static const Schema camera = {{"name", K::String},
                                  {"type", K::String},
                                  object("perspective", perspective),
                                  {"orthographic", K::Object}};
    static const Schema scene = {{"name", K::String}, indexArray("nodes"), {"extras", K::Object}};
    static const Schema channelTarget = {{"node", K::Index}, {"path", K::String}};
    static const Schema channel = {{"sampler", K::Index}, object("target", channelTarget)};
    static const Schema animationSampler = {
        {"input", K::Index}, {"output", K::Index}, {"interpolation", K::String}};
    static const Schema animation = {
        {"name", K::String}, objects("channels", channel), objects("samplers", animationSampler)};
    static const Schema spot = {{"innerConeAngle", K::Number}, {"outerConeAngle", K::Number}};
    static const Schema light = {{"name", K::String},  {"type", K::String},
                                 numbers("color", 3),  {"intensity", K::Number},
                                 {"range", K::Number}, object("spot", spot)};
    static const Schema lights = {objects("lights", light)};
    static const Schema rootExtensions = {object("KHR_lights_punctual", lights)};
    static const Schema root = {{"scene", K::Index},
                                object("extensions", rootExtensions),
                                {"extras", K::Object},
                                objects("scenes", scene),
                                objects("nodes", node),
                                objects("meshes", mesh),
                                objects("accessors", accessor),
                                objects("bufferViews", bufferView),
                                objects("buffers", buffer),
                                objects("materials", material),
                                objects("textures", texture),
                                objects("images", image),
                                objects("samplers", sampler),
                                objects("cameras", camera),
                                objects("animations", animation)};
    return root;
}

// Each top-level object is named as the other refusals name it (`materials[0] "Texture"`) and
// the property by its path inside it (`pbrMetallicRoughness.baseColorTexture.index`).
void checkTypes(const json& root) {
    for (const Field& field : rootSchema()) {
        const auto it = root.find(field.key);
        if (it == root.end())
            continue;
        if (field.kind != Kind::Array) {
            checkValue(field.key, "", *it, field.kind, field.members);
            continue;
        }
        // checkRootArrays has checked that the array and its elements are objects.
        for (std::size_t i = 0; i < it->size(); ++i) {
            const json& item = (*it)[i];
            const std::string object = objectName(field.key, i, jsonName(item));
            checkMembers(object, "", item, *field.members);
        }
    }
    // tinygltf reads a node's matrix and then skips its translation, rotation and scale.
    if (const json* nodes = jsonArray(root, "nodes"))
        for (std::size_t i = 0; i < nodes->size(); ++i) {
            const json& node = (*nodes)[i];
            if (node.contains("matrix") && (node.contains("translation") ||
                                            node.contains("rotation") || node.contains("scale")))
                refuse(objectName("nodes", i, jsonName(node)),
                       "has both a matrix and translation, rotation or scale "
                       "(NODE_MATRIX_TRS)");
        }
}

// ---- The parsed model ----

void checkBufferViews(const tinygltf::Model& model) {
    for (std::size_t i = 0; i < model.bufferViews.size(); ++i) {
        const tinygltf::BufferView& v = model.bufferViews[i];
        const std::string object = objectName("bufferViews", i, v.name);
        if (!inRange(v.buffer, model.buffers))
            refuse(object, unresolved("buffer", v.buffer));
        if (v.byteLength == 0)
            refuse(object, "byteLength must be at least 1");
        const tinygltf::Buffer& b = model.buffers[static_cast<std::size_t>(v.buffer)];
        const std::uint64_t size = b.data.size();
        if (v.byteOffset > size || v.byteLength > size - v.byteOffset)
            refuse(object, "byteOffset " + str(v.byteOffset) + " + byteLength " +
                               str(v.byteLength) + " exceeds " +
                               objectName("buffers", static_cast<std::size_t>(v.buffer), b.name) +
                               " length " + str(size) + " (BUFFER_VIEW_TOO_LONG)");
        if (v.byteStride != 0 && (v.byteStride < 4 || v.byteStride > 252 || v.byteStride % 4))
            refuse(object, "byteStride " + str(v.byteStride) +
                               " is not a multiple of 4 in [4, 252] "
                               "(BUFFER_VIEW_INVALID_BYTE_STRIDE)");
    }
}

void checkAccessors(const tinygltf::Model& model) {
    for (std::size_t i = 0; i < model.accessors.size(); ++i) {
        const tinygltf::Accessor& a = model.accessors[i];
        const std::string object = objectName("accessors", i, a.name);
        if (a.sparse.isSparse)
            refuse(object, "sparse accessors are not supported");
        if (a.bufferView < 0)
            refuse(object, "accessors without a bufferView are not supported");
        if (!inRange(a.bufferView, model.bufferViews))
            refuse(object, unresolved("bufferView", a.bufferView));
        if (componentBytes(a.componentType) == 0 || a.componentType == 5124)
            refuse(object, "componentType " + std::to_string(a.componentType) +
                               " is not a glTF component type (VALUE_NOT_IN_LIST)");
        if (componentCount(a.type) == 0)
            refuse(object, "type is not a glTF accessor type (VALUE_NOT_IN_LIST)");
        if (a.count == 0)
            refuse(object, "count 0: an accessor holds at least one element");
        const auto view = static_cast<std::size_t>(a.bufferView);
        const tinygltf::BufferView& v = model.bufferViews[view];
        const std::string viewObject = objectName("bufferViews", view, v.name);
        // Components are read in place: each must start on a multiple of its size.
        const auto component = static_cast<std::uint64_t>(componentBytes(a.componentType));
        if (a.byteOffset % component != 0)
            refuse(object, "byteOffset " + str(a.byteOffset) + " is not a multiple of the " +
                               str(component) + " bytes of its component type " +
                               "(ACCESSOR_OFFSET_ALIGNMENT)");
        if ((v.byteOffset + a.byteOffset) % component != 0)
            refuse(object, "byteOffset " + str(a.byteOffset) + " in " + viewObject +
                               " at byteOffset " + str(v.byteOffset) + " starts at byte " +
                               str(v.byteOffset + a.byteOffset) + ", not a multiple of the " +
                               str(component) + " bytes of its component type " +
                               "(ACCESSOR_TOTAL_OFFSET_ALIGNMENT)");
        const auto components = static_cast<std::size_t>(componentCount(a.type));
        for (const auto& [bound, values] :
             {std::pair{"min", &a.minValues}, std::pair{"max", &a.maxValues}})
            if (!values->empty() && values->size() != components)
                refuse(object, std::string(bound) + " has " + str(values->size()) +
                                   " numbers, not the " + str(components) + " of a " +
                                   typeName(a.type) + " (ARRAY_LENGTH_NOT_IN_LIST)");
        const std::uint64_t element = elementBytes(a);
        if (v.byteStride != 0 && v.byteStride < element)
            refuse(object, "byteStride " + str(v.byteStride) + " of " + viewObject +
                               " is less than the element's " + str(element) +
                               " bytes (ACCESSOR_SMALL_BYTESTRIDE)");
        const std::uint64_t stride = v.byteStride != 0 ? v.byteStride : element;
        std::uint64_t end = 0;
        const bool overflow = __builtin_mul_overflow(stride, std::uint64_t{a.count - 1}, &end) ||
                              __builtin_add_overflow(end, element, &end) ||
                              __builtin_add_overflow(end, std::uint64_t{a.byteOffset}, &end);
        if (overflow || end > v.byteLength) {
            const std::string sum = stride == element
                                        ? "byteOffset " + str(a.byteOffset) + " + " + str(a.count) +
                                              " elements × " + str(element) + " bytes"
                                        : "byteOffset " + str(a.byteOffset) + " + " +
                                              str(a.count - 1) + " strides × " + str(stride) +
                                              " bytes + " + str(element) + " bytes";
            refuse(object, sum + " = " + (overflow ? "more than 2^64" : str(end)) + " exceeds " +
                               viewObject + " length " + str(v.byteLength) +
                               " (ACCESSOR_TOO_LONG)");
        }
    }
}

struct Format {
    int type;
    int componentType;
    bool normalized;
};

void checkFormat(const tinygltf::Model& model, const std::string& object,
                 const std::string& attribute, int index, std::initializer_list<Format> allowed) {
    const tinygltf::Accessor& a = model.accessors[static_cast<std::size_t>(index)];
    for (const Format& f : allowed)
        if (a.type == f.type && a.componentType == f.componentType &&
            (a.normalized == f.normalized || f.componentType == floatType))
            return;
    std::string list;
    for (const Format& f : allowed)
        list += std::string(list.empty() ? "" : ", ") + typeName(f.type) + " " +
                (f.normalized ? "normalized " : "") + componentName(f.componentType);
    refuse(object, attribute + " " +
                       objectName("accessors", static_cast<std::size_t>(index), a.name) + " is " +
                       typeName(a.type) + " " + (a.normalized ? "normalized " : "") +
                       componentName(a.componentType) + ", not " + list +
                       " (MESH_PRIMITIVE_ATTRIBUTES_ACCESSOR_INVALID_FORMAT)");
}

const std::uint8_t* accessorBase(const tinygltf::Model& model, const tinygltf::Accessor& a) {
    const tinygltf::BufferView& v = model.bufferViews[static_cast<std::size_t>(a.bufferView)];
    return model.buffers[static_cast<std::size_t>(v.buffer)].data.data() + v.byteOffset +
           a.byteOffset;
}

void checkIndexValues(const tinygltf::Model& model, int index, std::size_t vertexCount,
                      const std::string& primitive) {
    const tinygltf::Accessor& a = model.accessors[static_cast<std::size_t>(index)];
    const tinygltf::BufferView& v = model.bufferViews[static_cast<std::size_t>(a.bufferView)];
    const std::size_t bytes = static_cast<std::size_t>(componentBytes(a.componentType));
    const std::size_t stride = v.byteStride != 0 ? v.byteStride : bytes;
    const std::uint8_t* base = accessorBase(model, a);
    for (std::size_t i = 0; i < a.count; ++i) {
        std::uint32_t value = 0;
        if (bytes == 1) {
            value = base[i * stride];
        } else if (bytes == 2) {
            std::uint16_t s;
            std::memcpy(&s, base + i * stride, 2);
            value = s;
        } else {
            std::memcpy(&value, base + i * stride, 4);
        }
        if (value >= vertexCount)
            refuse(objectName("accessors", static_cast<std::size_t>(index), a.name),
                   "index " + str(value) + " (element " + str(i) +
                       ") is not below the vertex count " + str(vertexCount) + " of " + primitive +
                       " (ACCESSOR_INDEX_OOB)");
    }
}

void checkMeshes(const tinygltf::Model& model) {
    for (std::size_t m = 0; m < model.meshes.size(); ++m) {
        const tinygltf::Mesh& mesh = model.meshes[m];
        const std::string meshObject = objectName("meshes", m, mesh.name);
        if (mesh.primitives.empty())
            refuse(meshObject, "has no primitives");
        for (std::size_t p = 0; p < mesh.primitives.size(); ++p) {
            const tinygltf::Primitive& primitive = mesh.primitives[p];
            const std::string object = meshObject + " primitives[" + str(p) + "]";
            for (const auto& [attribute, index] : primitive.attributes)
                if (!inRange(index, model.accessors))
                    refuse(object, attribute + " " + unresolved("accessor", index));
            for (const auto& target : primitive.targets)
                for (const auto& [attribute, index] : target)
                    if (!inRange(index, model.accessors))
                        refuse(object,
                               "morph target " + attribute + " " + unresolved("accessor", index));
            if (primitive.material != -1 && !inRange(primitive.material, model.materials))
                refuse(object, unresolved("material", primitive.material));
            const auto position = primitive.attributes.find("POSITION");
            if (position == primitive.attributes.end())
                refuse(object, "has no POSITION (MESH_PRIMITIVE_NO_POSITION)");
            const std::size_t vertexCount =
                model.accessors[static_cast<std::size_t>(position->second)].count;
            for (const auto& [attribute, index] : primitive.attributes) {
                const std::size_t count = model.accessors[static_cast<std::size_t>(index)].count;
                if (count != vertexCount)
                    refuse(object, attribute + " has " + str(count) + " elements but POSITION " +
                                       str(vertexCount) +
                                       " (MESH_PRIMITIVE_UNEQUAL_ACCESSOR_COUNT)");
            }
            constexpr int vec2 = TINYGLTF_TYPE_VEC2, vec3 = TINYGLTF_TYPE_VEC3,
                          vec4 = TINYGLTF_TYPE_VEC4;
            checkFormat(model, object, "POSITION", position->second, {{vec3, floatType, false}});
            const auto& attributes = primitive.attributes;
            if (const auto it = attributes.find("NORMAL"); it != attributes.end())
                checkFormat(model, object, "NORMAL", it->second, {{vec3, floatType, false}});
            if (const auto it = attributes.find("TEXCOORD_0"); it != attributes.end())
                checkFormat(
                    model, object, "TEXCOORD_0", it->second,
                    {{vec2, floatType, false}, {vec2, ubyteType, true}, {vec2, ushortType, true}});
            if (const auto it = attributes.find("COLOR_0"); it != attributes.end())
                checkFormat(model, object, "COLOR_0", it->second,
                            {{vec3, floatType, false},
                             {vec3, ubyteType, true},
                             {vec3, ushortType, true},
                             {vec4, floatType, false},
                             {vec4, ubyteType, true},
                             {vec4, ushortType, true}});

            if (primitive.mode < 0 || primitive.mode > 6)
                refuse(object, "mode " + std::to_string(primitive.mode) +
                                   " is not a glTF mode (VALUE_NOT_IN_LIST)");
            // Points and lines have no surface to show: refused rather than dropped, so that
            // a picture is never silently missing them.
            if (primitive.mode < TINYGLTF_MODE_TRIANGLES)
                refuse(object, "mode " + std::to_string(primitive.mode) +
                                   " (points or lines) is not supported; only triangles, "
                                   "strips and fans are");
            std::size_t count = vertexCount;
            if (primitive.indices != -1) {
                const tinygltf::Accessor& a =
                    model.accessors[static_cast<std::size_t>(primitive.indices)];
                const std::string indicesObject =
                    objectName("accessors", static_cast<std::size_t>(primitive.indices), a.name);
                if (a.type != TINYGLTF_TYPE_SCALAR || a.normalized ||
                    (a.componentType != ubyteType && a.componentType != ushortType &&
                     a.componentType != uintType))
                    refuse(object, "indices " + indicesObject + " is " + typeName(a.type) + " " +
                                       componentName(a.componentType) +
                                       ", not SCALAR UNSIGNED_BYTE, UNSIGNED_SHORT or "
                                       "UNSIGNED_INT (MESH_PRIMITIVE_INDICES_ACCESSOR_INVALID_"
                                       "FORMAT)");
                checkIndexValues(model, primitive.indices, vertexCount, object);
                count = a.count;
            }
            if (primitive.mode == TINYGLTF_MODE_TRIANGLES && count % 3 != 0)
                refuse(object, "triangles need a multiple of 3 vertices, not " + str(count) +
                                   " (MESH_PRIMITIVE_INCOMPATIBLE_MODE)");
            if (primitive.mode != TINYGLTF_MODE_TRIANGLES && count < 3)
                refuse(object, "a strip or fan needs at least 3 vertices, not " + str(count) +
                                   " (MESH_PRIMITIVE_INCOMPATIBLE_MODE)");
        }
    }
}

void checkFinite(const std::string& object, const char* property, const std::vector<double>& values,
                 std::size_t size) {
    if (values.empty())
        return;
    if (values.size() != size)
        refuse(object, std::string(property) + " has " + str(values.size()) + " numbers, not " +
                           str(size) + " (INVALID_ARRAY_LENGTH)");
    for (std::size_t i = 0; i < values.size(); ++i)
        if (!std::isfinite(static_cast<float>(values[i])))
            refuse(object, std::string(property) + "[" + str(i) + "] is " +
                               (std::isnan(values[i]) ? "NaN" : "not finite as a float") +
                               " (INVALID_FLOAT)");
}

void checkNodes(const tinygltf::Model& model) {
    const std::size_t n = model.nodes.size();
    std::vector<int> parent(n, -1);
    for (std::size_t i = 0; i < n; ++i) {
        const tinygltf::Node& node = model.nodes[i];
        const std::string object = objectName("nodes", i, node.name);
        if (node.mesh != -1 && !inRange(node.mesh, model.meshes))
            refuse(object, unresolved("mesh", node.mesh));
        if (node.camera != -1 && !inRange(node.camera, model.cameras))
            refuse(object, unresolved("camera", node.camera));
        if (node.skin != -1 && !inRange(node.skin, model.skins))
            refuse(object, unresolved("skin", node.skin));
        for (int child : node.children) {
            if (!inRange(child, model.nodes))
                refuse(object, "child " + unresolved("node", child));
            const auto c = static_cast<std::size_t>(child);
            if (c == i)
                refuse(object, "is its own child (NODE_LOOP)");
            if (parent[c] != -1)
                refuse(objectName("nodes", c, model.nodes[c].name),
                       "has two parents, nodes[" + str(static_cast<std::size_t>(parent[c])) +
                           "] and nodes[" + str(i) + "] (NODE_LOOP)");
            parent[c] = static_cast<int>(i);
        }
        checkFinite(object, "matrix", node.matrix, 16);
        checkFinite(object, "translation", node.translation, 3);
        checkFinite(object, "rotation", node.rotation, 4);
        checkFinite(object, "scale", node.scale, 3);
        if (!node.rotation.empty()) {
            double length2 = 0.0;
            for (double q : node.rotation)
                length2 += q * q;
            if (std::abs(std::sqrt(length2) - 1.0) > 1e-3)
                refuse(object, "rotation is not a unit quaternion (ROTATION_NON_UNIT)");
        }
    }
    // With at most one parent each, a node that no parentless node reaches lies on or under a
    // cycle; the node reported is on the cycle itself.
    std::vector<char> reached(n, 0);
    std::vector<std::size_t> stack;
    for (std::size_t i = 0; i < n; ++i)
        if (parent[i] == -1)
            stack.push_back(i);
    while (!stack.empty()) {
        const std::size_t i = stack.back();
        stack.pop_back();
        reached[i] = 1;
        for (int child : model.nodes[i].children)
            stack.push_back(static_cast<std::size_t>(child));
    }
    for (std::size_t i = 0; i < n; ++i) {
        if (reached[i])
            continue;
        std::size_t onCycle = i;
        for (std::size_t step = 0; step < n; ++step)
            onCycle = static_cast<std::size_t>(parent[onCycle]);
        std::size_t lowest = onCycle;
        for (auto k = static_cast<std::size_t>(parent[onCycle]); k != onCycle;
             k = static_cast<std::size_t>(parent[k]))
            lowest = std::min(lowest, k);
        refuse(objectName("nodes", lowest, model.nodes[lowest].name),
               "is its own ancestor (NODE_LOOP)");
    }
    for (std::size_t s = 0; s < model.scenes.size(); ++s) {
        const tinygltf::Scene& scene = model.scenes[s];
        const std::string object = objectName("scenes", s, scene.name);
        std::set<int> seen;
        for (int root : scene.nodes) {
            if (!inRange(root, model.nodes))
                refuse(object, unresolved("node", root));
            if (!seen.insert(root).second)
                refuse(object,
                       "lists nodes[" + std::to_string(root) + "] twice (VALUE_NOT_UNIQUE)");
            if (parent[static_cast<std::size_t>(root)] != -1)
                refuse(object, "root nodes[" + std::to_string(root) + "] has a parent, nodes[" +
                                   std::to_string(parent[static_cast<std::size_t>(root)]) +
                                   "] (SCENE_NON_ROOT_NODE)");
        }
    }
    if (model.defaultScene != -1 && !inRange(model.defaultScene, model.scenes))
        refuse("scene", unresolved("scene", model.defaultScene));
}

void checkTextureInfo(const tinygltf::Model& model, const std::string& object, const char* property,
                      int index) {
    if (index != -1 && !inRange(index, model.textures))
        refuse(object, std::string(property) + " " + unresolved("texture", index));
}

void checkMaterialsAndTextures(const tinygltf::Model& model) {
    for (std::size_t i = 0; i < model.materials.size(); ++i) {
        const tinygltf::Material& m = model.materials[i];
        const std::string object = objectName("materials", i, m.name);
        const tinygltf::PbrMetallicRoughness& pbr = m.pbrMetallicRoughness;
        checkTextureInfo(model, object, "baseColorTexture", pbr.baseColorTexture.index);
        checkTextureInfo(model, object, "metallicRoughnessTexture",
                         pbr.metallicRoughnessTexture.index);
        checkTextureInfo(model, object, "normalTexture", m.normalTexture.index);
        checkTextureInfo(model, object, "occlusionTexture", m.occlusionTexture.index);
        checkTextureInfo(model, object, "emissiveTexture", m.emissiveTexture.index);
    }
    for (std::size_t i = 0; i < model.textures.size(); ++i) {
        const tinygltf::Texture& t = model.textures[i];
        const std::string object = objectName("textures", i, t.name);
        if (t.source == -1)
            refuse(object, "has no source image (image extensions are not supported)");
        if (!inRange(t.source, model.images))
            refuse(object, unresolved("source image", t.source));
        if (t.sampler != -1 && !inRange(t.sampler, model.samplers))
            refuse(object, unresolved("sampler", t.sampler));
    }
    for (std::size_t i = 0; i < model.samplers.size(); ++i) {
        const tinygltf::Sampler& s = model.samplers[i];
        const std::string object = objectName("samplers", i, s.name);
        auto oneOf = [](int v, std::initializer_list<int> list) {
            for (int x : list)
                if (v == x)
                    return true;
            return false;
        };
        if (!oneOf(s.magFilter, {-1, 9728, 9729}))
            refuse(object, "magFilter " + std::to_string(s.magFilter) +
                               " is not a glTF filter (VALUE_NOT_IN_LIST)");
        if (!oneOf(s.minFilter, {-1, 9728, 9729, 9984, 9985, 9986, 9987}))
            refuse(object, "minFilter " + std::to_string(s.minFilter) +
                               " is not a glTF filter (VALUE_NOT_IN_LIST)");
        if (!oneOf(s.wrapS, {33071, 33648, 10497}) || !oneOf(s.wrapT, {33071, 33648, 10497}))
            refuse(object, "wrapS or wrapT is not a glTF wrap mode (VALUE_NOT_IN_LIST)");
    }
}

void checkCameras(const tinygltf::Model& model) {
    for (std::size_t i = 0; i < model.cameras.size(); ++i) {
        const tinygltf::Camera& c = model.cameras[i];
        const std::string object = objectName("cameras", i, c.name);
        if (c.type == "orthographic")
            refuse(object, "orthographic cameras are not supported");
        if (c.type != "perspective")
            refuse(object, "type " + quoted(c.type) + " is not perspective (VALUE_NOT_IN_LIST)");
        const tinygltf::PerspectiveCamera& p = c.perspective;
        // Finite as the 32-bit floats vitrum computes with.
        auto positive = [](double v) { return std::isfinite(static_cast<float>(v)) && v > 0.0; };
        if (!positive(p.yfov))
            refuse(object, "yfov " + formatNumber(p.yfov) + " must be a positive number");
        if (p.yfov >= std::numbers::pi)
            refuse(object, "yfov " + formatNumber(p.yfov) +
                               " must be less than pi: no perspective sees 180 degrees or more "
                               "(CAMERA_YFOV_GEQUAL_PI)");
        if (!positive(p.znear))
            refuse(object, "znear " + formatNumber(p.znear) + " must be a positive number");
        // tinygltf gives 0 for an absent zfar or aspectRatio.
        if (p.zfar != 0.0 && !positive(p.zfar))
            refuse(object, "zfar " + formatNumber(p.zfar) +
                               " must be a positive number a 32-bit float holds");
        if (p.zfar != 0.0 && !(p.zfar > p.znear))
            refuse(object, "zfar " + formatNumber(p.zfar) + " must be greater than znear " +
                               formatNumber(p.znear) + " (CAMERA_ZFAR_LEQUAL_ZNEAR)");
        if (p.aspectRatio != 0.0 && !positive(p.aspectRatio))
            refuse(object, "aspectRatio must be a positive number");
    }
}

} // namespace

int componentBytes(int componentType) {
    switch (componentType) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case ubyteType: return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case ushortType: return 2;
    case uintType:
    case floatType: return 4;
    default: return 0;
    }
}

void checkBeforeParsing(const json& root, const Container& container, const UriSandbox& sandbox) {
    checkRootArrays(root);
    checkAsset(root);
    checkTypes(root);
    const std::vector<std::uint64_t> bufferLengths = checkBuffers(root, container, sandbox);
    checkImages(root, bufferLengths, sandbox);
    checkRequiredProperties(root);
    checkPrimitiveIndices(root);
}

void checkModel(const tinygltf::Model& model) {
    checkBufferViews(model);
    checkAccessors(model);
    checkMeshes(model);
    checkNodes(model);
    checkMaterialsAndTextures(model);
    checkCameras(model);
    for (std::size_t i = 0; i < model.images.size(); ++i) {
        const tinygltf::Image& image = model.images[i];
        if (image.bufferView == -1 && image.image.empty())
            refuse(objectName("images", i, image.name),
                   "uri " + quoted(image.uri) + " could not be read");
        if (image.bufferView != -1 && !inRange(image.bufferView, model.bufferViews))
            refuse(objectName("images", i, image.name), unresolved("bufferView", image.bufferView));
    }
}

} // namespace vitrum::gltf
