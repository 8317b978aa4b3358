#include "plan/atlas.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace vitrum {
namespace {

int wholeTiles(long long texels) {
    return static_cast<int>((texels + kAtlasTile - 1) / kAtlasTile * kAtlasTile);
}

} // namespace

AtlasLayout packAtlas(const std::vector<glm::ivec2>& sizes, int maxSide) {
    if (sizes.empty())
        return {};
    long long area = 0;
    int widest = 0;
    for (const glm::ivec2& s : sizes) {
        area += static_cast<long long>(s.x) * s.y;
        widest = std::max(widest, s.x);
    }
    // Shelves as wide as the square root of the area: the last shelf's gap is then at most
    // one row of images.
    const int width =
        wholeTiles(std::max<long long>(widest, std::llround(std::sqrt(static_cast<double>(area)))));
    if (width > maxSide)
        return {};
    std::vector<size_t> order(sizes.size());
    std::iota(order.begin(), order.end(), size_t{0});
    std::stable_sort(order.begin(), order.end(),
                     [&](size_t a, size_t b) { return sizes[a].y > sizes[b].y; });
    AtlasLayout layout;
    layout.origins.resize(sizes.size());
    int x = 0, y = 0, shelf = 0; // the shelf's filled width, its bottom and its height
    for (const size_t i : order) {
        if (x + sizes[i].x > width) {
            y += shelf;
            x = 0;
            shelf = 0;
        }
        layout.origins[i] = {x, y};
        x += sizes[i].x;
        shelf = std::max(shelf, sizes[i].y);
    }
    const int height = wholeTiles(static_cast<long long>(y) + shelf);
    if (height > maxSide)
        return {};
    layout.width = width;
    layout.height = height;
    return layout;
}

} // namespace vitrum
