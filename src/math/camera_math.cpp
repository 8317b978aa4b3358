#include "math/camera_math.h"

#include <cmath>

namespace vitrum {

glm::mat4 rigidPart(const glm::mat4& m) {
    glm::vec3 z = glm::normalize(glm::vec3(m[2]));
    glm::vec3 y = glm::vec3(m[1]);
    y = glm::normalize(y - glm::dot(y, z) * z);
    glm::vec3 x = glm::cross(y, z);
    glm::mat4 r(1.0f);
    r[0] = glm::vec4(x, 0.0f);
    r[1] = glm::vec4(y, 0.0f);
    r[2] = glm::vec4(z, 0.0f);
    r[3] = glm::vec4(glm::vec3(m[3]), 1.0f);
    return r;
}

glm::mat4 perspectiveProjection(float yfov, float aspect, float znear, std::optional<float> zfar) {
    const float f = 1.0f / std::tan(0.5f * yfov);
    glm::mat4 p(0.0f);
    p[0][0] = f / aspect;
    p[1][1] = f;
    p[2][3] = -1.0f;
    if (zfar) {
        p[2][2] = (*zfar + znear) / (znear - *zfar);
        p[3][2] = 2.0f * *zfar * znear / (znear - *zfar);
    } else {
        p[2][2] = -1.0f;
        p[3][2] = -2.0f * znear;
    }
    return p;
}

bool isFinite(const glm::mat4& m) {
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            if (!std::isfinite(m[c][r]))
                return false;
    return true;
}

} // namespace vitrum
