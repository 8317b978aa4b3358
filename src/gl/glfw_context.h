// A window with an OpenGL 4.5 core context, through GLFW. Only programs that open windows link
// this (vitrum::window); the renderer sees the Context interface alone.
#pragma once

#include "gl/context.h"

struct GLFWwindow;

namespace vitrum::gl {

struct WindowOptions {
    int width = 1280;
    int height = 720;
    std::string title = "vitrum";
    bool visible = true;
};

class WindowContext final : public Context {
public:
    static Result<std::unique_ptr<WindowContext>> create(const WindowOptions& window,
                                                         const ContextOptions& options = {});
    ~WindowContext() override;
    void makeCurrent() override;
    void swapBuffers();
    bool shouldClose() const;
    GLFWwindow* window() const { return window_; }

private:
    explicit WindowContext(GLFWwindow* window) : window_(window) {}
    GLFWwindow* window_;
};

} // namespace vitrum::gl
