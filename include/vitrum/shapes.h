// Procedural meshes in object space (metres), for the default scene and for tests. Faces wind
// counter-clockwise seen from outside; UVs are in metres divided by `uvScale`.
#pragma once

#include "vitrum/scene.h"

namespace vitrum {

// An axis-aligned box of `size` centred on the origin, 24 vertices and 12 triangles; `inward`
// turns the faces (and normals) towards the inside, as for the walls of a room.
Primitive makeBox(const glm::vec3& size, int material, bool inward = false, float uvScale = 1.0f);

// A rectangle in the XY plane centred on the origin, facing +Z.
Primitive makeQuad(float width, float height, int material, float uvScale = 1.0f);

// A closed cylinder around +Y centred on the origin with `sides` flat sides and two caps
// (`sides` + 2 flat faces).
Primitive makeCylinder(float radius, float height, int sides, int material);

// A UV sphere with smooth normals.
Primitive makeSphere(float radius, int slices, int stacks, int material);

// A flat mirror (metallic 1, roughness 0) tinted `tint`.
Material makeMirrorMaterial(const std::string& name, glm::vec3 tint);

// Clear glass (transmission 1) tinted `tint`: a closed volume of index `ior` when
// `thickness` > 0, a thin pane otherwise.
Material makeGlassMaterial(const std::string& name, glm::vec3 tint, float ior, float thickness);

} // namespace vitrum
