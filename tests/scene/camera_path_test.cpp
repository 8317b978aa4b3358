#include "vitrum/camera_path.h"

#include "support/test_files.h"
#include "vitrum/scene_io.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace vitrum {
namespace {

constexpr const char* kTwoKeys = R"(# a test path
camera cube
0   0 1 4   0 1 0
2   4 1 4   4 1 0  40   # the field of view in degrees
)";

TEST(CameraPath, ParsesKeysAndTheLensCamera) {
    Result<CameraPath> path = parseCameraPath(kTwoKeys, "test.path");
    ASSERT_TRUE(path) << path.error().message;
    EXPECT_EQ(path->camera, "cube");
    ASSERT_EQ(path->keys.size(), 2u);
    EXPECT_DOUBLE_EQ(path->duration(), 2.0);
    EXPECT_EQ(path->keys[1].eye, glm::vec3(4, 1, 4));
    EXPECT_FALSE(path->keys[0].yfov);
    EXPECT_NEAR(*path->keys[1].yfov, glm::radians(40.0f), 1e-6f);
}

TEST(CameraPath, MovesLinearlyBetweenKeysAndStopsAtTheEnds) {
    const CameraPath path = parseCameraPath(kTwoKeys, "test.path").value();
    Camera lens;
    lens.yfov = glm::radians(60.0f);
    const Camera half = cameraOnPath(path, lens, 1.0);
    EXPECT_NEAR(glm::distance(half.position(), glm::vec3(2, 1, 4)), 0.0f, 1e-5f);
    EXPECT_NEAR(glm::distance(half.forward(), glm::vec3(0, 0, -1)), 0.0f, 1e-5f);
    EXPECT_NEAR(half.yfov, glm::radians(50.0f), 1e-5f); // halfway from the lens's 60 to 40
    EXPECT_NEAR(glm::distance(cameraOnPath(path, lens, -5.0).position(), glm::vec3(0, 1, 4)), 0.0f,
                1e-5f);
    EXPECT_NEAR(glm::distance(cameraOnPath(path, lens, 9.0).position(), glm::vec3(4, 1, 4)), 0.0f,
                1e-5f);
}

TEST(CameraPath, RefusesMalformedTextNamingTheLine) {
    const std::pair<const char*, const char*> cases[] = {
        {"0 0 1 4 0 1 0\n1 0 1 4 0 1\n",
         "p:2: expected TIME EX EY EZ TX TY TZ [FOV], got 6 numbers"},
        {"0 0 1 4 0 1 0\n1 0 1 x 0 1 0\n", "p:2: 'x' is not a finite number"},
        {"0 0 1 4 0 1 0\n1 0 1 inf 0 1 0\n", "p:2: 'inf' is not a finite number"},
        {"1 0 1 4 0 1 0\n1 0 1 3 0 1 0\n", "p:2: time 1.000000 must come after the previous key's"},
        {"0 0 1 4 0 1 0\n1 0 1 4 0 5 4\n",
         "p:2: the target must differ from the eye and not lie straight above or below it (+Y "
         "stays up)"},
        {"0 0 1 4 0 1 0 180\n1 0 1 3 0 1 0\n",
         "p:1: field of view 180.000000: must be between 0 and 180 degrees"},
        {"0 0 1 4 0 1 0\ncamera late\n", "p:2: 'camera' must come once, before the keys"},
        {"camera\n", "p:1: 'camera' needs the name of a camera node"},
        {"# only a comment\n0 0 1 4 0 1 0\n", "p: a camera path needs at least two keys, found 1"},
    };
    for (const auto& [text, message] : cases) {
        Result<CameraPath> path = parseCameraPath(text, "p");
        ASSERT_FALSE(path) << text;
        EXPECT_EQ(path.error().message, message);
    }
}

TEST(CameraPath, RefusesAnUnknownLensCameraNamingIt) {
    const Scene scene = makeDefaultScene();
    CameraPath path = parseCameraPath(kTwoKeys, "test.path").value();
    path.camera = "nowhere";
    Result<Camera> lens = pathLens(path, scene, Camera{});
    ASSERT_FALSE(lens);
    EXPECT_EQ(lens.error().message, "test.path: camera 'nowhere': no such camera in <default> "
                                    "(cameras: overview, cube, mirror, corner)");
    path.camera = "cube";
    EXPECT_NEAR(pathLens(path, scene, Camera{})->yfov, glm::radians(50.0f), 1e-6f);
}

TEST(CameraPath, FilesMustBeRegularAndSmall) {
    const std::filesystem::path folder = test::makeTempDir("camera_path");
    Result<CameraPath> missing = loadCameraPath(folder / "none.path");
    ASSERT_FALSE(missing);
    EXPECT_NE(missing.error().message.find("none.path: cannot open (No such file or directory)"),
              std::string::npos);
    Result<CameraPath> directory = loadCameraPath(folder);
    ASSERT_FALSE(directory);
    EXPECT_EQ(directory.error().message, folder.string() + ": not a regular file");
    const std::filesystem::path large = folder / "large.path";
    test::writeFile(large, std::string((1 << 20) + 1, '#'));
    EXPECT_EQ(loadCameraPath(large).error().message,
              large.string() + ": 1048577 bytes, more than the 1048576 it may have");
    const std::filesystem::path good = folder / "good.path";
    test::writeFile(good, kTwoKeys);
    EXPECT_TRUE(loadCameraPath(good));
}

TEST(CameraPath, TheBuiltInWalkthroughStaysInsideTheDefaultRoom) {
    const Scene scene = makeDefaultScene();
    const CameraPath path = defaultWalkthrough();
    ASSERT_TRUE(pathLens(path, scene, Camera{}));
    EXPECT_DOUBLE_EQ(path.duration(), 10.0);
    for (double t = 0.0; t <= path.duration(); t += 0.25) {
        const glm::vec3 eye = cameraOnPath(path, Camera{}, t).position();
        EXPECT_LT(std::abs(eye.x), 3.9f);
        EXPECT_LT(std::abs(eye.z), 3.9f);
        EXPECT_GT(eye.y, 1.4f); // above the glass cube's top (1.4 m)
        EXPECT_LT(eye.y, 2.9f);
    }
}

} // namespace
} // namespace vitrum
