// A window with an OpenGL 4.5 core context, through GLFW. Only programs that open windows link
// this (vitrum::window, absent when built with VITRUM_WITH_WINDOW=OFF); the renderer sees the
// Context interface alone. window() is for the program's own input handling.
#pragma once

#include "vitrum/context.h"

#include <memory>
#include <string>

struct GLFWwindow;

namespace vitrum {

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

} // namespace vitrum
