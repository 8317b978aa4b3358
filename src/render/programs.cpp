#include "render/programs.h"

#include "gl/shader.h"
#include "math/check.h"
#include "render/layer_glsl.h"
#include "render/shader_interface.h"
#include "render/shader_sources.h"

#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <chrono>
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
    names.push_back("layer expression");
    return names;
}

// A layer pass's GLSL (layerPassGlsl), its lines numbered as the last of sourceNames().
std::string layerSource(const std::string& glsl) {
    return "#line " + std::to_string((shaderFiles().size() + 1) * gl::kLinesPerSource + 1) + "\n" +
           glsl;
}

// As many units as any expression needs: one pass.
constexpr int kUnlimitedUnits = 1 << 20;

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

Result<gl::Program> buildProgram(const ProgramKey& key, const std::string& layerGlsl,
                                 const std::string& lights, const std::string& material) {
    const std::string defines = "#define SHADING " + std::to_string(key.shading) +
                                "\n#define TEXTURED " + std::to_string(key.textured ? 1 : 0) +
                                "\n#define WRITE_POINTS " + std::to_string(key.points ? 1 : 0) +
                                "\n#define GRID_MAPPING " + std::to_string(key.grid ? 1 : 0) +
                                "\n#define FADE " + std::to_string(key.fade ? 1 : 0) + "\n" +
                                lights;
    // The layer pass only in the fragment stage, so that every pass of a material places its
    // vertices by the same code and later passes meet the first one's depth exactly.
    const std::string fragmentDefines =
        defines + "#define LAYER_TEXTURE_COUNT " + std::to_string(key.layerTextures) + "\n";
    const std::vector<std::string_view> names = sourceNames();
    const std::string name = "shader (shading " + std::to_string(key.shading) +
                             (material.empty() ? "" : ", material '" + material + "'") + ")";
    const std::string fragment =
        stageSource(fragmentDefines +
                        (key.geometry == ProgramKey::kForward ? "" : "#define WARPED_VIEW\n"),
                    {"fresnel.glsl", "surface.frag"}) +
        layerSource(layerGlsl);
    if (key.geometry == ProgramKey::kForward)
        return gl::linkProgram("forward " + name, stageSource(defines, {"forward.vert"}), {}, {},
                               fragment, names);
    const std::string warped =
        defines + (key.geometry == ProgramKey::kChain ? "#define CHAIN_WARP\n" : "");
    return gl::linkProgram(
        (key.geometry == ProgramKey::kChain ? "chain vertex-mode " : "vertex-mode ") + name,
        stageSource(warped, {"warp.vert"}),
        stageSource(warped, {"refracted_path.glsl", "warp.tesc"}),
        stageSource(warped, {"refracted_path.glsl", "warp.tese"}), fragment, names);
}

Result<gl::Program> buildPresentProgram() {
    const std::vector<std::string_view> names = sourceNames();
    return gl::linkProgram("present", stageSource({}, {"present.vert"}), {}, {},
                           stageSource({}, {"present.frag"}), names);
}

ProgramVariants::ProgramVariants(const Scene& scene, int lightCount)
    : scene_(scene), lightCount_(lightCount), listedLights_(lightSum(scene)),
      drawn_(scene.materials.size(), false), passes_(scene.materials.size()),
      wholes_(scene.materials.size()), blurs_(scene.materials.size(), {false, false}) {
    for (const Mesh& mesh : scene.meshes)
        for (const Primitive& primitive : mesh.primitives)
            drawn_[static_cast<std::size_t>(primitive.material)] = true;
}

Status ProgramVariants::splitMaterials(int textureUnits) {
    for (std::size_t i = 0; i < scene_.materials.size(); ++i) {
        if (!drawn_[i])
            continue;
        const Material& m = scene_.materials[i];
        LayerParse parsed = parseLayers(layersOf(m));
        std::optional<LayerProblem> problem =
            parsed.problem ? parsed.problem
                           : checkLayers(parsed.expression, m, scene_.textures.size());
        const bool baseTextured = m.baseColorTexture >= 0;
        if (!problem) {
            parsed.expression = bindLayers(parsed.expression, m);
            blurs_[i] = {layersBlur(parsed.expression, false), layersBlur(parsed.expression, true)};
        }
        for (const bool whole : {false, true}) {
            const LayerPasses split = splitLayers(
                parsed.expression, whole ? kUnlimitedUnits : textureUnits, baseTextured);
            if (!problem)
                problem = split.problem;
            if (problem)
                return Error{scene_.source + ": material '" + m.name +
                             "': " + describeLayerProblem(*problem)};
            std::vector<MaterialPass>& out = whole ? wholes_[i] : passes_[i];
            out.clear();
            for (const LayerPass& pass : split.passes) {
                MaterialPass drawn{pass.blend, pass.textures, {}};
                drawn.key.shading = shadingOf(m);
                drawn.key.textured =
                    baseTextured && layerPassUses(split.expression, pass, LayerOp::Base);
                drawn.key.layers = internLayers(layerPassGlsl(split.expression, pass));
                drawn.key.layerTextures = static_cast<int>(pass.textures.size());
                out.push_back(std::move(drawn));
            }
        }
    }
    textureUnits_ = textureUnits;
    return {};
}

Status ProgramVariants::prepare(const std::vector<ProgramKey::Geometry>& geometries, bool points,
                                bool grid, bool fades, int textureUnits) {
    lastCompiled_ = 0;
    lastCompileMilliseconds_ = 0.0;
    if (textureUnits != textureUnits_)
        if (Status split = splitMaterials(textureUnits); !split)
            return split;
    for (std::size_t m = 0; m < scene_.materials.size(); ++m) {
        if (!drawn_[m])
            continue;
        const Material& material = scene_.materials[m];
        const bool portal =
            material.kind == MaterialKind::Mirror || material.kind == MaterialKind::Glass;
        for (const ProgramKey::Geometry geometry : geometries)
            for (const bool whole : {false, true})
                for (const MaterialPass& pass : whole ? wholes_[m] : passes_[m])
                    for (const bool fading : {false, true}) {
                        // The whole expression only for glass that fades under the
                        // transparent range fallback; fading images only on portals.
                        if ((whole && (!fades || material.kind != MaterialKind::Glass)) ||
                            (fading && (!fades || !portal)))
                            continue;
                        ProgramKey key = pass.key;
                        key.geometry = geometry;
                        key.points = points;
                        key.grid = grid;
                        key.fade = fading;
                        if (programs_.contains(key))
                            continue;
                        const auto start = std::chrono::steady_clock::now();
                        Result<gl::Program> built =
                            buildProgram(key, layerSources_[static_cast<std::size_t>(key.layers)],
                                         listedLights_, material.name);
                        if (!built)
                            return built.error();
                        ++lastCompiled_;
                        lastCompileMilliseconds_ += std::chrono::duration<double, std::milli>(
                                                        std::chrono::steady_clock::now() - start)
                                                        .count();
                        const GLuint id = built->id();
                        glProgramUniform3fv(id, shader::kAmbient, 1,
                                            glm::value_ptr(scene_.settings.ambient));
                        glProgramUniform1i(id, shader::kLightCount, lightCount_);
                        programs_.emplace(std::move(key), Compiled{std::move(built).value()});
                    }
    }
    return {};
}

int ProgramVariants::internLayers(std::string glsl) {
    const auto [it, added] = layerIds_.try_emplace(glsl, static_cast<int>(layerSources_.size()));
    if (added)
        layerSources_.push_back(std::move(glsl));
    return it->second;
}

const std::vector<MaterialPass>& ProgramVariants::passes(int material, bool whole) const {
    return (whole ? wholes_ : passes_)[static_cast<std::size_t>(material)];
}

ProgramVariants::Compiled* ProgramVariants::find(const ProgramKey& key) {
    const auto found = programs_.find(key);
    return found == programs_.end() ? nullptr : &found->second;
}

} // namespace vitrum
