#include "commands.h"

#include <CLI/CLI.hpp>

namespace {

void addPortalOptions(CLI::App* command, vitrum::app::PortalOptions& options) {
    command
        ->add_option("--refraction", options.refraction,
                     "Refraction mode: paper, paper-center, axis, apparent-depth, vertex or none")
        ->capture_default_str();
    command
        ->add_option("--mapping", options.mapping,
                     "Portal image mapping: projective, or grid:N (the paper's N x N grid)")
        ->capture_default_str();
    command
        ->add_option("--portal-res", options.portalResolution,
                     "Size N of each portal's N x N image")
        ->capture_default_str();
    command->add_option("--max-depth", options.maxDepth, "Portal views along one path, at most")
        ->capture_default_str();
    command
        ->add_option("--max-views", options.maxViews,
                     "Portal views in one frame, at most (the deepest are cut first)")
        ->capture_default_str();
    command->add_option("--fresnel", options.fresnel,
                        "schlick, exact or none (default: the scene's extras.vitrum.fresnel)");
}

} // namespace

int main(int argc, char** argv) {
    using namespace vitrum::app;
    CLI::App app{"vitrum: real-time reflection and refraction on flat surfaces through portals"};
    app.require_subcommand(1);
    app.set_version_flag("--version", "vitrum 0.1.0");

    RenderOptions render;
    CLI::App* renderCommand =
        app.add_subcommand("render", "Render a glTF scene (default: the built-in scene) to PNG");
    renderCommand->add_option("scene", render.scene, "A .gltf or .glb file (omit for the default)");
    renderCommand->add_option("--camera", render.camera,
                              "The name of the camera's node (default: the first camera)");
    renderCommand->add_option("--size", render.size, "Image size WIDTHxHEIGHT in pixels")
        ->capture_default_str();
    renderCommand->add_option("--out", render.out, "The PNG to write")->capture_default_str();
    renderCommand->add_option("--msaa", render.msaa, "Samples a pixel, 0 for none")
        ->capture_default_str()
        ->check(CLI::Range(0, 64));
    renderCommand->add_option("--frames", render.frames, "Frames to time; the median is reported")
        ->capture_default_str()
        ->check(CLI::Range(1, 10000));
    addPortalOptions(renderCommand, render.portals);
    renderCommand->add_option("--debug-views", render.debugViews,
                              "Also write every portal view's image into this folder");

    InfoOptions info;
    CLI::App* infoCommand =
        app.add_subcommand("info", "Describe a scene: cameras, meshes, materials, portals, cells");
    infoCommand->add_option("scene", info.scene, "A .gltf or .glb file (omit for the default)");
    infoCommand->add_flag("--gl", info.gl, "Print the OpenGL renderer and version instead");
    infoCommand->add_flag("--views", info.views,
                          "Print the view tree one frame would render (with --camera, --size)");
    infoCommand->add_option("--camera", info.camera, "The camera for --views");
    infoCommand->add_option("--size", info.size, "The frame size for --views")
        ->capture_default_str();
    addPortalOptions(infoCommand, info.portals);

    std::string exportPath;
    CLI::App* exportCommand = app.add_subcommand(
        "export-default", "Write the built-in default scene as a binary glTF file");
    exportCommand->add_option("file", exportPath, "The .glb file to write")->required();

    CLI11_PARSE(app, argc, argv);
    if (renderCommand->parsed())
        return runRender(render);
    if (infoCommand->parsed())
        return runInfo(info);
    return runExportDefault(exportPath);
}
