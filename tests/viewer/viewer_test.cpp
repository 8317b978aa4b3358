// The viewer's pieces that need no window: the fly camera and the recorded camera paths.
#include "fly_camera.h"
#include "path_recorder.h"

#include "vitrum/camera_path.h"

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace vitrum::viewer {
namespace {

Camera cameraAt(glm::vec3 eye, glm::vec3 target, const std::string& name = "lens") {
    Camera camera;
    camera.name = name;
    camera.yfov = 0.9f;
    camera.world = glm::inverse(glm::lookAt(eye, target, glm::vec3(0, 1, 0)));
    return camera;
}

void expectNear(glm::vec3 a, glm::vec3 b, float tolerance = 1e-5f) {
    EXPECT_NEAR(a.x, b.x, tolerance);
    EXPECT_NEAR(a.y, b.y, tolerance);
    EXPECT_NEAR(a.z, b.z, tolerance);
}

TEST(FlyCamera, StartsWhereTheSceneCameraIsWithItsLens) {
    const Camera lens = cameraAt({1, 2, 3}, {4, 1, -1});
    const FlyCamera fly(lens, 2.0f);
    expectNear(fly.position(), {1, 2, 3});
    expectNear(fly.forward(), lens.forward());
    // Until it moves, the scene camera itself: the window shows what `vitrum render` draws.
    const Camera still = fly.camera();
    EXPECT_EQ(still.world, lens.world);
    EXPECT_FLOAT_EQ(still.yfov, 0.9f);
    EXPECT_EQ(still.name, "lens");
    FlyCamera turned = fly;
    FlyInput turn;
    turn.turn = {1e-3f, 0.0f};
    turned.update(turn, 0.0f);
    turn.turn = {-1e-3f, 0.0f};
    turned.update(turn, 0.0f);
    const Camera made = turned.camera();
    expectNear(made.position(), {1, 2, 3});
    expectNear(made.forward(), lens.forward());
}

TEST(FlyCamera, KeysMoveAtItsSpeedAndShiftFourTimesFaster) {
    FlyCamera fly(cameraAt({0, 1, 0}, {0, 1, -1}), 2.0f); // looking down -Z
    FlyInput forward;
    forward.move = {0, 0, 1};
    fly.update(forward, 0.5f);
    expectNear(fly.position(), {0, 1, -1}); // 2 m/s for half a second
    FlyInput strafeFast;
    strafeFast.move = {1, 1, 0};
    strafeFast.fast = true;
    fly.update(strafeFast, 0.25f);
    expectNear(fly.position(), {2, 3, -1}); // right is +X, up is +Y, at 8 m/s
}

TEST(FlyCamera, TheMouseTurnsItAndTheWheelScalesItsSpeed) {
    FlyCamera fly(cameraAt({0, 0, 0}, {0, 0, -1}), 1.0f);
    FlyInput turn;
    turn.turn = {glm::radians(90.0f), 0.0f};
    fly.update(turn, 0.0f);
    expectNear(fly.forward(), {1, 0, 0}); // a quarter turn to the right
    turn.turn = {0.0f, glm::radians(120.0f)};
    fly.update(turn, 0.0f);
    EXPECT_LT(fly.forward().y, 1.0f); // never straight up: +Y stays a usable up
    EXPECT_GT(fly.forward().y, 0.99f);
    FlyInput wheel;
    wheel.speedSteps = 2.0f;
    fly.update(wheel, 0.0f);
    EXPECT_FLOAT_EQ(fly.speed(), 1.5625f);
}

TEST(PathRecorder, RecordsKeysThatPlayBackAsTheCamerasItSaw) {
    PathRecorder recorder;
    recorder.start("overview", 10.0);
    const Camera a = cameraAt({0, 1, 2}, {0, 1, 0}), b = cameraAt({1, 1, 2}, {1, 0, 0});
    recorder.add(a, 10.0);
    recorder.add(b, 10.01); // too soon after the last key: skipped
    recorder.add(b, 10.5);
    EXPECT_EQ(recorder.keys(), 2);
    Result<CameraPath> path = parseCameraPath(recorder.text(), "recorded");
    ASSERT_TRUE(path) << path.error().message;
    EXPECT_EQ(path->camera, "overview");
    ASSERT_EQ(path->keys.size(), 2u);
    EXPECT_NEAR(path->keys[1].time, 0.5, 1e-9);
    const Camera played = cameraOnPath(*path, a, 0.5);
    expectNear(played.position(), b.position(), 1e-4f);
    expectNear(played.forward(), b.forward(), 1e-4f);
    EXPECT_NEAR(played.yfov, b.yfov, 1e-4f);

    const std::filesystem::path file =
        std::filesystem::path(testing::TempDir()) / "vitrum-recorded-path.txt";
    EXPECT_NE(recorder.stop(file).find("2 keys"), std::string::npos);
    EXPECT_FALSE(recorder.recording());
    Result<CameraPath> loaded = loadCameraPath(file);
    ASSERT_TRUE(loaded) << loaded.error().message;
    EXPECT_EQ(loaded->keys.size(), 2u);
    std::filesystem::remove(file);
}

TEST(PathRecorder, AKeyAloneIsNoPathAndWritesNothing) {
    PathRecorder recorder;
    recorder.start("", 0.0);
    recorder.add(cameraAt({0, 0, 0}, {0, 0, -1}), 0.0);
    const std::filesystem::path file =
        std::filesystem::path(testing::TempDir()) / "vitrum-short-path.txt";
    EXPECT_EQ(recorder.stop(file), "recording too short: no path written");
    EXPECT_FALSE(std::filesystem::exists(file));
}

} // namespace
} // namespace vitrum::viewer
