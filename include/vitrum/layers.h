// The multi-texture lighting framework (the paper's Section 2, Eq. 1): a material's colour is
// an expression over layers (its textures, the portal images, lighting, constants), combined
// inside one pass and, where a pass would bind more texture units than the hardware has, split
// into passes joined by framebuffer blending. The grammar is in the README ("Layer
// expressions"); every material is shaded by one: its extras.vitrum.layers, or the built-in
// expression of its kind (builtinLayers).
#pragma once

#include "vitrum/error.h"
#include "vitrum/scene.h"

#include <glm/glm.hpp>

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace vitrum {

// A value is a colour (RGBA) or a scalar; a scalar stands for the colour with all four
// components equal where a colour is expected.
enum class LayerType { Scalar, Colour };

enum class LayerOp {
    Number,       // a constant scalar
    Rgb,          // rgb(r, g, b): a constant colour, alpha 1
    Base,         // B of SCENES.md: baseColorFactor × baseColorTexture × COLOR_0
    Factor,       // baseColorFactor alone (the tint of mirrors and glass)
    VertexColour, // COLOR_0 (white without one)
    Lighting,     // A + Σ lights max(0, N·Lᵢ) Eᵢ: what SCENES.md's lit surfaces multiply B by
    Reflection,   // what the portal's reflection view sees here (mirrors and glass)
    Refraction,   // what its refraction view sees here (glass)
    Transmission, // KHR_materials_transmission's factor t
    Emissive,     // glTF's emissiveFactor × emissiveTexture (black without them)
    Occlusion,    // glTF's occlusionTexture's red channel, a scalar (1 without one)
    Texture,      // texture(i[, du, dv]): the scene's glTF texture i at TEXCOORD_0, scrolling
    Add,
    Subtract,
    Multiply,
    Lerp,    // lerp(a, b, t) = a (1 − t) + b t
    Fresnel, // fresnel(a, b) = F a + (1 − F) b, F SCENES.md's Fresnel term (glass)
    Offset,  // offset(image, by, s): image looked up s × (by.rg × 2 − 1) away (texture space)
    Alpha,   // alpha(c): a colour's alpha, as a scalar
    Blur     // blur(image, r): a portal image blurred by roughness r in [0, 1] (its mip chain)
};

struct LayerNode {
    LayerOp op = LayerOp::Number;
    LayerType type = LayerType::Colour;
    std::size_t position = 0; // of its first character in the expression's text, from 0
    std::vector<int> args;    // indices into LayerExpression::nodes
    glm::vec3 value{0.0f};    // Number: x; Rgb: the colour; Offset: x is s
    int texture = -1;         // Texture: index into Scene::textures
    glm::vec2 scroll{0.0f};   // Texture: texture coordinates per second
    bool red = false;         // Texture: its red channel as a scalar (occlusion)
};

// A parsed expression: its nodes, every argument before the node that takes it, the value
// last. Named definitions (`name = expression;`) are resolved into the nodes.
struct LayerExpression {
    std::vector<LayerNode> nodes;
    int root() const { return static_cast<int>(nodes.size()) - 1; }
};

// A mistake in an expression: where (from 0) and why.
struct LayerProblem {
    std::size_t position = 0;
    std::string reason;
};

// Parses `text` by the README's grammar: names, arities and types are checked here; what
// depends on the material (its kind's layers, its scene's textures) is checkLayers's.
// Never longer than kMaxLayerNodes nodes.
struct LayerParse {
    LayerExpression expression;
    std::optional<LayerProblem> problem;
};
LayerParse parseLayers(std::string_view text);
inline constexpr std::size_t kMaxLayerNodes = 256;

// Whether `expression` may shade `material` of a scene with `textureCount` textures: the
// portal images of its kind, Fresnel on glass only, textures that exist.
std::optional<LayerProblem> checkLayers(const LayerExpression& expression, const Material& material,
                                        std::size_t textureCount);

// The expression of SCENES.md's rule for the material's kind (what it is shaded by without
// extras.vitrum.layers): "base" (unlit), "base * lighting" (lit), "factor * reflection"
// (mirror), "fresnel(reflection, factor * refraction)" (glass, t = 1) and
// "lerp(base * lighting, fresnel(reflection, factor * refraction), transmission)" (t < 1).
std::string builtinLayers(const Material& material);

// The expression with the layers that stand for the material's own glTF maps (emissive,
// occlusion) made into texture lookups and constants, as the renderer and the tracer evaluate
// it.
LayerExpression bindLayers(const LayerExpression& expression, const Material& material);

// Whether the expression looks up the reflection (or refraction) image blurred, so that the
// view drawing it makes its mip chain.
bool layersBlur(const LayerExpression& expression, bool refraction);

// The material's expression text: its own layers, or builtinLayers.
std::string layersOf(const Material& material);

// "extras.vitrum.layers, column 8: unknown layer 'refelction' ...": a problem in a material's
// expression, for a message that names the material before it.
std::string describeLayerProblem(const LayerProblem& problem);

// ---- Passes (Eqs. 1-4) ----

// How a pass joins what the passes before it left in the framebuffer F: its colour C replaces
// F (the first pass), or F + C, F × C, F − C, or F (1 − α) + C α with α the pass's alpha.
enum class LayerBlend { Replace, Add, Modulate, Subtract, Alpha };

struct LayerPass {
    int colour = -1; // the node the pass draws
    LayerBlend blend = LayerBlend::Replace;
    // LayerBlend::Alpha: α is node `alpha` (a scalar) or, with alphaFresnel, the surface's
    // Fresnel term F; `complement` takes 1 − α instead.
    int alpha = -1;
    bool alphaFresnel = false;
    bool complement = false;
    // The glTF textures the pass samples (texture(i) layers), in the order of their units.
    std::vector<int> textures;
};

// The texture units a node's subtree binds in one pass: one per distinct glTF texture, one for
// the base colour texture where `base` is used and the material has one, one per portal image,
// and one per portal image's blurred lookup.
int layerTextureUnits(const LayerExpression& expression, int node, bool baseTextured);

// Splits the expression into passes of at most `units` texture units each, following its
// grouping (Eq. 3): the terms of a sum or product share passes while they fit, one pass
// joined to the next by adding or modulating; a difference subtracts its right side's passes;
// lerp and fresnel blend one of their colours by alpha over the other's passes. Where two
// terms both need passes of their own that blending cannot join, the result cannot be formed
// in the framebuffer (Eq. 4) and the split is refused, naming the operator.
struct LayerPasses {
    LayerExpression expression; // the passes' nodes: the expression's, and sums and products
                                // of the terms that share a pass
    std::vector<LayerPass> passes;
    std::optional<LayerProblem> problem;
};
LayerPasses splitLayers(const LayerExpression& expression, int units, bool baseTextured);

} // namespace vitrum
