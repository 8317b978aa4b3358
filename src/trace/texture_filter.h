// The tracer's texture filtering: each texture's mip pyramid built as glGenerateMipmap builds it
// for the rasterizer's SRGB8_ALPHA8 textures (src/render/gpu_scene.cpp), sampled by GL's rules
// for the sampler's filters and wrap modes, at a level of detail from a ray cone (Akenine-Möller
// et al., "Texture Level of Detail Strategies for Real-Time Ray Tracing", Ray Tracing Gems 20).
#pragma once

#include "vitrum/scene.h"

#include <glm/glm.hpp>

#include <vector>

namespace vitrum {

// One level in linear RGBA (colour decoded from sRGB, alpha linear), row 0 at the top.
struct MipLevel {
    int width = 0, height = 0;
    std::vector<glm::vec4> texels;
};

struct MipTexture {
    std::vector<MipLevel> levels; // level 0 first, down to 1 × 1
    Sampler sampler;
};

// Level 0 decoded from sRGB; each further level (floor(w / 2) × floor(h / 2), at least 1) as
// Mesa's glGenerateMipmap makes it: a linear-filtered blit of the level above, in linear
// values, stored back as sRGB8 (so each level is quantized before the next is made from it).
// For even sizes the blit is a 2 × 2 box filter; for odd ones it samples bilinearly at the
// destination texel's centre mapped onto the level above, with edges clamped.
MipTexture buildMipTexture(const TextureImage& image, const Sampler& sampler);

// The level of detail of a ray cone of width `coneWidth` (m) meeting a surface at cos θ =
// `cosTheta` (ray against the geometric normal) on a triangle whose UV density is
// `texelDensityLog2` = 0.5 log2(texel area / world area), texel area in level-0 texels²:
// λ = texelDensityLog2 + log2(coneWidth) − log2|cos θ|.
float coneLod(float texelDensityLog2, float coneWidth, float cosTheta);

// GL's texture lookup at `uv` with level of detail `lod` (λ before clamping; −∞ for "no
// footprint"): magFilter when λ ≤ c (c = 0.5 for a LINEAR magFilter with a NEAREST_MIPMAP_*
// minFilter, else 0), else minFilter: NEAREST and LINEAR on level 0, *_MIPMAP_NEAREST on the
// nearest level, *_MIPMAP_LINEAR between the two levels around λ; nearest or bilinear within a
// level; the sampler's wrap modes in each level's own size.
glm::vec4 sampleTexture(const MipTexture& texture, glm::vec2 uv, float lod);

} // namespace vitrum
