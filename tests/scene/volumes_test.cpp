// SCENES.md's glass volumes: closed, wound outwards, never touching or nested (finalizeScene).
#include "support/test_scenes.h"
#include "vitrum/scene_io.h"
#include "vitrum/shapes.h"

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

namespace vitrum {
namespace {

using test::glassVolume;

// One glass volume material; each box a unit cube scaled by `size` at `at`.
struct Boxes {
    Scene scene;
    Boxes() {
        scene.source = "boxes";
        scene.materials.push_back(glassVolume());
    }
    Boxes& add(const std::string& name, glm::vec3 at, glm::vec3 size = glm::vec3(1.0f),
               Primitive primitive = makeBox(glm::vec3(1.0f), 0)) {
        scene.meshes.push_back({name, {std::move(primitive)}});
        scene.instances.push_back({name,
                                   -1,
                                   static_cast<int>(scene.meshes.size()) - 1,
                                   glm::scale(glm::translate(glm::mat4(1.0f), at), size),
                                   0,
                                   {}});
        return *this;
    }
    std::string refusal() {
        Status status = finalizeScene(scene);
        return status ? "" : status.error().message;
    }
};

TEST(Volumes, ClosedOutwardBoxesApartAreAccepted) {
    EXPECT_EQ(Boxes().add("a", {0, 0, 0}).add("b", {1.5f, 0, 0}).refusal(), "");
    // A mirrored instance turns its winding; the renderer turns it back.
    EXPECT_EQ(Boxes().add("mirrored", {0, 0, 0}, {-1, 1, 1}).refusal(), "");
    EXPECT_EQ(
        Boxes().add("cylinder", {0, 0, 0}, glm::vec3(1), makeCylinder(0.5f, 1.0f, 24, 0)).refusal(),
        "");
}

TEST(Volumes, AnOpenVolumeIsRefusedAtAnEdgeWithOneFace) {
    Primitive open = makeBox(glm::vec3(1.0f), 0);
    open.indices.resize(open.indices.size() - 6); // the last face's two triangles
    const std::string refusal = Boxes().add("open", {0, 0, 0}, glm::vec3(1), open).refusal();
    EXPECT_EQ(refusal.rfind("boxes: \"open\": its glass volume is not closed: the edge from (", 0),
              0u)
        << refusal;
    EXPECT_TRUE(refusal.ends_with(" borders one face only (SCENES.md: a volume is a closed mesh)"))
        << refusal;
}

TEST(Volumes, AnInsideOutVolumeIsRefused) {
    Primitive inward = makeBox(glm::vec3(1.0f), 0, true);
    EXPECT_EQ(Boxes().add("inward", {0, 0, 0}, glm::vec3(1), inward).refusal(),
              "boxes: \"inward\": its glass volume is inside out: its faces wind inwards, so its "
              "outside would be within it (SCENES.md: the outside is the side its normals point "
              "to)");
}

TEST(Volumes, OneFaceTurnedIsRefusedAsWindingBothWays) {
    Primitive turned = makeBox(glm::vec3(1.0f), 0);
    std::swap(turned.indices[1], turned.indices[2]);
    std::swap(turned.indices[4], turned.indices[5]);
    const std::string refusal = Boxes().add("turned", {0, 0, 0}, glm::vec3(1), turned).refusal();
    EXPECT_NE(refusal.find("its glass volume's faces wind both ways"), std::string::npos)
        << refusal;
}

TEST(Volumes, VolumesThatTouchCrossOrNestAreRefused) {
    // Face to face: the second box's corners lie on the first's face x = 0.5.
    EXPECT_EQ(Boxes().add("a", {0, 0, 0}).add("b", {1, 0, 0}).refusal(),
              "boxes: \"a\": its glass volume meets that of \"b\": touches it at (0.5, -0.5, "
              "0.5) (SCENES.md: volumes do not nest or touch)");
    EXPECT_EQ(Boxes().add("outer", {0, 0, 0}, glm::vec3(3)).add("inner", {0, 0, 0}).refusal(),
              "boxes: \"inner\": its glass volume meets that of \"outer\": lies inside it (its "
              "corner (0.5, -0.5, 0.5)) (SCENES.md: volumes do not nest or touch)");
    // Two long bars crossing as a plus sign: no corner of either inside the other.
    const std::string plus = Boxes()
                                 .add("along-x", {0, 0, 0}, {4, 1, 1})
                                 .add("along-z", {0, 0, 0}, {1, 0.5f, 4})
                                 .refusal();
    EXPECT_NE(plus.find("its glass volume meets that of"), std::string::npos) << plus;
    EXPECT_NE(plus.find(": crosses it at ("), std::string::npos) << plus;
    // Just apart: a millimetre between them.
    EXPECT_EQ(Boxes().add("a", {0, 0, 0}).add("b", {1.001f, 0, 0}).refusal(), "");
}

} // namespace
} // namespace vitrum
