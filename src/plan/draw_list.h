// What a view draws of the scene's own geometry, and in what order: CPU culling and sorting
// of instances against a planned view (the renderer draws the list as it is).
#pragma once

#include "plan/view_tree.h"
#include "vitrum/scene.h"

#include <cstddef>
#include <vector>

namespace vitrum {

// Each instance's bounds in world space, [Scene::instances index].
std::vector<Bounds> instanceBounds(const Scene& scene);

// The instances `view` may show, nearest first (by the distance from its eye to their
// bounds), those around the eye (a room) last: those inside its frustum and on the kept side
// of its clip plane; in a warped view, those whose projection onto the first interface can
// reach the image (warpCullingPlanes); in a view inside a glass volume, only those that
// overlap the volume's bounds grown by `volumeTolerance` (metres), since every ray there
// leaves through one of its faces. `bounds` from instanceBounds().
std::vector<std::size_t> drawList(const Scene& scene, const std::vector<Bounds>& bounds,
                                  const View& view, float volumeTolerance);

// A warped view's culling planes: the frustum's side planes (they pass through the eye) that
// the eye's foot on the first interface lies outside of. A point X is drawn on the ray from
// the eye through its path's entry point P1, and P1 lies on the first plane between the eye's
// foot and X's projection onto it: where both are outside a side plane, so is P1, and X is not
// seen. Parallel planes only: through a chain of planes of their own, P1 need not lie there,
// and only the clip plane culls.
std::vector<glm::vec4> warpCullingPlanes(const View& view, const std::vector<glm::vec4>& frustum);

} // namespace vitrum
