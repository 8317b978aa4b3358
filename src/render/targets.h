// Where views are drawn: the frame's target and the portal views' targets, pooled across views
// and frames (after Filament's render-target pool).
#pragma once

#include "gl/handles.h"
#include "vitrum/error.h"

#include <cstdint>
#include <map>
#include <memory>
#include <tuple>
#include <vector>

namespace vitrum {

// Where a frame is drawn: linear half-float colour, so that sRGB encoding happens once, on
// read-back (half a float's bandwidth: 14.2 against 17.5 ms for the peer room's frame on
// llvmpipe; its 11 significant bits move about 1.5% of 8-bit codes by one against 32-bit
// floats); with MSAA, a multisampled target resolved into a single-sampled one, whose colour
// is a texture (`image`: what hosts are handed and Renderer::drawFrameInto samples). With
// points, a second attachment takes each pixel's world point and flags (fragPoint, 32-bit:
// metres).
inline constexpr GLenum kFrameColourFormat = GL_RGBA16F;
struct FrameTarget {
    int width = 0, height = 0, samples = 0;
    bool withPoints = false;
    gl::Framebuffer framebuffer{gl::NoCreate};
    gl::Renderbuffer multisampledColour{gl::NoCreate}; // with MSAA
    gl::Texture image{gl::NoCreate}; // the single-sampled colour: drawn into, or resolved into
    gl::Renderbuffer depth{gl::NoCreate};
    gl::Renderbuffer points{gl::NoCreate};
    gl::Framebuffer resolved{gl::NoCreate};

    // Remakes the attachments when the size, samples or points change.
    Status resize(int width, int height, int samples, bool withPoints);
    // The framebuffer that holds the finished frame's single-sampled colour.
    GLuint readFramebuffer() const { return samples > 0 ? resolved.id() : framebuffer.id(); }
};

// A portal view's image: half-float colour (sampled, linear filtering, clamped) and depth;
// with points, a float texture of world points and flags (fetched texel by texel); with
// mipmaps, the colour has its full mip chain (made by the renderer after drawing; for blur()).
struct PortalTarget {
    int width = 0, height = 0;
    bool withPoints = false;
    bool mipmapped = false;
    gl::Texture colour{GL_TEXTURE_2D};
    gl::Renderbuffer depth;
    gl::Framebuffer framebuffer;
    gl::Texture points{gl::NoCreate};
    std::uint64_t lastUsed = 0; // the pool's frame count when it was last acquired

    PortalTarget(int width, int height, bool withPoints, bool mipmapped);
    // Bytes of GPU memory it holds (colour and its chain, depth, points).
    std::size_t bytes() const;
};

// Targets are reused across views and frames, keyed by size and attachments: a view's target
// is held from its drawing until its parent has sampled it. Adaptive sizes change as the
// camera moves: a free target not used for kKeptFrames frames is deleted.
class TargetPool {
public:
    // A free target of this size, made when there is none; an error if GL cannot complete it.
    Result<PortalTarget*> acquire(int width, int height, bool withPoints, bool mipmapped);
    // Gives an acquired target back.
    void release(PortalTarget* target) { adopt(take(target)); }
    // Hands an acquired target over to the caller (the image cache), out of the pool for good.
    std::unique_ptr<PortalTarget> take(PortalTarget* target);
    // Takes a target back (given back, or one the image cache no longer keeps), free for use.
    void adopt(std::unique_ptr<PortalTarget> target);
    // Called once a frame: deletes the targets that have been free for kKeptFrames frames.
    void endFrame();

private:
    static constexpr std::uint64_t kKeptFrames = 8;
    std::map<std::tuple<int, int, bool, bool>, std::vector<std::unique_ptr<PortalTarget>>> free_;
    std::vector<std::unique_ptr<PortalTarget>> inUse_;
    std::uint64_t frame_ = 0;
};

} // namespace vitrum
