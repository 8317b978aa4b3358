#include "commands.h"

#include <CLI/CLI.hpp>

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
    renderCommand->add_option("--frames", render.frames,
                              "Frames to time; the median is reported")
        ->capture_default_str()
        ->check(CLI::Range(1, 10000));

    InfoOptions info;
    CLI::App* infoCommand = app.add_subcommand(
        "info", "Describe a scene: cameras, meshes, materials, portals, cells");
    infoCommand->add_option("scene", info.scene, "A .gltf or .glb file (omit for the default)");
    infoCommand->add_flag("--gl", info.gl, "Print the OpenGL renderer and version instead");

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
