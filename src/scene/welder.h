// Welding world positions into shared ids: the portal extraction's and the volume checks'.
#pragma once

#include <glm/glm.hpp>
#include <glm/gtc/type_precision.hpp>

#include <cmath>
#include <cstdint>
#include <map>
#include <vector>

namespace vitrum {

// Welds world positions that agree to within `cell` metres, so faces that share corners in
// space are connected even where the mesh duplicates vertices for normals or UVs.
class Welder {
public:
    explicit Welder(float cell) : cell_(cell) {}

    std::uint32_t id(const glm::vec3& p) {
        const glm::i64vec3 q(std::llround(p.x / cell_), std::llround(p.y / cell_),
                             std::llround(p.z / cell_));
        auto [it, inserted] = ids_.try_emplace(q, static_cast<std::uint32_t>(positions_.size()));
        if (inserted)
            positions_.push_back(p);
        return it->second;
    }
    const glm::vec3& position(std::uint32_t id) const { return positions_[id]; }
    std::uint32_t size() const { return static_cast<std::uint32_t>(positions_.size()); }

private:
    struct KeyLess {
        bool operator()(const glm::i64vec3& a, const glm::i64vec3& b) const {
            if (a.x != b.x)
                return a.x < b.x;
            if (a.y != b.y)
                return a.y < b.y;
            return a.z < b.z;
        }
    };
    float cell_;
    std::map<glm::i64vec3, std::uint32_t, KeyLess> ids_;
    std::vector<glm::vec3> positions_;
};

} // namespace vitrum
