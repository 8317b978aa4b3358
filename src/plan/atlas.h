// Where one level of the view tree puts its portal images: side by side in one texture (an
// atlas), so that the level is drawn into one framebuffer. On llvmpipe every change of
// framebuffer rasterizes the work queued so far and waits for its threads (about 70 µs on
// these machines, whatever was drawn): 129 views a frame, 129 waits. No GL here: the renderer
// draws into the rectangles.
#pragma once

#include <glm/glm.hpp>

#include <vector>

namespace vitrum {

// An atlas's sides are whole tiles of llvmpipe's rasterizer (64 pixels), so that clearing it
// clears no tile that no image uses, and its size repeats from frame to frame for the pool.
inline constexpr int kAtlasTile = 64;

// Only images of fewer texels than this share an atlas; larger ones get targets of their own.
// The wait saved is the same for any image, and larger images were slower in an atlas than
// alone: the peer room's twelve 128² and 256² mirror images by 7 %, and the default room was
// slower with its two vertex-mode images (144x160 and 176x176) in its atlases (BENCHMARKS.md,
// "a level's small images in one atlas"). Why, we did not find out.
inline constexpr int kAtlasMaxImageTexels = 128 * 128;

struct AtlasLayout {
    int width = 0, height = 0;       // texels, multiples of kAtlasTile; 0 when nothing fits
    std::vector<glm::ivec2> origins; // each image's lower-left texel, in the order given
};

// Packs images of these sizes (texels, each side at least 1) in shelves, the tallest first, no
// two overlapping, into an atlas about as wide as it is high. An empty layout (width 0) when
// there are none or they do not fit in maxSide × maxSide.
AtlasLayout packAtlas(const std::vector<glm::ivec2>& sizes, int maxSide);

} // namespace vitrum
