// Which medium a point lies in (SCENES.md "Glass": an observer whose eye lies inside a volume
// sees from that medium). Shared by the planner and the tracer so that both decide alike.
#pragma once

#include "vitrum/scene.h"

#include <glm/glm.hpp>

namespace vitrum {

struct Medium {
    int volume = -1;  // the glass volume's instance index, or -1 for air
    float ior = 1.0f; // its index of refraction, 1 for air
};

// The glass volume whose faces all have `point` behind them (volumes are taken as convex for
// this test), or air. Needs the scene's portals (finalizeScene).
Medium enclosingMedium(const Scene& scene, const glm::vec3& point);

} // namespace vitrum
