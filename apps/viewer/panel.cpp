#include "panel.h"

#include "vitrum/frame_plan.h"
#include "vitrum/image.h"

#include <epoxy/gl.h>
#include <imgui.h>

#include <algorithm>
#include <cstdint>
#include <map>
#include <set>

namespace vitrum::viewer {
namespace {

constexpr RefractionMode kModes[] = {RefractionMode::Vertex,        RefractionMode::Axis,
                                     RefractionMode::Paper,         RefractionMode::PaperCenter,
                                     RefractionMode::ApparentDepth, RefractionMode::None};
constexpr const char* kModeNames[] = {"vertex (exact)", "axis",           "paper",
                                      "paper-center",   "apparent-depth", "none"};
constexpr const char* kFresnelNames[] = {"the scene's", "schlick", "exact", "none"};
constexpr const char* kRangeFallbacks[] = {"latest image", "transparent"};
constexpr const char* kCutFallbacks[] = {"black", "latest image", "nearest view"};

// The largest portal image side the panel offers, texels (the GL may allow more).
constexpr int kMaxPanelResolution = 4096;
// The longest range the slider offers, metres (0 is none).
constexpr float kMaxPanelRange = 100.0f;

int indexOf(RefractionMode mode) {
    for (int i = 0; i < static_cast<int>(std::size(kModes)); ++i)
        if (kModes[i] == mode)
            return i;
    return 0;
}

void hint(const char* text) {
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("%s", text);
}

} // namespace

Panel::~Panel() {
    for (const std::vector<Thumbnail>* list : {&thumbnails_, &retired_})
        for (const Thumbnail& t : *list)
            glDeleteTextures(1, &t.texture);
}

bool Panel::header(const char* label, const std::string& name) {
    if (opened_.erase(name))
        ImGui::SetNextItemOpen(true);
    return ImGui::CollapsingHeader(label);
}

PanelRequests Panel::build(RenderSettings& settings, const FrameStats& stats,
                           const ViewerStatus& status) {
    PanelRequests requests;
    ImGui::SetNextWindowPos(ImVec2(10, 10), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowSize(ImVec2(360, 0), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowBgAlpha(0.85f);
    ImGui::Begin("vitrum");
    ImGui::PushItemWidth(ImGui::GetWindowWidth() * 0.55f); // the rest for the labels

    // Statistics first: what a person looks at while flying.
    const std::span<const float> times = status.frameMilliseconds;
    std::vector<float> sorted(times.begin(), times.end());
    std::sort(sorted.begin(), sorted.end());
    const float median = sorted.empty() ? 0.0f : sorted[sorted.size() / 2];
    ImGui::Text("%.1f fps  (%.1f ms median of %zu frames)", median > 0 ? 1000.0f / median : 0.0f,
                median, sorted.size());
    // From 0 to half again the slowest frame shown, so that the line never runs along an edge.
    ImGui::PlotLines("##frame times", times.data(), static_cast<int>(times.size()), 0, "frame ms",
                     0.0f, 1.5f * (sorted.empty() ? 1.0f : sorted.back()),
                     ImVec2(ImGui::GetContentRegionAvail().x, 60));
    ImGui::Text("views %zu   portal pixels %.2f M", stats.views,
                static_cast<double>(stats.portalPixels) / 1e6);
    ImGui::Text("triangles %zu in %zu draws", stats.trianglesDrawn, stats.drawCalls);
    ImGui::Text("plan %.2f ms   panel %.2f ms", stats.planMilliseconds, status.panelMilliseconds);
    if (settings.cache || settings.cutFallback == RenderSettings::CutFallback::LatestImage)
        ImGui::Text("cache: %zu hits, %zu misses, %zu kept, %.1f MiB", stats.cacheHits,
                    stats.cacheMisses, stats.cacheImages, stats.cacheMiB);
    const glm::vec3 eye = status.camera.position();
    ImGui::Text("eye %.2f %.2f %.2f m   speed %.2f m/s", eye.x, eye.y, eye.z, status.speed);
    if (ImGui::Button(status.recording ? "stop recording (R)" : "record path (R)"))
        requests.toggleRecording = true;
    ImGui::SameLine();
    if (ImGui::Button("screenshot (P)"))
        requests.screenshot = true;
    if (status.playing)
        ImGui::TextUnformatted("playing a camera path");
    if (!status.message.empty())
        ImGui::TextWrapped("%s", status.message.c_str());
    if (!refusal_.empty())
        ImGui::TextColored(ImVec4(1.0f, 0.5f, 0.4f, 1.0f), "%s", refusal_.c_str());

    if (!scene_.cameras.empty() && header("Cameras", "cameras")) {
        for (size_t i = 0; i < scene_.cameras.size(); ++i) {
            const std::string label = (i < 9 ? std::to_string(i + 1) + ": " : std::string()) +
                                      scene_.cameras[i].name + "##camera" + std::to_string(i);
            if (ImGui::Button(label.c_str()))
                requests.jumpToCamera = static_cast<int>(i);
        }
    }
    if (header("Settings", "settings"))
        settingsSection(settings);
    if (header("Portals", "portals"))
        requests.portalsChanged = portalsSection();
    if (header("View tree", "tree"))
        viewTreeSection(settings, status.camera);
    const bool showImages = header("Portal images", "images");
    settings.keepViewImages = showImages; // read back only while shown: it is slow
    if (showImages)
        portalImagesSection();
    ImGui::TextDisabled("WASD QE fly, right mouse look, wheel speed, Shift fast,\n"
                        "1-9 cameras, P screenshot, R record, H panel, Esc quit");
    ImGui::PopItemWidth();
    ImGui::End();
    return requests;
}

void Panel::settingsSection(RenderSettings& settings) {
    const RenderSettings before = settings;
    int mode = indexOf(settings.refraction);
    if (ImGui::Combo("refraction", &mode, kModeNames, static_cast<int>(std::size(kModeNames))))
        settings.refraction = kModes[mode];
    hint("How a refraction view is made (README: Portals). vertex is exact.");
    if (settings.refraction == RefractionMode::Vertex) {
        ImGui::SliderFloat("vertex min worth", &settings.vertexMinWorth, 0.0f, 0.05f, "%.4f");
        hint("Refraction views worth less than this share of the frame use axis mode");
    }
    bool grid = settings.mapping.kind == Mapping::Kind::Grid;
    if (ImGui::Checkbox("grid mapping", &grid))
        settings.mapping.kind = grid ? Mapping::Kind::Grid : Mapping::Kind::Projective;
    hint("The paper's N x N grid of texture coordinates instead of exact projective mapping");
    if (grid) {
        ImGui::SameLine();
        ImGui::SliderInt("N", &settings.mapping.gridSize, 1, 64);
    }
    bool adaptive = !settings.portalResolution.has_value();
    if (ImGui::Checkbox("adaptive resolution", &adaptive))
        settings.portalResolution = adaptive ? std::nullopt : std::optional<int>(256);
    if (adaptive) {
        ImGui::SliderFloat("texels per pixel", &settings.portalTexelsPerPixel, 0.25f, 4.0f);
    } else {
        int resolution = *settings.portalResolution;
        if (ImGui::SliderInt("resolution", &resolution, 16, kMaxPanelResolution))
            settings.portalResolution = resolution;
    }
    ImGui::SliderInt("max depth", &settings.maxDepth, 0, 16);
    ImGui::SliderInt("max views", &settings.maxViews, 1, 1000);
    // The paper's k: texture units a pass of a layer expression binds (0: all this GL has).
    ImGui::SliderInt("texture units k", &settings.textureUnits, 0, 24,
                     settings.textureUnits == 0 ? "all" : "%d");
    int fresnel = settings.fresnel ? 1 + static_cast<int>(*settings.fresnel) : 0;
    if (ImGui::Combo("Fresnel", &fresnel, kFresnelNames, 4))
        settings.fresnel =
            fresnel == 0 ? std::nullopt : std::optional(static_cast<FresnelMode>(fresnel - 1));
    ImGui::Checkbox("warp reflections", &settings.warpReflections);
    ImGui::SliderFloat("exact reflection min worth", &settings.exactReflectionMinWorth, 0.0f, 0.2f,
                       "%.3f");
    hint("Vertex mode: reflections inside warped views exact too (README: Portals)");

    float range = std::isfinite(settings.portalRange) ? settings.portalRange : 0.0f;
    if (ImGui::SliderFloat("range (m)", &range, 0.0f, kMaxPanelRange, range > 0 ? "%.1f" : "none"))
        settings.portalRange = range > 0.0f ? range : std::numeric_limits<float>::infinity();
    int rangeFallback = static_cast<int>(settings.rangeFallback);
    if (ImGui::Combo("out of range", &rangeFallback, kRangeFallbacks, 2))
        settings.rangeFallback = static_cast<RenderSettings::RangeFallback>(rangeFallback);
    int cutFallback = static_cast<int>(settings.cutFallback);
    if (ImGui::Combo("cut paths", &cutFallback, kCutFallbacks, 3))
        settings.cutFallback = static_cast<RenderSettings::CutFallback>(cutFallback);
    ImGui::Checkbox("image cache", &settings.cache);
    if (settings.cache) {
        ImGui::SliderFloat("cache error (px)", &settings.cacheMaxErrorPixels, 0.05f, 8.0f);
        float mib = static_cast<float>(settings.cacheMemoryMiB);
        if (ImGui::SliderFloat("cache MiB", &mib, 1.0f, 1024.0f))
            settings.cacheMemoryMiB = mib;
    }
    ImGui::SliderFloat("fade (s)", &settings.fadeSeconds, 0.0f, 2.0f);
    if (const std::optional<SettingProblem> problem = findProblem(settings)) {
        refusal_ = describe(*problem);
        settings = before;
    } else if (ImGui::IsAnyItemActive()) {
        refusal_.clear(); // the next edit that holds
    }
}

bool Panel::portalsSection() {
    // Each instance with a mirror or glass face, once.
    std::set<int> instances;
    for (const Portal& portal : scene_.portals)
        instances.insert(portal.instance);
    bool changed = false;
    for (const int i : instances) {
        Instance& instance = scene_.instances[static_cast<size_t>(i)];
        PortalSettings& own = instance.portalSettings;
        ImGui::PushID(i);
        if (ImGui::TreeNode(instance.name.c_str())) {
            bool fixed = own.resolution.has_value();
            if (ImGui::Checkbox("own resolution", &fixed)) {
                own.resolution = fixed ? std::optional<int>(256) : std::nullopt;
                changed = true;
            }
            if (fixed) {
                int resolution = *own.resolution;
                if (ImGui::SliderInt("texels", &resolution, 16, kMaxPanelResolution)) {
                    own.resolution = resolution;
                    changed = true;
                }
            }
            float range = own.range.value_or(0.0f);
            if (ImGui::SliderFloat("own range (m)", &range, 0.0f, kMaxPanelRange,
                                   range > 0 ? "%.1f" : "global")) {
                own.range = range > 0.0f ? std::optional(range) : std::nullopt;
                changed = true;
            }
            int mode = own.refraction ? 1 + indexOf(*own.refraction) : 0;
            const char* modes[1 + std::size(kModeNames)] = {"global"};
            std::copy(std::begin(kModeNames), std::end(kModeNames), modes + 1);
            if (ImGui::Combo("own refraction", &mode, modes, static_cast<int>(std::size(modes)))) {
                own.refraction = mode == 0 ? std::nullopt : std::optional(kModes[mode - 1]);
                changed = true;
            }
            ImGui::TreePop();
        }
        ImGui::PopID();
    }
    return changed;
}

void Panel::viewTreeSection(const RenderSettings& settings, const Camera& camera) {
    const FramePlan plan = planFrame(scene_, camera, settings);
    ImGui::Text("%zu views, %.2f M portal pixels", plan.views.size(),
                static_cast<double>(plan.portalPixels) / 1e6);
    std::map<int, std::vector<int>> children;
    for (size_t i = 1; i < plan.views.size(); ++i)
        children[plan.views[i].parent].push_back(static_cast<int>(i));
    // Depth first, each view a node; the views are few hundred at most (--max-views).
    auto node = [&](auto&& self, int index) -> void {
        const PlannedView& v = plan.views[static_cast<size_t>(index)];
        const auto found = children.find(index);
        const bool leaf = found == children.end();
        const ImGuiTreeNodeFlags flags = leaf ? ImGuiTreeNodeFlags_Leaf : 0;
        const bool open =
            ImGui::TreeNodeEx(reinterpret_cast<void*>(static_cast<std::intptr_t>(index)), flags,
                              "%d %s %s  %dx%d  worth %.0f", index, v.kind.c_str(),
                              v.portal.c_str(), v.width, v.height, v.worth);
        if (!open)
            return;
        if (!leaf)
            for (const int child : found->second)
                self(self, child);
        ImGui::TreePop();
    };
    if (!plan.views.empty())
        node(node, 0);
}

void Panel::setPortalImages(const std::vector<ViewImage>& images) {
    // This frame's panel, drawn after this call, still shows the last frame's textures: they
    // go one frame later.
    for (const Thumbnail& t : retired_)
        glDeleteTextures(1, &t.texture);
    retired_ = std::move(thumbnails_);
    thumbnails_.clear();
    for (const ViewImage& view : images) {
        const Image8 encoded = toSrgb8(view.image);
        Thumbnail t{0, view.name, encoded.width, encoded.height};
        glCreateTextures(GL_TEXTURE_2D, 1, &t.texture);
        glTextureStorage2D(t.texture, 1, GL_RGBA8, t.width, t.height);
        glTextureSubImage2D(t.texture, 0, 0, 0, t.width, t.height, GL_RGBA, GL_UNSIGNED_BYTE,
                            encoded.rgba.data());
        glTextureParameteri(t.texture, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
        thumbnails_.push_back(t);
    }
}

void Panel::portalImagesSection() {
    if (thumbnails_.empty())
        ImGui::TextUnformatted("no portal views in this frame");
    for (const Thumbnail& t : thumbnails_) {
        // Within 160 x 120 pixels, in the image's own shape.
        const float scale =
            std::min(160.0f / static_cast<float>(t.width), 120.0f / static_cast<float>(t.height));
        const float width = scale * static_cast<float>(t.width);
        const float height = scale * static_cast<float>(t.height);
        ImGui::TextUnformatted(t.name.c_str());
        ImGui::Image(reinterpret_cast<ImTextureID>(static_cast<std::intptr_t>(t.texture)),
                     ImVec2(width, height));
    }
}

} // namespace vitrum::viewer
