#include "render/programs.h"

#include "gl/shader.h"
#include "math/check.h"
#include "render/shader_interface.h"
#include "render/shader_sources.h"

#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <initializer_list>
#include <string_view>

namespace vitrum {
namespace {

// The names of the parts of every stage's source (see stageSource): the preamble, then the
// shader files.
std::vector<std::string_view> sourceNames() {
    std::vector<std::string_view> names{"preamble"};
    for (const ShaderFile& file : shaderFiles())
        names.push_back(file.name);
    return names;
}

// One stage: the version, the variant's defines and the interface's, then each file with its
// lines numbered from its place in shaderFiles() plus one (gl::linkProgram), so that errors
// point into the file.
std::string stageSource(const std::string& defines, std::initializer_list<std::string_view> files) {
    std::string source = "#version 450 core\n" + defines + shader::glslInterface();
    const std::span<const ShaderFile> all = shaderFiles();
    for (const std::string_view name : files) {
        const auto file = std::find_if(all.begin(), all.end(),
                                       [&](const ShaderFile& f) { return f.name == name; });
        VITRUM_CHECK(file != all.end());
        VITRUM_CHECK_LT(std::count(file->text.begin(), file->text.end(), '\n'),
                        gl::kLinesPerSource);
        source +=
            "#line " + std::to_string((file - all.begin() + 1) * gl::kLinesPerSource + 1) + "\n";
        source += file->text;
    }
    return source;
}

} // namespace

Shading shadingOf(const Material& material) {
    switch (material.kind) {
    case MaterialKind::Mirror: return kMirror;
    case MaterialKind::Glass: return kGlass;
    case MaterialKind::Lit: return kLit;
    default: return kBaseColour;
    }
}

bool sampledTexture(const Material& material, Shading shading) {
    return shading != kMirror && material.baseColorTexture >= 0;
}

ProgramKey::Geometry geometryOf(const View& view) {
    if (view.warp.count == 0)
        return ProgramKey::kForward;
    return view.warp.parallel ? ProgramKey::kWarp : ProgramKey::kChain;
}

std::string lightSum(const Scene& scene) {
    if (scene.lights.size() > kMaxListedLights)
        return {};
    if (scene.lights.empty())
        return "#define LIGHT_COUNT 1\n#define LIGHT_SUM\n"; // one unused light keeps it valid
    std::string sum =
        "#define LIGHT_COUNT " + std::to_string(scene.lights.size()) + "\n#define LIGHT_SUM";
    for (size_t i = 0; i < scene.lights.size(); ++i) {
        const LightType type = scene.lights[i].type;
        const int code = shader::lightTypeCode(type);
        sum += " sum += lightIrradiance(lights[" + std::to_string(i) + "], " +
               std::to_string(code) + ", n);";
    }
    return sum + "\n";
}

Result<gl::Program> buildProgram(const ProgramKey& key, const std::string& lights) {
    const std::string defines = "#define SHADING " + std::to_string(key.shading) +
                                "\n#define TEXTURED " + std::to_string(key.textured ? 1 : 0) +
                                "\n#define WRITE_POINTS " + std::to_string(key.points ? 1 : 0) +
                                "\n#define GRID_MAPPING " + std::to_string(key.grid ? 1 : 0) +
                                "\n#define FADE " + std::to_string(key.fade ? 1 : 0) + "\n" +
                                lights;
    const std::vector<std::string_view> names = sourceNames();
    const std::string name = "shader (shading " + std::to_string(key.shading) + ")";
    if (key.geometry == ProgramKey::kForward)
        return gl::linkProgram("forward " + name, stageSource(defines, {"forward.vert"}), {}, {},
                               stageSource(defines, {"fresnel.glsl", "surface.frag"}), names);
    const std::string warped =
        defines + (key.geometry == ProgramKey::kChain ? "#define CHAIN_WARP\n" : "");
    return gl::linkProgram(
        (key.geometry == ProgramKey::kChain ? "chain vertex-mode " : "vertex-mode ") + name,
        stageSource(warped, {"warp.vert"}),
        stageSource(warped, {"refracted_path.glsl", "warp.tesc"}),
        stageSource(warped, {"refracted_path.glsl", "warp.tese"}),
        stageSource(defines + "#define WARPED_VIEW\n", {"fresnel.glsl", "surface.frag"}), names);
}

Result<gl::Program> buildPresentProgram() {
    const std::vector<std::string_view> names = sourceNames();
    return gl::linkProgram("present", stageSource({}, {"present.vert"}), {}, {},
                           stageSource({}, {"present.frag"}), names);
}

ProgramVariants::ProgramVariants(const Scene& scene, int lightCount)
    : scene_(scene), lightCount_(lightCount), listedLights_(lightSum(scene)) {
    for (const Mesh& mesh : scene.meshes)
        for (const Primitive& primitive : mesh.primitives) {
            const Material& m = scene.materials[primitive.material];
            const std::pair<Shading, bool> variant{shadingOf(m), sampledTexture(m, shadingOf(m))};
            if (std::find(materialVariants_.begin(), materialVariants_.end(), variant) ==
                materialVariants_.end())
                materialVariants_.push_back(variant);
        }
}

Status ProgramVariants::prepare(const std::vector<ProgramKey::Geometry>& geometries, bool points,
                                bool grid, bool fades) {
    for (const ProgramKey::Geometry geometry : geometries)
        for (const auto& [shading, textured] : materialVariants_)
            for (const bool fading : {false, true}) {
                const ProgramKey key{geometry, shading, textured, points, grid, fading};
                if (programs_.contains(key) ||
                    (fading && (!fades || (shading != kMirror && shading != kGlass))))
                    continue;
                Result<gl::Program> built = buildProgram(key, listedLights_);
                if (!built)
                    return built.error();
                const GLuint id = built->id();
                glProgramUniform3fv(id, shader::kAmbient, 1,
                                    glm::value_ptr(scene_.settings.ambient));
                glProgramUniform1i(id, shader::kLightCount, lightCount_);
                programs_.emplace(key, Compiled{std::move(built).value()});
            }
    return {};
}

ProgramVariants::Compiled* ProgramVariants::find(const ProgramKey& key) {
    const auto found = programs_.find(key);
    return found == programs_.end() ? nullptr : &found->second;
}

} // namespace vitrum
