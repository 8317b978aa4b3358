// The scene model: what a glTF file means by ../shared/SCENES.md, flattened for rendering.
// Positions and directions are in world space (metres, +Y up) unless a name says otherwise;
// colours are linear RGB.
#pragma once

#include "vitrum/geometry.h"

#include <glm/glm.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace vitrum {

// By SCENES.md "Surfaces": glass first, then unlit, then mirror, then lit.
enum class MaterialKind { Unlit, Lit, Mirror, Glass };
const char* toString(MaterialKind kind);

// glTF sampler codes (the GL enums), with glTF's defaults.
struct Sampler {
    int magFilter = 9729; // GL_LINEAR
    int minFilter = 9987; // GL_LINEAR_MIPMAP_LINEAR
    int wrapS = 10497;    // GL_REPEAT
    int wrapT = 10497;
};

// Decoded texture pixels, RGBA8 with sRGB-encoded colour, row 0 at the top.
struct TextureImage {
    std::string name;
    int width = 0;
    int height = 0;
    std::vector<std::uint8_t> rgba;
};

struct Texture {
    int image = -1; // index into Scene::images
    Sampler sampler;
};

struct Material {
    std::string name;
    MaterialKind kind = MaterialKind::Lit;
    glm::vec4 baseColorFactor{1.0f};
    int baseColorTexture = -1; // index into Scene::textures, or -1
    int baseColorTexCoord = 0; // only TEXCOORD_0 is read; other sets are refused
    float metallic = 1.0f;
    float roughness = 1.0f;
    bool hasMetallicRoughnessTexture = false;
    float transmission = 0.0f; // KHR_materials_transmission
    float thickness = 0.0f;    // KHR_materials_volume; > 0 makes the mesh a closed volume
    float ior = 1.5f;          // KHR_materials_ior
    bool doubleSided = false;
    // glTF's emissive and occlusion maps, read only by layer expressions (their `emissive` and
    // `occlusion` layers): SCENES.md's rules for the kinds use neither.
    glm::vec3 emissiveFactor{0.0f};
    int emissiveTexture = -1;  // index into Scene::textures, or -1
    int occlusionTexture = -1; // index into Scene::textures, or -1; its red channel
    // extras.vitrum.layers: the layer expression (vitrum/layers.h) that shades it instead of
    // its kind's built-in one; empty for none.
    std::string layers;

    bool isVolume() const { return kind == MaterialKind::Glass && thickness > 0.0f; }
};

// Object-space vertex; colour defaults to white when the primitive has no COLOR_0.
struct Vertex {
    glm::vec3 position{0.0f};
    glm::vec3 normal{0.0f, 0.0f, 1.0f};
    glm::vec2 uv{0.0f};
    glm::vec4 color{1.0f};
};

// Always an indexed triangle list, whatever the glTF mode (strips and fans are unrolled).
struct Primitive {
    std::vector<Vertex> vertices;
    std::vector<std::uint32_t> indices;
    int material = 0; // index into Scene::materials; a glTF primitive without one gets the default
};

struct Mesh {
    std::string name;
    std::vector<Primitive> primitives;
};

// How a refraction portal transforms the observer (the paper's Eqs. 10-13 and variants).
enum class RefractionMode {
    Paper,         // P where the view direction meets the plane, O' = P - |Vi| Vref
    PaperCenter,   // the same with P = the portal's centre
    Axis,          // O' = P - (n2/n1) |Vi| Vref: the virtual eye at the apparent distance
    ApparentDepth, // the real eye; what lies behind the plane scaled by n1/n2 along its normal
    None,          // straight through
    // The real eye; each vertex behind the plane moved to where exact refraction shows it
    // (a 1-D Snell solve per vertex, long edges tessellated; see README "Portals").
    Vertex,
};
const char* toString(RefractionMode mode);
// Parses the names above as written on the command line and in extras ("paper",
// "paper-center", "axis", "apparent-depth", "vertex", "none"); false for anything else.
bool parseRefractionMode(const std::string& text, RefractionMode& mode);

// Per-portal settings from a node's extras.vitrum, applying to every portal of its mesh:
// "resolution" (portal image size in pixels, N for N × N), "refraction" (a mode name) and
// "range" (metres: farther from the eye that sees it, the portal gets no view of its own).
struct PortalSettings {
    std::optional<int> resolution;
    std::optional<RefractionMode> refraction;
    std::optional<float> range;
};

// One node that draws a mesh, with its flattened world matrix.
struct Instance {
    std::string name; // the node's name, or "nodes[i]" when it has none
    int node = -1;    // the glTF node index, or -1 for scenes made in code
    int mesh = -1;    // index into Scene::meshes
    glm::mat4 world{1.0f};
    int cell = 0; // index into Scene::cells
    PortalSettings portalSettings;
};

// A perspective camera; `world` is rigid (scale removed) and the camera looks down its -Z.
struct Camera {
    std::string name; // the node's name
    glm::mat4 world{1.0f};
    float yfov = 0.8f; // radians
    float znear = 0.05f;
    std::optional<float> zfar;        // absent: infinite
    std::optional<float> aspectRatio; // ignored for rendering: the viewport's aspect wins

    glm::vec3 position() const { return glm::vec3(world[3]); }
    glm::vec3 forward() const { return -glm::normalize(glm::vec3(world[2])); }
    glm::vec3 up() const { return glm::normalize(glm::vec3(world[1])); }
};

enum class LightType { Directional, Point, Spot };

// KHR_lights_punctual, in world space. Directional: E = colour × intensity; point and spot:
// colour × intensity / d², zero beyond `range`; spot adds the extension's cone falloff.
struct Light {
    std::string name;
    LightType type = LightType::Point;
    glm::vec3 color{1.0f};
    float intensity = 1.0f;
    std::optional<float> range;
    glm::vec3 position{0.0f};
    glm::vec3 direction{0.0f, 0.0f, -1.0f}; // where the light points (unit)
    float innerConeAngle = 0.0f;            // radians
    float outerConeAngle = 0.7853982f;
};

// How glass divides light between reflection and refraction; `Exact` is the dielectric
// formula, `None` sets F = 0 except under total internal reflection (F = 1).
enum class FresnelMode { Schlick, Exact, None };

// Scene-wide settings from extras.vitrum.
struct SceneSettings {
    glm::vec3 background{0.0f};
    glm::vec3 ambient{0.1f};
    FresnelMode fresnel = FresnelMode::Schlick;
};

enum class PortalKind { Mirror, Glass };
const char* toString(PortalKind kind);

// One connected group of coplanar faces of a mirror or glass mesh (SCENES.md "Portals").
struct Portal {
    std::string name; // "<instance>#<k>"
    PortalKind kind = PortalKind::Mirror;
    int instance = -1;  // index into Scene::instances
    int primitive = -1; // index into the instance mesh's primitives
    int material = -1;  // index into Scene::materials
    Plane plane;        // normal from the faces' winding: the front (outside of a volume)
    std::vector<glm::vec3> outline;       // outer boundary, counter-clockwise seen from the front
    std::vector<std::uint32_t> triangles; // indices into the primitive's triangle list
    float area = 0.0f;                    // m²
    glm::vec3 centroid{0.0f};             // area-weighted
    bool volume = false; // a face of a closed glass volume (its outside is the front)
    float ior = 1.0f;    // index inside the volume (glass), 1 otherwise
};

// A cell for visibility (SCENES.md "Cells"). A scene without cells has one, named "".
struct Cell {
    std::string name;
    Bounds bounds; // extras.vitrum.bounds, or the world bounds of what the cell holds
    bool explicitBounds = false;
};

// A node with extras.vitrum.portal joining two cells; never drawn.
struct CellPortal {
    std::string name;
    int cells[2] = {-1, -1};
    Plane plane;
    std::vector<glm::vec3> polygon; // convex, world space
};

struct Scene {
    std::string source; // the file it came from, or "<default>"
    std::vector<TextureImage> images;
    std::vector<Texture> textures;
    std::vector<Material> materials;
    std::vector<Mesh> meshes;
    std::vector<Instance> instances;
    std::vector<Camera> cameras;
    std::vector<Light> lights;
    SceneSettings settings;
    std::vector<Portal> portals;
    std::vector<Cell> cells;
    std::vector<CellPortal> cellPortals;

    // World bounds of every instance's vertices.
    Bounds bounds() const;
    // Triangles over all instances (what one full draw of the scene submits).
    std::size_t triangleCount() const;
    // The camera named `name`, or nullptr.
    const Camera* findCamera(const std::string& name) const;
};

// A camera for scenes that have none: looking at the scene's bounds along -Z from far enough
// that they fit a 45° vertical field of view.
Camera framingCamera(const Scene& scene);

} // namespace vitrum
