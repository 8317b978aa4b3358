// The scenes the benchmarks time (`vitrum bench`): the default room with glass panes placed in
// front of a camera, as the paper's Table 1 counts refraction portals, and two facing mirrors
// for recursion depth. Made in code so that every run times the same geometry.
#pragma once

#include "vitrum/scene.h"

namespace vitrum {

// The default room without its glass cube and wall mirror, with `panes` thin glass panes (one
// refraction portal each, n = 1.5) facing the "overview" camera 2.2 m in front of it: rows of
// six (of eight above twelve panes), each pane 85 % of its cell in a 3.6 m × 1.6 m grid, so
// that every pane is in view and none hides another. With `extraTriangles` > 0, a sphere of
// about that many triangles stands behind the panes (seen through them), for triangle scaling.
Scene makePaneRoom(int panes, int extraTriangles = 0);

// Two parallel 3 m × 2 m mirrors 3.8 m apart in a closed lit room, with a ball between them;
// `facingMirrorsCamera()` looks into one at an angle, so each depth level adds one view.
Scene makeFacingMirrorsRoom();
Camera facingMirrorsCamera();

} // namespace vitrum
