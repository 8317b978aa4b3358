// The paper's grid mapping (Mapping::Kind::Grid) for every portal a frame draws, as the
// fragment stage's Grid storage block reads it (shaders/surface.frag, std430): for each portal
// draw, the grid rectangles of its reflection and refraction views (three vec4 each: origin,
// u, v) and the texture coordinates of their images at the (N + 1)² corners of each grid (vec2,
// row by row).
#pragma once

#include "plan/view_tree.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace vitrum {

struct PortalGrids {
    std::vector<std::uint8_t> bytes;
    std::vector<std::vector<std::size_t>> offsets; // [view][portal draw]: where its data starts
    std::size_t bytesPerDraw = 0;
};

// Each draw's data starts at a multiple of `alignment` (the GL's storage buffer offset
// alignment), so that each can be bound as a range of its own. A layer with no view gets a
// unit rectangle and the corners' coordinates under the identity (unused: the shader samples
// no image there). A
// vertex-mode child of a vertex-mode view sees each corner where that view draws it.
PortalGrids portalGrids(const ViewTree& tree, int n, std::size_t alignment);

} // namespace vitrum
