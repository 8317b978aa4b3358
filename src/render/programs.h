// The renderer's GL programs: one variant per way a view places geometry and per material
// shading, built from the GLSL files of src/render/shaders/ with the defines of the variant
// and of shader_interface.h, compiled when a frame first needs them and kept.
#pragma once

#include "gl/handles.h"
#include "plan/view_tree.h"
#include "render/shader_interface.h"
#include "vitrum/error.h"
#include "vitrum/scene.h"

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

// Whether a material's program samples its base colour texture: a mirror shows its reflection
// tinted by the factor alone; the others modulate by the texture where they have one.
bool sampledTexture(const Material& material, Shading shading);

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
    auto operator<=>(const ProgramKey&) const = default;
};

ProgramKey::Geometry geometryOf(const View& view);

// Scenes with more lights than this loop over them in the shader instead of listing them.
inline constexpr size_t kMaxListedLights = 64;

// surface.frag's LIGHT_SUM: every light of the scene with its type as a constant; empty (the
// loop) for more than kMaxListedLights.
std::string lightSum(const Scene& scene);

// Compiles and links one variant. A driver's error names the shader file and line.
Result<gl::Program> buildProgram(const ProgramKey& key, const std::string& lights);

// The program that draws a finished frame into a host's framebuffer, encoded to sRGB
// (Renderer::drawFrameInto).
Result<gl::Program> buildPresentProgram();

// The variants a scene's frames use, made on demand and kept for the renderer's life.
class ProgramVariants {
public:
    // `lightCount` is the lights buffer's (GpuScene::lightCount).
    ProgramVariants(const Scene& scene, int lightCount);

    struct Compiled {
        gl::Program program;
        unsigned viewSerial = 0; // the view whose uniforms it holds (the renderer's serial)
    };

    // Builds what a frame with views placing geometry as `geometries` says needs: every
    // material's variant, with the frame's points and grid, and the fading ones for mirrors
    // and glass when `fades`.
    Status prepare(const std::vector<ProgramKey::Geometry>& geometries, bool points, bool grid,
                   bool fades);

    // The variant for `key`; null when prepare() did not make it.
    Compiled* find(const ProgramKey& key);

private:
    const Scene& scene_;
    int lightCount_;
    std::string listedLights_;
    std::vector<std::pair<Shading, bool>> materialVariants_; // (shading, textured)
    std::map<ProgramKey, Compiled> programs_;
};

} // namespace vitrum
