// `vitrum view`: the command line's side of the viewer (apps/viewer); everything it opens is
// checked here first, in the words of the other commands.
#include "commands.h"

#if VITRUM_WITH_VIEWER
#include "viewer.h"
#endif

#include <cstdio>

namespace vitrum::app {

int runView(const ViewOptions& options) {
#if !VITRUM_WITH_VIEWER
    (void)options;
    return fail("this vitrum was built without its viewer (VITRUM_WITH_WINDOW=OFF); vitrum "
                "render draws a scene into a PNG");
#else
    if (const std::optional<std::string> missing = viewer::missingDisplay())
        return fail(*missing);
    Result<RenderSettings> settings = renderSettings(options.size, options.portals);
    if (!settings)
        return fail(settings.error().message);
    if (const std::optional<SettingProblem> problem = findProblem(*settings))
        return fail(optionProblem(*problem));
    if (options.frames < 0)
        return fail("--frames " + std::to_string(options.frames) +
                    ": must be 0 (until closed) "
                    "or more");
    Result<SceneAndCamera> opened = openSceneAndCamera(options.scene, options.camera);
    if (!opened)
        return fail(opened.error().message);
    viewer::ViewerOptions viewer;
    viewer.frames = options.frames;
    viewer.screenshot = options.screenshot;
    viewer.panel = !options.noPanel;
    viewer.vsync = !options.noVsync;
    viewer.record = options.record;
    Result<std::set<std::string>> sections = viewer::parseSections(options.open);
    if (!sections)
        return fail(sections.error().message);
    viewer.open = std::move(sections).value();
    if (!options.play.empty()) {
        Result<CameraPath> path = options.play == "walkthrough"
                                      ? Result<CameraPath>(defaultWalkthrough())
                                      : loadCameraPath(options.play);
        if (!path)
            return fail(path.error().message);
        viewer.play = std::move(path).value();
    }
    if (Status viewed =
            viewer::runViewer(std::move(opened->scene), opened->camera, *settings, viewer);
        !viewed)
        return fail(viewed.error().message);
    return 0;
#endif
}

} // namespace vitrum::app
