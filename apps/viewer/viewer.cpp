#include "viewer.h"

#include "fly_camera.h"
#include "panel.h"
#include "path_recorder.h"

#include "vitrum/image.h"
#include "vitrum/renderer.h"
#include "vitrum/window.h"

#include <epoxy/gl.h>

#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <filesystem>

namespace vitrum::viewer {
namespace {

using Clock = std::chrono::steady_clock;

constexpr size_t kFrameHistory = 240; // frames in the panel's graph
constexpr float kTurnRadiansPerPixel = 0.003f;

double secondsSince(Clock::time_point start) {
    return std::chrono::duration<double>(Clock::now() - start).count();
}

// The window's back buffer as a PNG, top row first (what the person sees, panel and all).
Status writeScreenshot(const std::filesystem::path& path, int width, int height) {
    Image8 image{width, height, std::vector<std::uint8_t>(static_cast<size_t>(width) * height * 4)};
    glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
    glReadBuffer(GL_BACK);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, image.rgba.data());
    const size_t row = static_cast<size_t>(width) * 4;
    for (int y = 0; y < height / 2; ++y)
        std::swap_ranges(image.rgba.begin() + static_cast<std::ptrdiff_t>(y * row),
                         image.rgba.begin() + static_cast<std::ptrdiff_t>((y + 1) * row),
                         image.rgba.begin() + static_cast<std::ptrdiff_t>((height - 1 - y) * row));
    for (size_t i = 3; i < image.rgba.size(); i += 4)
        image.rgba[i] = 255; // the window's alpha is not the picture's
    if (path.has_parent_path()) {
        std::error_code ignored; // writePng names the folder if it still cannot be written
        std::filesystem::create_directories(path.parent_path(), ignored);
    }
    return writePng(path, image);
}

// Keys pressed this frame (down now, up last frame), for the keys that act once.
class KeyEdges {
public:
    explicit KeyEdges(GLFWwindow* window) : window_(window) {}
    bool pressed(int key) {
        const bool down = glfwGetKey(window_, key) == GLFW_PRESS;
        bool& was = down_[static_cast<size_t>(key)];
        const bool edge = down && !was;
        was = down;
        return edge;
    }

private:
    GLFWwindow* window_;
    std::array<bool, GLFW_KEY_LAST + 1> down_{};
};

double median(std::vector<double> values) {
    if (values.empty())
        return 0.0;
    std::sort(values.begin(), values.end());
    return values[values.size() / 2];
}

// Dear ImGui for the window, made and taken down with it.
class ImGuiLayer {
public:
    explicit ImGuiLayer(GLFWwindow* window) {
        IMGUI_CHECKVERSION();
        ImGui::CreateContext();
        ImGui::GetIO().IniFilename = nullptr; // no imgui.ini left in the working folder
        ImGui::StyleColorsDark();
        ImGui_ImplGlfw_InitForOpenGL(window, true);
        ImGui_ImplOpenGL3_Init("#version 450 core");
    }
    ~ImGuiLayer() {
        ImGui_ImplOpenGL3_Shutdown();
        ImGui_ImplGlfw_Shutdown();
        ImGui::DestroyContext();
    }
    ImGuiLayer(const ImGuiLayer&) = delete;
    ImGuiLayer& operator=(const ImGuiLayer&) = delete;
};

} // namespace

Result<std::set<std::string>> parseSections(const std::string& text) {
    std::set<std::string> sections;
    const std::string known = Panel::kSections;
    size_t start = 0;
    while (start <= text.size() && !text.empty()) {
        const size_t comma = std::min(text.find(',', start), text.size());
        const std::string name = text.substr(start, comma - start);
        if (name.empty() || (", " + known + ",").find(", " + name + ",") == std::string::npos)
            return Error{"--open '" + text + "': '" + name + "' is not a section (" + known + ")"};
        sections.insert(name);
        start = comma + 1;
    }
    return sections;
}

std::optional<std::string> missingDisplay() {
    const char* x11 = std::getenv("DISPLAY");
    const char* wayland = std::getenv("WAYLAND_DISPLAY");
    if ((x11 && *x11) || (wayland && *wayland))
        return std::nullopt;
    return std::string("no display to open a window on (DISPLAY and WAYLAND_DISPLAY are not "
                       "set); vitrum render draws the same scene into a PNG without one");
}

Status runViewer(Scene scene, const Camera& camera, RenderSettings settings,
                 const ViewerOptions& options) {
    if (std::optional<std::string> missing = missingDisplay())
        return Error{*missing};
    Result<std::unique_ptr<WindowContext>> window = WindowContext::create(
        {settings.width, settings.height, "vitrum view: " + scene.source, true}, {false});
    if (!window)
        return Error{window.error().message + "; vitrum render draws the scene without a window"};
    GLFWwindow* handle = (*window)->window();
    glfwSwapInterval(options.vsync ? 1 : 0);
    Result<std::unique_ptr<Renderer>> renderer = Renderer::create(scene);
    if (!renderer)
        return renderer.error();

    ImGuiLayer imgui(handle);
    Panel panel(scene, options.open);
    int drawnUnits = settings.textureUnits; // the texture units the last frame drew with
    const float extent = std::max(scene.bounds().extent(), 1.0f);
    FlyCamera fly(camera, 0.25f * extent);
    KeyEdges keys(handle);
    PathRecorder recorder;
    const std::filesystem::path recordPath =
        options.record.empty() ? std::string("vitrum-path.txt") : options.record;
    std::optional<Camera> playLens;
    if (options.play) {
        Result<Camera> lens = pathLens(*options.play, scene, camera);
        if (!lens)
            return lens.error();
        playLens = *lens;
    }

    bool showPanel = options.panel;
    int screenshots = 0;
    std::string message;
    std::deque<float> history;
    std::vector<double> frameMilliseconds, panelMilliseconds;
    FrameStats stats;
    double lastPanelMs = 0.0;
    glm::dvec2 lastCursor(0.0);
    glfwGetCursorPos(handle, &lastCursor.x, &lastCursor.y);
    const Clock::time_point started = Clock::now();
    Clock::time_point last = started;

    for (int frame = 0;
         !(*window)->shouldClose() && (options.frames == 0 || frame < options.frames); ++frame) {
        glfwPollEvents();
        const Clock::time_point now = Clock::now();
        const float seconds = std::min(std::chrono::duration<float>(now - last).count(), 0.25f);
        last = now;

        ImGui_ImplOpenGL3_NewFrame();
        ImGui_ImplGlfw_NewFrame();
        ImGui::NewFrame();
        const ImGuiIO& io = ImGui::GetIO();

        // Input: the panel gets what it is under; the camera the rest.
        glm::dvec2 cursor;
        glfwGetCursorPos(handle, &cursor.x, &cursor.y);
        const glm::vec2 cursorMove(cursor - lastCursor);
        lastCursor = cursor;
        bool wantScreenshot = false, toggleRecording = false;
        int jumpTo = -1;
        if (!io.WantCaptureKeyboard) {
            if (keys.pressed(GLFW_KEY_ESCAPE))
                glfwSetWindowShouldClose(handle, GLFW_TRUE);
            wantScreenshot = keys.pressed(GLFW_KEY_P) || keys.pressed(GLFW_KEY_F12);
            toggleRecording = keys.pressed(GLFW_KEY_R);
            if (keys.pressed(GLFW_KEY_H))
                showPanel = !showPanel;
            for (int k = 0; k < 9; ++k)
                if (keys.pressed(GLFW_KEY_1 + k) && static_cast<size_t>(k) < scene.cameras.size())
                    jumpTo = k;
        }
        const bool playing = playLens && secondsSince(started) <= options.play->duration();
        if (playing) {
            const Camera onPath = cameraOnPath(*options.play, *playLens, secondsSince(started));
            fly.jumpTo(onPath);
        } else {
            FlyInput input;
            auto held = [&](int key) {
                return glfwGetKey(handle, key) == GLFW_PRESS ? 1.0f : 0.0f;
            };
            if (!io.WantCaptureKeyboard) {
                input.move = {held(GLFW_KEY_D) - held(GLFW_KEY_A),
                              held(GLFW_KEY_E) - held(GLFW_KEY_Q),
                              held(GLFW_KEY_W) - held(GLFW_KEY_S)};
                input.fast = held(GLFW_KEY_LEFT_SHIFT) + held(GLFW_KEY_RIGHT_SHIFT) > 0.0f;
            }
            if (!io.WantCaptureMouse) {
                if (glfwGetMouseButton(handle, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS)
                    input.turn = {cursorMove.x * kTurnRadiansPerPixel,
                                  -cursorMove.y * kTurnRadiansPerPixel};
                input.speedSteps = io.MouseWheel;
            }
            fly.update(input, seconds);
        }

        const Clock::time_point panelStart = Clock::now();
        if (showPanel) {
            ViewerStatus status;
            const std::vector<float> times(history.begin(), history.end());
            status.frameMilliseconds = times;
            status.panelMilliseconds = lastPanelMs;
            status.camera = fly.camera();
            status.speed = fly.speed();
            status.recording = recorder.recording();
            status.playing = playing;
            status.message = message;
            const PanelRequests requests = panel.build(settings, stats, status);
            wantScreenshot = wantScreenshot || requests.screenshot;
            toggleRecording = toggleRecording || requests.toggleRecording;
            if (requests.jumpToCamera >= 0)
                jumpTo = requests.jumpToCamera;
            if (requests.portalsChanged) {
                // Per-portal settings are read when the renderer is made.
                renderer = Renderer::create(scene);
                if (!renderer)
                    return renderer.error();
            }
        } else {
            settings.keepViewImages = false;
        }
        if (jumpTo >= 0)
            fly.jumpTo(scene.cameras[static_cast<size_t>(jumpTo)]);
        if (toggleRecording) {
            if (recorder.recording()) {
                message = recorder.stop(recordPath);
            } else {
                recorder.start(fly.camera().name, secondsSince(started));
                message = "recording a camera path (R to stop)";
            }
        }
        if (recorder.recording())
            recorder.add(fly.camera(), secondsSince(started));
        ImGui::Render();
        double panelMs =
            std::chrono::duration<double, std::milli>(Clock::now() - panelStart).count();

        int width = 0, height = 0;
        glfwGetFramebufferSize(handle, &width, &height);
        if (width > 0 && height > 0) { // nothing to draw while minimised
            settings.width = width;
            settings.height = height;
            Result<FrameStats> drawn = (*renderer)->renderFrame(fly.camera(), settings);
            if (!drawn && settings.textureUnits != drawnUnits) {
                // Units an expression cannot be split into: the last that drew, and why.
                panel.refuse(drawn.error().message);
                settings.textureUnits = drawnUnits;
                drawn = (*renderer)->renderFrame(fly.camera(), settings);
            }
            if (!drawn)
                return drawn.error();
            drawnUnits = settings.textureUnits;
            stats = *drawn;
            if (settings.keepViewImages)
                panel.setPortalImages((*renderer)->viewImages());
            if (Status shown = (*renderer)->drawFrameInto(0, 0, 0, width, height); !shown)
                return shown.error();
            const Clock::time_point drawStart = Clock::now();
            ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
            panelMs += std::chrono::duration<double, std::milli>(Clock::now() - drawStart).count();
            const bool last = options.frames > 0 && frame + 1 == options.frames;
            if (wantScreenshot || (last && !options.screenshot.empty())) {
                const std::filesystem::path path =
                    !options.screenshot.empty()
                        ? std::filesystem::path(options.screenshot)
                        : std::filesystem::path("vitrum-view-" + std::to_string(++screenshots) +
                                                ".png");
                Status written = writeScreenshot(path, width, height);
                message =
                    written ? "screenshot written to " + path.string() : written.error().message;
                if (!written && last)
                    return written.error();
            }
        }
        (*window)->swapBuffers();
        lastPanelMs = panelMs;

        const double frameMs =
            std::chrono::duration<double, std::milli>(Clock::now() - now).count();
        history.push_back(static_cast<float>(frameMs));
        if (history.size() > kFrameHistory)
            history.pop_front();
        frameMilliseconds.push_back(frameMs);
        panelMilliseconds.push_back(panelMs);
    }
    if (recorder.recording())
        std::printf("%s\n", recorder.stop(recordPath).c_str());
    const double frameMedian = median(frameMilliseconds);
    std::printf("view: %zu frames at %dx%d, median %.2f ms (%.1f fps), panel %.2f ms median "
                "(%s), %zu views\n",
                frameMilliseconds.size(), settings.width, settings.height, frameMedian,
                frameMedian > 0 ? 1000.0 / frameMedian : 0.0, median(panelMilliseconds),
                showPanel ? "shown" : "hidden", stats.views);
    return {};
}

} // namespace vitrum::viewer
