#include "vitrum/window.h"

#include <epoxy/gl.h>

#include <GLFW/glfw3.h>

namespace vitrum {

Result<std::unique_ptr<WindowContext>> WindowContext::create(const WindowOptions& window,
                                                             const ContextOptions& options) {
    if (!glfwInit()) {
        const char* description = nullptr;
        glfwGetError(&description);
        return Error{std::string("GLFW: cannot start (") +
                     (description ? description : "no display?") + ")"};
    }
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 5);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    glfwWindowHint(GLFW_OPENGL_DEBUG_CONTEXT, options.debug ? GLFW_TRUE : GLFW_FALSE);
    glfwWindowHint(GLFW_VISIBLE, window.visible ? GLFW_TRUE : GLFW_FALSE);
    GLFWwindow* handle =
        glfwCreateWindow(window.width, window.height, window.title.c_str(), nullptr, nullptr);
    if (!handle) {
        const char* description = nullptr;
        glfwGetError(&description);
        glfwTerminate();
        return Error{std::string("GLFW: cannot open an OpenGL 4.5 core window (") +
                     (description ? description : "unknown reason") + ")"};
    }
    glfwMakeContextCurrent(handle);
    std::unique_ptr<WindowContext> context(new WindowContext(handle));
    if (Status started = context->initialise("GLFW window", options); !started)
        return started.error();
    return context;
}

WindowContext::~WindowContext() {
    glfwDestroyWindow(window_);
    glfwTerminate();
}

void WindowContext::makeCurrent() { glfwMakeContextCurrent(window_); }
void WindowContext::swapBuffers() { glfwSwapBuffers(window_); }
bool WindowContext::shouldClose() const { return glfwWindowShouldClose(window_) != 0; }

} // namespace vitrum
