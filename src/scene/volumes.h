// SCENES.md's glass volumes as the contract has them: each a closed mesh whose faces wind
// outwards (its outside is the side its normals point to), and no two touching or nested.
#pragma once

#include "vitrum/error.h"
#include "vitrum/scene.h"

namespace vitrum {

// Refuses, naming the instance, a volume that is open (an edge with a face on one side only,
// or more than two faces on it), wound inconsistently or inside out, or that encloses nothing;
// and two volumes that touch (a corner of one within SCENES.md's offset tolerance of the
// other's surface), cross (an edge of one through a face of the other) or nest (one's corner
// inside the other). Not detected: two volumes whose edges touch with no corner on a face.
Status checkVolumes(const Scene& scene);

} // namespace vitrum
