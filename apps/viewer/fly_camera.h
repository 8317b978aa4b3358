// The viewer's fly camera: a position and a heading (yaw about +Y, pitch above the horizon)
// moved by the keys and turned by the mouse, with a scene camera's lens. Pure math, no window.
#pragma once

#include "vitrum/scene.h"

#include <glm/glm.hpp>

namespace vitrum::viewer {

// What the input asks for over one frame.
struct FlyInput {
    glm::vec3 move{0.0f}; // x right, y up (world), z forward; each -1, 0 or 1
    glm::vec2 turn{0.0f}; // radians: x to the right, y up
    bool fast = false;    // Shift: four times the speed
    float speedSteps = 0; // mouse wheel notches: each multiplies the speed by 1.25
};

class FlyCamera {
public:
    // Takes `camera`'s pose and lens; `speed` in metres a second.
    FlyCamera(const Camera& camera, float speed);

    // Moves and turns by `input` over `seconds`; pitch stays short of straight up or down.
    void update(const FlyInput& input, float seconds);
    // Jumps to `camera`'s pose and lens, keeping the speed.
    void jumpTo(const Camera& camera);

    // The lens with the current pose (+Y up); until it moves, the camera jumped to as it was.
    Camera camera() const;
    glm::vec3 position() const { return position_; }
    glm::vec3 forward() const;
    float speed() const { return speed_; }

private:
    Camera lens_; // its pose too, exactly, until the camera first moves or turns
    glm::vec3 position_{0.0f};
    float yaw_ = 0.0f;   // radians, 0 looking down -Z, positive turning towards +X
    float pitch_ = 0.0f; // radians, positive looking up
    float speed_ = 1.0f;
    bool moved_ = false; // since the last jump
};

} // namespace vitrum::viewer
