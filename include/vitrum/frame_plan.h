// What a frame will draw, for tools and hosts: the tree of portal views that the renderer
// plans for a camera (every portal view and why the budgets cut where they did), without
// drawing anything and without a GL context.
#pragma once

#include "vitrum/limits.h"
#include "vitrum/scene.h"
#include "vitrum/settings.h"

#include <cstdint>
#include <string>
#include <vector>

namespace vitrum {

struct PlannedView {
    int parent = -1;    // index in FramePlan::views; -1 for the root
    std::string kind;   // "root", "reflection" or "refraction"
    std::string portal; // the portal it is seen through ("<instance>#<k>"); empty for the root
    int depth = 0;      // portals along its path from the root
    int width = 0, height = 0; // its image, texels
    double worth = 0.0;        // final-image pixels its portal covers times its path weight
};

struct FramePlan {
    std::vector<PlannedView> views; // [0] the root; every view after its parent
    std::int64_t portalPixels = 0;  // over every portal view's image
    std::string description;        // readable, one view a line (`vitrum info --views`)
};

// Plans a frame of `scene` seen by `camera` with `settings`, as Renderer::renderFrame would
// (with the GL's largest image side taken as kMaxImageSide texels). Settings must be valid
// (validate()); invalid ones give an empty plan.
FramePlan planFrame(const Scene& scene, const Camera& camera, const RenderSettings& settings);

} // namespace vitrum
