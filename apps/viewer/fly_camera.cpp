#include "fly_camera.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>

namespace vitrum::viewer {
namespace {

// Short of ±90°, so that the view never looks along +Y, its up.
constexpr float kMaxPitch = 1.55f; // radians

} // namespace

FlyCamera::FlyCamera(const Camera& camera, float speed) : speed_(speed) { jumpTo(camera); }

void FlyCamera::jumpTo(const Camera& camera) {
    lens_ = camera;
    moved_ = false;
    position_ = camera.position();
    const glm::vec3 f = camera.forward();
    yaw_ = std::atan2(f.x, -f.z);
    pitch_ = std::clamp(std::asin(std::clamp(f.y, -1.0f, 1.0f)), -kMaxPitch, kMaxPitch);
}

glm::vec3 FlyCamera::forward() const {
    return {std::sin(yaw_) * std::cos(pitch_), std::sin(pitch_),
            -std::cos(yaw_) * std::cos(pitch_)};
}

void FlyCamera::update(const FlyInput& input, float seconds) {
    speed_ *= std::pow(1.25f, input.speedSteps);
    if (input.move == glm::vec3(0.0f) && input.turn == glm::vec2(0.0f))
        return;
    moved_ = true;
    yaw_ += input.turn.x;
    pitch_ = std::clamp(pitch_ + input.turn.y, -kMaxPitch, kMaxPitch);
    const glm::vec3 f = forward();
    const glm::vec3 right = glm::normalize(glm::vec3(-f.z, 0.0f, f.x));
    const glm::vec3 step =
        input.move.x * right + input.move.y * glm::vec3(0, 1, 0) + input.move.z * f;
    position_ += step * (speed_ * (input.fast ? 4.0f : 1.0f) * seconds);
}

Camera FlyCamera::camera() const {
    if (!moved_)
        return lens_;
    Camera camera = lens_;
    camera.world = glm::inverse(glm::lookAt(position_, position_ + forward(), glm::vec3(0, 1, 0)));
    return camera;
}

} // namespace vitrum::viewer
