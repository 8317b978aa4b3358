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

// For programs that render on llvmpipe (Mesa's software GL): call once, first. llvmpipe takes
// each scene's bins from malloc and frees them once the scene is drawn, many scenes a frame, and
// glibc gives freed memory above 128 KiB back to the kernel, so the next scene faults fresh
// zeroed pages in again. This keeps up to 256 MiB of freed memory in the heap instead (glibc's
// mallopt; it changes the process's allocator, nothing else, and does nothing elsewhere).
void keepFreedMemory();

} // namespace vitrum
