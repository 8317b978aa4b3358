#include "scenes.h"

#include "math/check.h"
#include "vitrum/scene_io.h"
#include "vitrum/shapes.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>

namespace vitrum {

Scene makePaneRoom(int panes, int extraTriangles) {
    Scene scene = makeDefaultScene();
    // Without the cube and the mirror, so that the panes are the only portals.
    std::erase_if(scene.instances, [](const Instance& i) {
        return i.name == "glass_cube" || i.name == "wall_mirror";
    });
    const Camera camera = *scene.findCamera("overview");
    const int columns = panes <= 12 ? 6 : 8;
    const int rows = std::max(1, (panes + columns - 1) / columns);
    const float cellWidth = 3.6f / static_cast<float>(columns);
    const float cellHeight = std::min(0.8f, 1.6f / static_cast<float>(rows));
    scene.materials.push_back(makeGlassMaterial("pane", {0.95f, 1.0f, 0.97f}, 1.5f, 0.0f));
    scene.meshes.push_back({"pane",
                            {makeQuad(0.85f * cellWidth, 0.85f * cellHeight,
                                      static_cast<int>(scene.materials.size()) - 1)}});
    const int paneMesh = static_cast<int>(scene.meshes.size()) - 1;
    for (int i = 0; i < panes; ++i) {
        // In the camera's frame: columns left to right, rows top down, centred on its axis.
        const float x = (static_cast<float>(i % columns) - 0.5f * (columns - 1)) * cellWidth;
        const float y = (0.5f * (rows - 1) - static_cast<float>(i / columns)) * cellHeight;
        scene.instances.push_back({"pane" + std::to_string(i),
                                   -1,
                                   paneMesh,
                                   glm::translate(camera.world, {x, y, -2.2f}),
                                   0,
                                   {}});
    }
    if (extraTriangles > 0) {
        // makeSphere gives 2 × slices × (stacks - 1) triangles; slices = 2 × stacks.
        const int stacks = std::max(3, static_cast<int>(std::sqrt(extraTriangles / 4.0)));
        Material grey;
        grey.name = "sphere";
        grey.kind = MaterialKind::Lit;
        grey.baseColorFactor = glm::vec4(0.7f, 0.7f, 0.75f, 1.0f);
        scene.materials.push_back(grey);
        scene.meshes.push_back(
            {"sphere",
             {makeSphere(0.6f, 2 * stacks, stacks, static_cast<int>(scene.materials.size()) - 1)}});
        scene.instances.push_back({"sphere",
                                   -1,
                                   static_cast<int>(scene.meshes.size()) - 1,
                                   glm::translate(camera.world, {0.0f, 0.0f, -3.6f}),
                                   0,
                                   {}});
    }
    VITRUM_CHECK_OK(finalizeScene(scene)); // made in code: within the contract
    return scene;
}

Scene makeFacingMirrorsRoom() {
    Scene scene;
    scene.source = "facing mirrors";
    scene.materials.push_back(makeMirrorMaterial("mirror", glm::vec3(0.95f)));
    Material wall;
    wall.name = "wall";
    wall.kind = MaterialKind::Lit;
    wall.baseColorFactor = glm::vec4(0.6f, 0.5f, 0.4f, 1.0f);
    scene.materials.push_back(wall);
    scene.meshes.push_back({"mirror", {makeQuad(3.0f, 2.0f, 0)}});
    scene.meshes.push_back({"room", {makeBox({3.2f, 2.4f, 4.0f}, 1, true)}});
    scene.meshes.push_back({"ball", {makeSphere(0.3f, 32, 16, 1)}});
    const glm::vec3 up(0.0f, 1.0f, 0.0f);
    const glm::mat4 identity(1.0f);
    scene.instances.push_back({"a", -1, 0, glm::translate(identity, {0.0f, 0.0f, -1.9f}), 0, {}});
    scene.instances.push_back(
        {"b",
         -1,
         0,
         glm::rotate(glm::translate(identity, {0.0f, 0.0f, 1.9f}), glm::radians(180.0f), up),
         0,
         {}});
    scene.instances.push_back({"room", -1, 1, identity, 0, {}});
    scene.instances.push_back(
        {"ball", -1, 2, glm::translate(identity, {0.4f, -0.3f, 0.0f}), 0, {}});
    Light light;
    light.type = LightType::Point;
    light.position = glm::vec3(0.0f, 1.0f, 0.0f);
    light.intensity = 2.0f;
    scene.lights.push_back(light);
    VITRUM_CHECK_OK(finalizeScene(scene)); // made in code: within the contract
    return scene;
}

Camera facingMirrorsCamera() {
    Camera camera;
    camera.name = "facing";
    camera.world = glm::inverse(
        glm::lookAt(glm::vec3(0.3f, 0.2f, 0.8f), glm::vec3(0.0f, 0.0f, -1.9f), glm::vec3(0, 1, 0)));
    camera.yfov = glm::radians(60.0f);
    camera.znear = 0.05f;
    camera.zfar = 50.0f;
    return camera;
}

} // namespace vitrum
