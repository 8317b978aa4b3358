// The OpenGL context the library renders through: a small interface with a headless
// implementation (EGL, here) and a window (GLFW, vitrum/window.h, in the vitrum::window library
// that only programs with windows link). The renderer draws into whatever context is current.
#pragma once

#include "vitrum/error.h"

#include <memory>
#include <string>

namespace vitrum {

struct ContextInfo {
    std::string platform; // "EGL device", "EGL surfaceless", "GLFW window"
    std::string vendor;
    std::string renderer;
    std::string version;
    std::string shadingLanguage;
    int maxTextureSize = 0;
    int maxRenderbufferSize = 0;
    int maxViewportWidth = 0;
    int maxViewportHeight = 0;
    int maxSamples = 0;
};

struct ContextOptions {
    bool debug = true; // a KHR_debug context whose messages go to vitrum::log
};

// An OpenGL 4.5 core context; current on the creating thread until destroyed.
class Context {
public:
    virtual ~Context() = default;
    virtual void makeCurrent() = 0;
    const ContextInfo& info() const { return info_; }

protected:
    // Call once the context is current: checks for 4.5 core, reads the info and installs the
    // debug message callback.
    Status initialise(std::string platform, const ContextOptions& options);

private:
    ContextInfo info_;
};

// A context without a window. Prefers a vendor GPU through EGL's device platform and falls back
// to Mesa's surfaceless platform (llvmpipe). VITRUM_EGL_PLATFORM=device|surfaceless forces one.
Result<std::unique_ptr<Context>> createHeadlessContext(const ContextOptions& options = {});

} // namespace vitrum
