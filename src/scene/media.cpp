#include "scene/media.h"

namespace vitrum {

Medium enclosingMedium(const Scene& scene, const glm::vec3& point) {
    for (size_t i = 0; i < scene.instances.size(); ++i) {
        bool any = false, inside = true;
        float ior = 1.0f;
        for (const Portal& p : scene.portals)
            if (p.volume && p.instance == static_cast<int>(i)) {
                any = true;
                ior = p.ior;
                inside &= p.plane.signedDistance(point) < 0.0f;
            }
        if (any && inside)
            return {static_cast<int>(i), ior};
    }
    return {};
}

} // namespace vitrum
