// The paper's image cache (Section 5), the decisions without the GL: portal images kept with
// the pose they were drawn from, found again for a view whose fresh image would differ from a
// kept one by at most a bound in pixels, evicted least recently used under a memory budget.
// The renderer keeps its render targets in it; the tests keep numbers.
#pragma once

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <list>
#include <string>
#include <vector>

namespace vitrum {

// A portal view as the cache sees it: where it sits in the view tree (the portals along its
// path from the root), the camera it is drawn with and how large it is.
struct CacheView {
    std::string key;          // the path: one entry per (portal, kind) from the root
    int portal = -1;          // the portal it is seen through
    bool reflection = false;  // a reflection view (else refraction)
    glm::vec3 eye{0.0f};      // its eye, world space (m)
    glm::mat4 viewProjection; // world to its clip space
    glm::vec4 portalPlane;    // dot(plane, (x, 1)) = 0 on the portal, world space
    float focalPixels = 0.0f; // final-image pixels per unit of tangent in its image
    int width = 0, height = 0;
    // It sees from inside a glass volume (View::volume): its image shows the background beside
    // the portal's outline (the renderer's ChildImage::insideVolume).
    bool insideVolume = false;
};

// How far off a kept image may be when it stands for a fresh one: a point at any depth behind
// the portal is seen from an eye moved by d at the portal's distance D turned by d / D at most,
// so on the final image it is at most focalPixels * d / D pixels from where the fresh image
// shows it. Turning alone moves nothing: the parent projects into the kept image with the
// camera it was drawn with. The kept image must also cover all of the view's frustum on the
// portal's plane, and have at least 3/4 of the wanted texels a side.
inline float reuseErrorPixels(const CacheView& now, const glm::vec3& keptEye,
                              const glm::vec4& plane) {
    const float distance = std::min(std::abs(glm::dot(glm::vec3(plane), now.eye) + plane.w),
                                    std::abs(glm::dot(glm::vec3(plane), keptEye) + plane.w));
    if (distance <= 0.0f)
        return std::numeric_limits<float>::infinity();
    return now.focalPixels * glm::distance(now.eye, keptEye) / distance;
}

// True when the kept camera's image holds every point of the portal's plane that `now`'s
// frustum shows (its corner rays met with the plane, projected by the kept camera).
inline bool covers(const glm::mat4& keptViewProjection, const CacheView& now) {
    const glm::mat4 toWorld = glm::inverse(now.viewProjection);
    const glm::vec3 n(now.portalPlane);
    for (int corner = 0; corner < 4; ++corner) {
        const float x = (corner & 1) ? 1.0f : -1.0f, y = (corner & 2) ? 1.0f : -1.0f;
        const glm::vec4 nearPoint = toWorld * glm::vec4(x, y, -1.0f, 1.0f);
        const glm::vec4 farPoint = toWorld * glm::vec4(x, y, 1.0f, 1.0f);
        const glm::vec3 a = glm::vec3(nearPoint) / nearPoint.w;
        const glm::vec3 b = glm::vec3(farPoint) / farPoint.w;
        const float da = glm::dot(n, a) + now.portalPlane.w,
                    db = glm::dot(n, b) + now.portalPlane.w;
        if ((da > 0.0f) == (db > 0.0f) || da == db)
            return false; // the corner ray does not reach the plane within the frustum
        const glm::vec3 onPlane = a + (da / (da - db)) * (b - a);
        const glm::vec4 clip = keptViewProjection * glm::vec4(onPlane, 1.0f);
        constexpr float kSlack = 1e-3f;
        if (clip.w <= 0.0f || std::abs(clip.x / clip.w) > 1.0f + kSlack ||
            std::abs(clip.y / clip.w) > 1.0f + kSlack)
            return false;
    }
    return true;
}

struct CacheStatistics {
    std::uint64_t hits = 0, misses = 0, evictions = 0, fallbacks = 0;
    std::size_t bytes = 0; // kept now
};

template <class Image> class ImageCache {
public:
    struct Entry {
        CacheView view;       // as it was drawn
        std::uint64_t id = 0; // unique, from 1
        std::size_t bytes = 0;
        std::uint64_t made = 0, lastUsed = 0; // frame numbers
        Image image;
    };

    // A kept image that can stand for `now`'s fresh one (within maxErrorPixels, covering,
    // large enough), the least off first; null when none (a miss). Marks it used in `frame`.
    Entry* find(const CacheView& now, float maxErrorPixels, std::uint64_t frame) {
        Entry* best = nullptr;
        float bestError = maxErrorPixels;
        for (Entry& e : entries_) {
            if (e.view.key != now.key || 4 * e.view.width < 3 * now.width ||
                4 * e.view.height < 3 * now.height)
                continue;
            const float error = reuseErrorPixels(now, e.view.eye, now.portalPlane);
            if (error <= bestError && covers(e.view.viewProjection, now)) {
                best = &e;
                bestError = error;
            }
        }
        if (best) {
            best->lastUsed = frame;
            ++statistics_.hits;
        } else {
            ++statistics_.misses;
        }
        return best;
    }

    // The image that stands for a view at `key` through this portal, whatever its pose (the
    // fallback for a path cut by a limit or a portal out of range): the newest kept at that
    // place in the tree, else the newest of this portal and kind anywhere; null when there is
    // none.
    Entry* latest(const std::string& key, int portal, bool reflection, std::uint64_t frame) {
        Entry *sameKey = nullptr, *newest = nullptr;
        for (Entry& e : entries_) {
            if (e.view.portal != portal || e.view.reflection != reflection)
                continue;
            if (!newest || e.id > newest->id)
                newest = &e;
            if (e.view.key == key && (!sameKey || e.id > sameKey->id))
                sameKey = &e;
        }
        Entry* chosen = sameKey ? sameKey : newest;
        if (chosen) {
            chosen->lastUsed = frame;
            ++statistics_.fallbacks;
        }
        return chosen;
    }

    // Keeps a fresh image, then evicts the least recently used ones (never one used in
    // `frame`) until the cache holds at most budgetBytes; returns the evicted images, oldest
    // first, for their storage to be used again.
    std::vector<Image> insert(CacheView view, std::size_t bytes, std::uint64_t frame, Image image,
                              std::size_t budgetBytes) {
        std::vector<Image> evicted;
        entries_.push_back({std::move(view), ++lastId_, bytes, frame, frame, std::move(image)});
        statistics_.bytes += bytes;
        while (statistics_.bytes > budgetBytes) {
            auto oldest = entries_.end();
            for (auto it = entries_.begin(); it != entries_.end(); ++it)
                if (it->lastUsed < frame &&
                    (oldest == entries_.end() || it->lastUsed < oldest->lastUsed ||
                     (it->lastUsed == oldest->lastUsed && it->made < oldest->made)))
                    oldest = it;
            if (oldest == entries_.end())
                break; // everything left is in use this frame
            statistics_.bytes -= oldest->bytes;
            evicted.push_back(std::move(oldest->image));
            entries_.erase(oldest);
            ++statistics_.evictions;
        }
        return evicted;
    }

    // The entry made by the last insert has this id; 0 before any.
    std::uint64_t lastId() const { return lastId_; }
    // The entry with `id` if it is still kept, else null.
    Entry* byId(std::uint64_t id) {
        for (Entry& e : entries_)
            if (e.id == id)
                return &e;
        return nullptr;
    }

    void clear() {
        entries_.clear();
        statistics_.bytes = 0;
    }
    const CacheStatistics& statistics() const { return statistics_; }
    std::size_t size() const { return entries_.size(); }

private:
    std::list<Entry> entries_; // stable addresses: the renderer holds entries during a frame
    CacheStatistics statistics_;
    std::uint64_t lastId_ = 0;
};

} // namespace vitrum
