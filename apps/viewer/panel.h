// The viewer's Dear ImGui panel: every renderer setting, global and per portal, kept valid;
// live statistics with a frame-time graph; the view tree of the frame; each portal's image.
#pragma once

#include "vitrum/renderer.h"
#include "vitrum/scene.h"
#include "vitrum/settings.h"

#include <set>
#include <span>
#include <string>
#include <vector>

namespace vitrum::viewer {

// What the viewer shows the panel besides the frame's statistics.
struct ViewerStatus {
    std::span<const float> frameMilliseconds; // recent frames, oldest first
    double panelMilliseconds = 0.0;           // CPU time the panel took last frame
    Camera camera;                            // seen from now
    float speed = 1.0f;                       // of the fly camera, m/s
    bool recording = false;
    bool playing = false;
    std::string message; // the latest thing to tell (a screenshot written, a refusal)
};

// What the person asked for in the panel this frame.
struct PanelRequests {
    bool screenshot = false;
    bool toggleRecording = false;
    int jumpToCamera = -1;       // an index into the scene's cameras
    bool portalsChanged = false; // per-portal settings changed: the renderer is made again
};

class Panel {
public:
    // The sections to open at first: any of cameras, settings (open anyway), portals, tree,
    // images.
    static constexpr const char* kSections = "cameras, settings, portals, tree, images";
    Panel(Scene& scene, std::set<std::string> open) : scene_(scene), opened_(std::move(open)) {
        opened_.insert("settings");
    }
    ~Panel();
    Panel(const Panel&) = delete;
    Panel& operator=(const Panel&) = delete;

    // Builds this frame's panel. Edits `settings` (a change that findProblem refuses is undone
    // and told) and the scene's per-portal settings.
    PanelRequests build(RenderSettings& settings, const FrameStats& stats,
                        const ViewerStatus& status);
    // The last frame's portal images (RenderSettings::keepViewImages), shown in the panel.
    void setPortalImages(const std::vector<ViewImage>& images);
    const std::string& refusal() const { return refusal_; }
    // Tells why a setting the renderer refused (one findProblem cannot judge: a layer
    // expression that does not split into the texture units asked for) was undone.
    void refuse(std::string why) { refusal_ = std::move(why); }

private:
    // A collapsing header, open on the first frame when its section is among those to open.
    bool header(const char* label, const std::string& name);
    void settingsSection(RenderSettings& settings);
    bool portalsSection();
    void viewTreeSection(const RenderSettings& settings, const Camera& camera);
    void portalImagesSection();

    Scene& scene_;
    std::set<std::string> opened_; // sections still to open
    std::string refusal_;
    struct Thumbnail {
        unsigned texture = 0;
        std::string name;
        int width = 0, height = 0;
    };
    std::vector<Thumbnail> thumbnails_, retired_; // shown; shown last frame
};

} // namespace vitrum::viewer
