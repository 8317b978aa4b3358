// Headless OpenGL through EGL, without any window system.
#include "vitrum/context.h"

#include <epoxy/egl.h>

#include <cstdlib>
#include <cstring>
#include <vector>

namespace vitrum {
namespace {

bool hasExtension(const char* list, const char* name) {
    if (!list)
        return false;
    const size_t n = std::strlen(name);
    for (const char* p = std::strstr(list, name); p; p = std::strstr(p + n, name))
        if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0'))
            return true;
    return false;
}

std::string eglErrorText() {
    char text[32];
    std::snprintf(text, sizeof text, "EGL error 0x%04x", eglGetError());
    return text;
}

class EglContext final : public Context {
public:
    EglContext(EGLDisplay display, EGLContext context) : display_(display), context_(context) {}
    ~EglContext() override {
        eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
        eglDestroyContext(display_, context_);
        eglTerminate(display_);
    }
    void makeCurrent() override {
        eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_);
    }
    Status start(std::string platform, const ContextOptions& options) {
        return initialise(std::move(platform), options);
    }

private:
    EGLDisplay display_;
    EGLContext context_;
};

// The first EGL device that is not Mesa's software device: a vendor GPU, if there is one.
EGLDisplay hardwareDeviceDisplay(const char* clientExtensions) {
    if (!hasExtension(clientExtensions, "EGL_EXT_device_enumeration") ||
        !hasExtension(clientExtensions, "EGL_EXT_platform_device"))
        return EGL_NO_DISPLAY;
    EGLint count = 0;
    if (!eglQueryDevicesEXT(0, nullptr, &count) || count <= 0)
        return EGL_NO_DISPLAY;
    std::vector<EGLDeviceEXT> devices(static_cast<size_t>(count));
    eglQueryDevicesEXT(count, devices.data(), &count);
    for (EGLDeviceEXT device : devices) {
        const char* extensions = eglQueryDeviceStringEXT(device, EGL_EXTENSIONS);
        if (hasExtension(extensions, "EGL_MESA_device_software"))
            continue;
        EGLDisplay display = eglGetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT, device, nullptr);
        if (display != EGL_NO_DISPLAY)
            return display;
    }
    return EGL_NO_DISPLAY;
}

} // namespace

Result<std::unique_ptr<Context>> createHeadlessContext(const ContextOptions& options) {
    const char* clientExtensions = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    const char* forced = std::getenv("VITRUM_EGL_PLATFORM");
    const std::string choice = forced ? forced : "";
    if (!choice.empty() && choice != "device" && choice != "surfaceless")
        return Error{"VITRUM_EGL_PLATFORM=" + choice + ": expected device or surfaceless"};

    EGLDisplay display = EGL_NO_DISPLAY;
    std::string platform;
    if (choice != "surfaceless") {
        display = hardwareDeviceDisplay(clientExtensions);
        platform = "EGL device";
    }
    if (display == EGL_NO_DISPLAY && choice != "device" &&
        hasExtension(clientExtensions, "EGL_MESA_platform_surfaceless")) {
        display =
            eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
        platform = "EGL surfaceless";
    }
    if (display == EGL_NO_DISPLAY)
        return Error{"EGL: no headless display (needs EGL_EXT_platform_device with a GPU, or "
                     "Mesa's EGL_MESA_platform_surfaceless: install libegl-mesa0 and "
                     "libgl1-mesa-dri)"};
    EGLint major = 0, minor = 0;
    if (!eglInitialize(display, &major, &minor))
        return Error{platform + ": eglInitialize failed (" + eglErrorText() + ")"};
    auto fail = [&](const std::string& what) {
        Error error{platform + ": " + what + " (" + eglErrorText() + ")"};
        eglTerminate(display);
        return error;
    };
    if (!eglBindAPI(EGL_OPENGL_API))
        return fail("the OpenGL API is not available");
    const char* displayExtensions = eglQueryString(display, EGL_EXTENSIONS);
    if (!hasExtension(displayExtensions, "EGL_KHR_surfaceless_context"))
        return fail("EGL_KHR_surfaceless_context is missing");

    EGLConfig config = EGL_NO_CONFIG_KHR;
    if (!hasExtension(displayExtensions, "EGL_KHR_no_config_context")) {
        const EGLint configAttributes[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
        EGLint found = 0;
        if (!eglChooseConfig(display, configAttributes, &config, 1, &found) || found == 0)
            return fail("no EGL config renders OpenGL");
    }
    const EGLint contextAttributes[] = {EGL_CONTEXT_MAJOR_VERSION,
                                        4,
                                        EGL_CONTEXT_MINOR_VERSION,
                                        5,
                                        EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                        EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                        EGL_CONTEXT_OPENGL_DEBUG,
                                        options.debug ? EGL_TRUE : EGL_FALSE,
                                        EGL_NONE};
    EGLContext context = eglCreateContext(display, config, EGL_NO_CONTEXT, contextAttributes);
    if (context == EGL_NO_CONTEXT)
        return fail("cannot create an OpenGL 4.5 core context");
    if (!eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context)) {
        eglDestroyContext(display, context);
        return fail("cannot make the context current");
    }
    auto result = std::make_unique<EglContext>(display, context);
    if (Status started = result->start(platform, options); !started)
        return started.error();
    return std::unique_ptr<Context>(std::move(result));
}

} // namespace vitrum
