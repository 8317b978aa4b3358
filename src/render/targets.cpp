#include "render/targets.h"

#include "gl/shader.h"
#include "math/check.h"

#include <algorithm>
#include <cmath>
#include <iterator>

namespace vitrum {
namespace {

// Both colour attachments of a target with world points: colour, then points.
constexpr GLenum kColourAndPoints[2] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};

} // namespace

Status FrameTarget::resize(int w, int h, int s, bool p) {
    if (w == width && h == height && s == samples && p == withPoints)
        return {};
    width = w;
    height = h;
    samples = s;
    withPoints = p;
    framebuffer = gl::Framebuffer();
    image = gl::Texture(GL_TEXTURE_2D);
    glTextureStorage2D(image.id(), 1, kFrameColourFormat, w, h);
    glTextureParameteri(image.id(), GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTextureParameteri(image.id(), GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTextureParameteri(image.id(), GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTextureParameteri(image.id(), GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    depth = gl::Renderbuffer();
    glNamedRenderbufferStorageMultisample(depth.id(), s, GL_DEPTH_COMPONENT32F, w, h);
    glNamedFramebufferRenderbuffer(framebuffer.id(), GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER,
                                   depth.id());
    multisampledColour = gl::Renderbuffer(gl::NoCreate);
    resolved = gl::Framebuffer(gl::NoCreate);
    if (s > 0) {
        multisampledColour = gl::Renderbuffer();
        glNamedRenderbufferStorageMultisample(multisampledColour.id(), s, kFrameColourFormat, w, h);
        glNamedFramebufferRenderbuffer(framebuffer.id(), GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                                       multisampledColour.id());
        resolved = gl::Framebuffer();
        glNamedFramebufferTexture(resolved.id(), GL_COLOR_ATTACHMENT0, image.id(), 0);
        if (Status complete = gl::checkFramebuffer(resolved, "resolved frame target"); !complete)
            return complete;
    } else {
        glNamedFramebufferTexture(framebuffer.id(), GL_COLOR_ATTACHMENT0, image.id(), 0);
    }
    points = gl::Renderbuffer(gl::NoCreate);
    if (p) {
        points = gl::Renderbuffer();
        glNamedRenderbufferStorage(points.id(), GL_RGBA32F, w, h);
        glNamedFramebufferRenderbuffer(framebuffer.id(), GL_COLOR_ATTACHMENT1, GL_RENDERBUFFER,
                                       points.id());
        glNamedFramebufferDrawBuffers(framebuffer.id(), 2, kColourAndPoints);
    }
    return gl::checkFramebuffer(framebuffer, "frame target");
}

PortalTarget::PortalTarget(int w, int h, bool p, bool m)
    : width(w), height(h), withPoints(p), mipmapped(m) {
    const int levels = m ? static_cast<int>(std::log2(std::max(w, h))) + 1 : 1;
    glTextureStorage2D(colour.id(), levels, GL_RGBA16F, w, h);
    glTextureParameteri(colour.id(), GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTextureParameteri(colour.id(), GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTextureParameteri(colour.id(), GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTextureParameteri(colour.id(), GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glNamedRenderbufferStorage(depth.id(), GL_DEPTH_COMPONENT32F, w, h);
    glNamedFramebufferTexture(framebuffer.id(), GL_COLOR_ATTACHMENT0, colour.id(), 0);
    glNamedFramebufferRenderbuffer(framebuffer.id(), GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER,
                                   depth.id());
    if (withPoints) {
        points = gl::Texture(GL_TEXTURE_2D);
        glTextureStorage2D(points.id(), 1, GL_RGBA32F, w, h);
        glNamedFramebufferTexture(framebuffer.id(), GL_COLOR_ATTACHMENT1, points.id(), 0);
        glNamedFramebufferDrawBuffers(framebuffer.id(), 2, kColourAndPoints);
    }
}

std::size_t PortalTarget::bytes() const {
    // RGBA16F colour (a third more with its chain) and 32-bit depth; RGBA32F points.
    const std::size_t pixels = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
    return pixels * (withPoints ? 28 : 12) + (mipmapped ? pixels * 8 / 3 : 0);
}

Result<PortalTarget*> TargetPool::acquire(int width, int height, bool withPoints, bool mipmapped) {
    std::vector<std::unique_ptr<PortalTarget>>& free =
        free_[{width, height, withPoints, mipmapped}];
    if (free.empty()) {
        auto target = std::make_unique<PortalTarget>(width, height, withPoints, mipmapped);
        if (Status complete = gl::checkFramebuffer(target->framebuffer, "portal target"); !complete)
            return complete.error();
        free.push_back(std::move(target));
    }
    PortalTarget* target = free.back().get();
    target->lastUsed = frame_;
    inUse_.push_back(std::move(free.back()));
    free.pop_back();
    return target;
}

std::unique_ptr<PortalTarget> TargetPool::take(PortalTarget* target) {
    const auto it = std::find_if(inUse_.begin(), inUse_.end(),
                                 [&](const auto& t) { return t.get() == target; });
    // Only targets acquired from this pool and not yet given back are taken.
    VITRUM_CHECK(it != inUse_.end());
    std::unique_ptr<PortalTarget> taken = std::move(*it);
    inUse_.erase(it);
    return taken;
}

void TargetPool::adopt(std::unique_ptr<PortalTarget> target) {
    VITRUM_CHECK(target != nullptr);
    target->lastUsed = frame_;
    free_[{target->width, target->height, target->withPoints, target->mipmapped}].push_back(
        std::move(target));
}

void TargetPool::endFrame() {
    ++frame_;
    for (auto it = free_.begin(); it != free_.end();) {
        std::erase_if(it->second,
                      [&](const auto& t) { return t->lastUsed + kKeptFrames < frame_; });
        it = it->second.empty() ? free_.erase(it) : std::next(it);
    }
}

} // namespace vitrum
