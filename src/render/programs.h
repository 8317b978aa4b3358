// The renderer's GL programs: one variant per way a view places geometry and per material
// shading, built from the GLSL files of src/render/shaders/ with the defines of the variant
// and of shader_interface.h, compiled when a frame first needs them and kept.
#pragma once

#include "gl/handles.h"
#include "plan/view_tree.h"
#include "render/shader_interface.h"
#include "vitrum/error.h"
#include "vitrum/layers.h"
#include "vitrum/scene.h"

#include <array>
#include <compare>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace vitrum {

// surface.frag's SHADING: SCENES.md's L = B, lit, mirror and glass.
enum Shading {
    kBaseColour = shader::kShadingBaseColour,
    kLit = shader::kShadingLit,
    kMirror = shader::kShadingMirror,
    kGlass = shader::kShadingGlass
};

Shading shadingOf(const Material& material);

// What a program is made for: how its view places geometry (as it is, or tessellated and
// warped by vertex mode through parallel planes or a chain) and what its fragment stage
// computes.
struct ProgramKey {
    enum Geometry { kForward, kWarp, kChain } geometry = kForward;
    Shading shading = kBaseColour;
    bool textured = false; // samples the base colour texture
    bool points = false;   // writes world points (RenderSettings::writePoints)
    bool grid = false;     // the paper's grid mapping (Mapping::Kind::Grid)
    bool fade = false;     // mirrors and glass: mixes in a previous image (FADE)
    // The pass of a layer expression its fragment stage computes: its GLSL (layerPassGlsl)
    // by its index among the distinct pass sources (ProgramVariants interns them, so that a
    // key stays a few integers, copied and compared on every draw), sampling `layerTextures`
    // glTF textures.
    int layers = 0;
    int layerTextures = 0;
    auto operator<=>(const ProgramKey&) const = default;
};

ProgramKey::Geometry geometryOf(const View& view);

// Scenes with more lights than this loop over them in the shader instead of listing them.
inline constexpr size_t kMaxListedLights = 64;

// surface.frag's LIGHT_SUM: every light of the scene with its type as a constant; empty (the
// loop) for more than kMaxListedLights.
std::string lightSum(const Scene& scene);

// Compiles and links one variant, its fragment stage computing the layer pass `layerGlsl`
// (key.layers' source). A driver's error names the shader file and line, and `material` (the
// first material the variant draws) when given.
Result<gl::Program> buildProgram(const ProgramKey& key, const std::string& layerGlsl,
                                 const std::string& lights, const std::string& material = {});

// The program that draws a finished frame into a host's framebuffer, encoded to sRGB
// (Renderer::drawFrameInto).
Result<gl::Program> buildPresentProgram();

// One pass of a material's layer expression, as the renderer draws it: how it blends, the
// glTF textures it binds (from shader::kLayerTexturesUnit on), and the key of its program
// but for the view's geometry, the frame's points and grid, and the fade.
struct MaterialPass {
    LayerBlend blend = LayerBlend::Replace;
    std::vector<int> textures;
    ProgramKey key;
};

// The variants a scene's frames use, made on demand and kept for the renderer's life.
class ProgramVariants {
public:
    // `lightCount` is the lights buffer's (GpuScene::lightCount).
    ProgramVariants(const Scene& scene, int lightCount);

    struct Compiled {
        gl::Program program;
        unsigned viewSerial = 0; // the view whose uniforms it holds (the renderer's serial)
        // Its portalEdges uniforms hold edges (the renderer's PortalEdges): while they do not,
        // a portal without any needs no upload (llvmpipe copies a program's uniforms again
        // for the next draw after each upload).
        bool holdsPortalEdges = false;
    };

    // Splits every drawn material's layer expression into passes of at most `textureUnits`
    // units (refusing, with the material's name, one that cannot be split), and builds what a
    // frame with views placing geometry as `geometries` says needs: every pass's variant, with
    // the frame's points and grid, and the fading ones for mirrors and glass when `fades`.
    Status prepare(const std::vector<ProgramKey::Geometry>& geometries, bool points, bool grid,
                   bool fades, int textureUnits);

    // The passes of material `material` at the last prepare's units; `whole`: its expression
    // in one pass whatever the units (glass fading over what lies behind it blends once).
    const std::vector<MaterialPass>& passes(int material, bool whole = false) const;

    // Whether material `material`'s expression blurs its reflection (or refraction) image, so
    // that the view drawing that image makes its mip chain; after prepare.
    bool blurs(int material, bool refraction) const {
        return blurs_[static_cast<std::size_t>(material)][refraction ? 1 : 0];
    }

    // What the last prepare() compiled: programs and milliseconds.
    std::size_t lastCompiled() const { return lastCompiled_; }
    double lastCompileMilliseconds() const { return lastCompileMilliseconds_; }

    // The variant for `key`; null when prepare() did not make it.
    Compiled* find(const ProgramKey& key);

private:
    Status splitMaterials(int textureUnits);

    // key.layers' index for a pass source, interning it.
    int internLayers(std::string glsl);

    const Scene& scene_;
    int lightCount_;
    std::map<std::string, int> layerIds_;  // each distinct pass source's index
    std::vector<std::string> layerSources_; // by index
    std::string listedLights_;
    std::vector<bool> drawn_; // by material: some primitive draws with it
    int textureUnits_ = 0;    // that the passes were split for; 0 before the first prepare
    std::vector<std::vector<MaterialPass>> passes_, wholes_; // by material
    std::vector<std::array<bool, 2>> blurs_;                 // by material
    std::map<ProgramKey, Compiled> programs_;
    std::size_t lastCompiled_ = 0;
    double lastCompileMilliseconds_ = 0.0;
};

} // namespace vitrum
