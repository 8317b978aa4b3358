// A layer expression's pass (vitrum/layers.h) as GLSL: the function surface.frag's main calls
// for the fragment's colour, and the alpha its blending takes.
#pragma once

#include "vitrum/layers.h"

#include <string>

namespace vitrum {

// `vec4 layerColour()`: one statement a node, in the expression's order, over what
// surface.frag's main has set (layerBase, layerNormal, layerFresnel) and its lookups; the
// pass's glTF textures are layerTextures[0], [1], ... in the pass's order. Its alpha is the
// pass's α (LayerBlend::Alpha), else 1.
std::string layerPassGlsl(const LayerExpression& expression, const LayerPass& pass);

// Whether the pass computes a node of kind `op`.
bool layerPassUses(const LayerExpression& expression, const LayerPass& pass, LayerOp op);

} // namespace vitrum
