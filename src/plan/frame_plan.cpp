#include "vitrum/frame_plan.h"

#include "plan/view_tree.h"

namespace vitrum {

FramePlan planFrame(const Scene& scene, const Camera& camera, const RenderSettings& settings) {
    FramePlan plan;
    if (!validate(settings))
        return plan;
    const ViewTree tree = planViews(scene, camera, settings);
    for (const View& view : tree.views)
        plan.views.push_back({view.parent, toString(view.kind),
                              view.portal >= 0 ? scene.portals[view.portal].name : std::string(),
                              view.depth, view.width, view.height,
                              static_cast<double>(view.worth)});
    plan.portalPixels = tree.budget.portalPixels;
    plan.description = describe(tree, scene);
    return plan;
}

} // namespace vitrum
