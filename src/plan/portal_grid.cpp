#include "plan/portal_grid.h"

namespace vitrum {

PortalGrids portalGrids(const ViewTree& tree, int n, std::size_t alignment) {
    PortalGrids grids;
    grids.offsets.assign(tree.views.size(), {});
    for (std::size_t viewIndex = 0; viewIndex < tree.views.size(); ++viewIndex) {
        const View& self = tree.views[viewIndex];
        for (const PortalDraw& draw : self.portals) {
            grids.bytes.resize((grids.bytes.size() + alignment - 1) / alignment * alignment);
            grids.offsets[viewIndex].push_back(grids.bytes.size());
            std::vector<glm::vec4> frames;
            std::vector<glm::vec2> coords;
            for (int child : {draw.reflection, draw.refraction}) {
                const View* v = child >= 0 ? &tree.views[child] : nullptr;
                const glm::vec3 origin = v ? v->gridOrigin : glm::vec3(0.0f);
                const glm::vec3 u = v ? v->gridU : glm::vec3(1.0f, 0.0f, 0.0f);
                const glm::vec3 w = v ? v->gridV : glm::vec3(0.0f, 1.0f, 0.0f);
                frames.insert(frames.end(),
                              {glm::vec4(origin, 1.0f), glm::vec4(u, 0.0f), glm::vec4(w, 0.0f)});
                const glm::mat4 toClip = v ? v->projection * v->view : glm::mat4(1.0f);
                const bool warped = v && v->warp.count > 0 && self.warp.count > 0;
                for (int j = 0; j <= n; ++j)
                    for (int i = 0; i <= n; ++i) {
                        glm::vec3 x = origin + (static_cast<float>(i) / n) * u +
                                      (static_cast<float>(j) / n) * w;
                        if (warped)
                            x = refractedPath(self.warp, self.eye, x).warped;
                        const glm::vec4 clip = toClip * glm::vec4(x, 1.0f);
                        coords.push_back(0.5f * glm::vec2(clip) / clip.w + 0.5f);
                    }
            }
            const auto* f = reinterpret_cast<const std::uint8_t*>(frames.data());
            const auto* c = reinterpret_cast<const std::uint8_t*>(coords.data());
            grids.bytes.insert(grids.bytes.end(), f, f + frames.size() * sizeof(glm::vec4));
            grids.bytes.insert(grids.bytes.end(), c, c + coords.size() * sizeof(glm::vec2));
        }
    }
    grids.bytesPerDraw = 6 * sizeof(glm::vec4) + 2 * (n + 1) * (n + 1) * sizeof(glm::vec2);
    return grids;
}

} // namespace vitrum
