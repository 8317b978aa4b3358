#include "bench.h"
#include "commands.h"

#include "vitrum/context.h"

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
                     "Each portal's image: adaptive (as many texels as it covers pixels on "
                     "screen), or N for N x N")
        ->capture_default_str();
    command
        ->add_option("--vertex-min-worth", options.vertexMinWorth,
                     "Vertex mode only for refraction views worth this share of the frame's "
                     "pixels (the rest: axis); 0 for every view")
        ->capture_default_str();
    command
        ->add_option("--texels-per-pixel", options.texelsPerPixel,
                     "Adaptive portal images: texels per screen pixel along each axis")
        ->capture_default_str();
    command
        ->add_option("--max-portal-pixels", options.maxPortalPixels,
                     "Pixels of all portal images of a frame together, at most (adaptive "
                     "images are all scaled down to fit)")
        ->capture_default_str();
    command->add_option("--max-depth", options.maxDepth, "Portal views along one path, at most")
        ->capture_default_str();
    command
        ->add_option("--max-views", options.maxViews,
                     "Portal views in one frame, at most (the least valuable are cut first)")
        ->capture_default_str();
    command
        ->add_option("--texture-units", options.textureUnits,
                     "Texture units one pass of a layer expression may bind (the paper's k); "
                     "more are split into passes joined by blending. 0: all this GL has")
        ->capture_default_str();
    command->add_option("--fresnel", options.fresnel,
                        "schlick, exact or none (default: the scene's extras.vitrum.fresnel)");
    command->add_flag("--cache", options.cache,
                      "Reuse portal images while a fresh one would differ by at most "
                      "--cache-error pixels (README: real time)");
    command
        ->add_option("--cache-error", options.cacheErrorPixels,
                     "Image cache: the largest error a kept image may show, final-image pixels")
        ->capture_default_str();
    command->add_option("--cache-mib", options.cacheMiB, "Image cache: memory for kept images")
        ->capture_default_str();
    command
        ->add_option("--cut-fallback", options.cutFallback,
                     "What a path cut by a limit shows: black (glass seen from air cut by a "
                     "budget: unbent, seen through), nearest (as black, but a face inside "
                     "glass cut by a budget shows a view of the same face drawn this frame), "
                     "or latest (that portal's latest kept image)")
        ->capture_default_str();
    command
        ->add_option("--fade", options.fadeSeconds,
                     "Seconds a kept image takes to fade out when a fresh one replaces it, "
                     "and glass to fade out or in at its range (transparent fallback)")
        ->capture_default_str();
    command
        ->add_option("--range", options.range,
                     "Portals farther than this (metres) get no view of their own; 0: none")
        ->capture_default_str();
    command
        ->add_option("--range-fallback", options.rangeFallback,
                     "What a portal out of range shows: latest (its latest kept image) or "
                     "transparent (glass not drawn)")
        ->capture_default_str();
    command
        ->add_option("--exact-reflection-min-worth", options.exactReflectionMinWorth,
                     "Exact reflections inside warped views only for those worth this share of "
                     "the frame's pixels (the rest: axis); 0 for every one")
        ->capture_default_str();
    command->add_flag("--warp-reflections,!--no-warp-reflections", options.warpReflections,
                      "Vertex mode: reflections inside warped views warped exactly too, the axis "
                      "one filling where the chain has no path (the default); "
                      "--no-warp-reflections: axis alone");
}

void addPathOptions(CLI::App* command, vitrum::app::PathOptions& options) {
    command->add_option("--path", options.path,
                        "Frames along a camera path: a path file (README: camera paths), or "
                        "'walkthrough' for the built-in scene's");
    command->add_option("--fps", options.fps, "Frames a second of path time, with --path")
        ->capture_default_str();
}

void addCameraOptions(CLI::App* command, vitrum::app::CameraOptions& options) {
    command->add_option("--camera", options.name,
                        "The name of the camera's node (default: the first camera)");
    command->add_option("--eye", options.eye,
                        "Move the camera to X,Y,Z (metres), looking at --target");
    command->add_option("--target", options.target, "The point X,Y,Z the moved camera looks at");
    command->add_option("--fov", options.fovDegrees,
                        "Vertical field of view in degrees (default: the camera's)");
}

} // namespace

int main(int argc, char** argv) {
    using namespace vitrum::app;
    vitrum::keepFreedMemory();
    CLI::App app{"vitrum: real-time reflection and refraction on flat surfaces through portals"};
    app.require_subcommand(1);
    app.set_version_flag("--version", "vitrum 0.1.0");
    double maxImageMiB = 1024.0, maxGeometryMiB = 1024.0;
    app.add_option("--max-image-mib", maxImageMiB,
                   "Loading a scene: its textures may decode to this many MiB, all together "
                   "(before the command: vitrum --max-image-mib 4096 render big.glb)")
        ->capture_default_str();
    app.add_option("--max-geometry-mib", maxGeometryMiB,
                   "Loading a scene: its meshes' vertices and indices may take this many MiB")
        ->capture_default_str();

    RenderOptions render;
    CLI::App* renderCommand =
        app.add_subcommand("render", "Render a glTF scene (default: the built-in scene) to PNG");
    renderCommand->add_option("scene", render.scene, "A .gltf or .glb file (omit for the default)");
    addCameraOptions(renderCommand, render.camera);
    renderCommand->add_option("--size", render.size, "Image size WIDTHxHEIGHT in pixels")
        ->capture_default_str();
    renderCommand->add_option("--out", render.out, "The PNG to write")->capture_default_str();
    renderCommand->add_option("--msaa", render.msaa, "Samples a pixel, 0 for none")
        ->capture_default_str()
        ->check(CLI::Range(0, 64));
    renderCommand->add_option("--frames", render.frames, "Frames to time; the median is reported")
        ->capture_default_str()
        ->check(CLI::Range(1, 10000));
    renderCommand
        ->add_option("--time", render.time,
                     "The scene's clock in seconds for every frame (layer textures scroll by it); "
                     "a --path keeps its own")
        ->capture_default_str();
    addPortalOptions(renderCommand, render.portals);
    renderCommand->add_option("--debug-views", render.debugViews,
                              "Also write every portal view's image into this folder");
    renderCommand->add_option("--mask-out", render.maskOut,
                              "Also write the pixels seen through mirrors and glass (PNG)");
    renderCommand->add_option("--points-out", render.pointsOut,
                              "Also write the world point each pixel shows (PFM, for compare)");
    addPathOptions(renderCommand, render.path);
    renderCommand->add_flag("--no-images", render.noImages,
                            "With --path: print the statistics only, write no frames (else --out "
                            "FILE.png becomes FILE-0000.png, FILE-0001.png, ...)");

    ViewOptions view;
    CLI::App* viewCommand = app.add_subcommand(
        "view", "Fly through a scene (default: the built-in scene) in a window, tuning it live");
    viewCommand->add_option("scene", view.scene, "A .gltf or .glb file (omit for the default)");
    addCameraOptions(viewCommand, view.camera);
    viewCommand->add_option("--size", view.size, "The window's size WIDTHxHEIGHT at first")
        ->capture_default_str();
    addPortalOptions(viewCommand, view.portals);
    viewCommand
        ->add_option("--frames", view.frames, "Close after this many frames (0: when closed)")
        ->capture_default_str()
        ->check(CLI::Range(0, 1000000));
    viewCommand->add_option("--screenshot", view.screenshot,
                            "With --frames: write the last frame as seen in the window (PNG); "
                            "also where P writes");
    viewCommand->add_flag("--no-panel", view.noPanel, "Start with the panel hidden (H shows it)");
    viewCommand->add_flag("--no-vsync", view.noVsync, "Draw as fast as possible");
    viewCommand->add_option("--open", view.open,
                            "The panel's sections open at first, of cameras, settings, portals, "
                            "tree, images (the view tree, each portal's image)");
    viewCommand->add_option("--play", view.play,
                            "Fly this camera path first (a path file, or walkthrough)");
    viewCommand->add_option("--record", view.record,
                            "Where R writes the recorded camera path (default vitrum-path.txt)");
    viewCommand->footer(
        "Keys: WASD move, Q/E down/up, right mouse button held: look, wheel: speed, Shift: fast,\n"
        "1-9: the scene's cameras, P: screenshot, R: record a camera path (for vitrum bench "
        "path),\n"
        "H: panel, Esc: quit.\n");

    TraceOptions trace;
    CLI::App* traceCommand = app.add_subcommand(
        "trace", "Ray-trace a scene (default: the built-in scene) to PNG: the reference image");
    traceCommand->add_option("scene", trace.scene, "A .gltf or .glb file (omit for the default)");
    addCameraOptions(traceCommand, trace.camera);
    traceCommand->add_option("--size", trace.size, "Image size WIDTHxHEIGHT in pixels")
        ->capture_default_str();
    traceCommand->add_option("--spp", trace.spp, "Rays a pixel (stratified; 1: its centre)")
        ->capture_default_str();
    traceCommand->add_option("--max-depth", trace.maxDepth, "Mirror and glass bounces, at most")
        ->capture_default_str();
    traceCommand->add_option("--fresnel", trace.fresnel,
                             "schlick, exact or none (default: the scene's extras.vitrum.fresnel)");
    traceCommand->add_option("--threads", trace.threads, "Worker threads, 0 for all cores")
        ->capture_default_str();
    traceCommand->add_option("--out", trace.out, "The PNG to write")->capture_default_str();
    traceCommand->add_option("--mask-out", trace.maskOut,
                             "Also write where mirrors and glass are seen (white) as a PNG");
    traceCommand->add_option("--points-out", trace.pointsOut,
                             "Also write the world point each pixel's centre ray ends on (PFM)");

    InfoOptions info;
    CLI::App* infoCommand =
        app.add_subcommand("info", "Describe a scene: cameras, meshes, materials, portals, cells");
    infoCommand->add_option("scene", info.scene, "A .gltf or .glb file (omit for the default)");
    infoCommand->add_flag("--gl", info.gl, "Print the OpenGL renderer and version instead");
    infoCommand->add_flag("--views", info.views,
                          "Print the view tree one frame would render (with --camera, --size)");
    addCameraOptions(infoCommand, info.camera);
    infoCommand->add_option("--size", info.size, "The frame size for --views")
        ->capture_default_str();
    addPortalOptions(infoCommand, info.portals);

    std::string exportPath;
    CLI::App* exportCommand = app.add_subcommand(
        "export-default", "Write the built-in default scene as a binary glTF file");
    exportCommand->add_option("file", exportPath, "The .glb file to write")->required();

    // Each benchmark keeps its own options, so that each shows its own defaults.
    BenchOptions table1, sceneBench, scaling;
    scaling.frames = 9;
    CLI::App* benchCommand = app.add_subcommand(
        "bench", "Time frames: the paper's Table 1, any scene, or the scaling series");
    benchCommand->require_subcommand(1);
    auto addTiming = [](CLI::App* command, BenchOptions& options) {
        command->add_option("--size", options.size, "Frame size WIDTHxHEIGHT")
            ->capture_default_str();
        command->add_option("--frames", options.frames, "Timed frames a configuration")
            ->capture_default_str();
        command->add_option("--warmup", options.warmup, "Untimed frames before them")
            ->capture_default_str();
        command->add_option("--json", options.json, "Also write every figure to this JSON file");
    };
    CLI::App* table1Command = benchCommand->add_subcommand(
        "table1", "The paper's Table 1: fps against 0 to 12 refraction portals, 256² and 128²");
    addTiming(table1Command, table1);
    table1Command->add_option("--trace-json", table1.traceJson,
                              "Write 3 profiled frames of the 12-portal, 256² configuration in "
                              "the Chrome trace format (Perfetto)");
    CLI::App* sceneBenchCommand =
        benchCommand->add_subcommand("scene", "Time any glTF scene from one of its cameras");
    sceneBenchCommand->add_option("scene", sceneBench.scene,
                                  "A .gltf or .glb file (omit for the default)");
    addCameraOptions(sceneBenchCommand, sceneBench.camera);
    addTiming(sceneBenchCommand, sceneBench);
    addPortalOptions(sceneBenchCommand, sceneBench.portals);
    sceneBenchCommand->add_option("--trace-json", sceneBench.traceJson,
                                  "Write 3 profiled frames in the Chrome trace format");
    BenchOptions pathBench;
    pathBench.path.path = "walkthrough";
    CLI::App* pathBenchCommand = benchCommand->add_subcommand(
        "path", "Time every frame along a camera path (default: the built-in walk-through)");
    pathBenchCommand->add_option("scene", pathBench.scene,
                                 "A .gltf or .glb file (omit for the default)");
    addCameraOptions(pathBenchCommand, pathBench.camera);
    addPathOptions(pathBenchCommand, pathBench.path);
    pathBenchCommand->add_option("--size", pathBench.size, "Frame size WIDTHxHEIGHT")
        ->capture_default_str();
    pathBenchCommand->add_option("--warmup", pathBench.warmup, "Untimed frames before the path")
        ->capture_default_str();
    pathBenchCommand->add_option("--json", pathBench.json,
                                 "Also write every frame's figures to this JSON file");
    addPortalOptions(pathBenchCommand, pathBench.portals);
    SoakOptions soak;
    CLI::App* soakCommand = benchCommand->add_subcommand(
        "soak", "Load, draw along an orbit and unload scenes in turn for thousands of frames: "
                "resident memory, GL objects and errors along the way");
    soakCommand->add_option("scenes", soak.scenes,
                            "The .gltf or .glb files to visit in turn; default for the built-in "
                            "scene (the default)");
    soakCommand->add_option("--size", soak.size, "Frame size WIDTHxHEIGHT")->capture_default_str();
    soakCommand->add_option("--frames", soak.frames, "Frames in all")->capture_default_str();
    soakCommand
        ->add_option("--frames-per-visit", soak.framesPerVisit,
                     "Frames a scene is drawn between its loading and unloading")
        ->capture_default_str();
    soakCommand->add_option("--sample-every", soak.sampleEvery, "Frames between samples")
        ->capture_default_str();
    soakCommand->add_option("--cache-mib", soak.cacheMiB, "Image cache memory (small: it evicts)")
        ->capture_default_str();
    soakCommand->add_option("--csv", soak.csv,
                            "Write the curve: frame, resident MiB, GL objects live, cache MiB, "
                            "hits, evictions, visit");
    CLI::App* scalingCommand = benchCommand->add_subcommand(
        "scaling", "Cost against triangles, portals, depth, portal resolution and frame size");
    addTiming(scalingCommand, scaling);
    scalingCommand
        ->add_option("--axis", scaling.axis, "all, triangles, portals, depth, resolution or size")
        ->capture_default_str();
    scalingCommand->add_option("--out-dir", scaling.outDir, "Where each series' .dat file goes")
        ->capture_default_str();

    CompareOptions compare;
    CLI::App* compareCommand = app.add_subcommand(
        "compare", "Compare image B against image A: PSNR, SSIM, absolute errors, heat map");
    compareCommand->add_option("A", compare.a, "The reference PNG")->required();
    compareCommand->add_option("B", compare.b, "The PNG measured against it")->required();
    compareCommand->add_option("--mask", compare.mask,
                               "A PNG of the same size: also measure where its red is >= 128");
    compareCommand->add_option("--diff", compare.diff,
                               "Write a heat map PNG of max |A - B| (black 0 to yellow 64 codes)");
    compareCommand->add_flag("--json", compare.json, "Print one JSON object instead of a table");
    compareCommand
        ->add_option("--points", compare.points,
                     "DRAWN TRUTH: also the geometric error (px) of drawn points against true ones")
        ->expected(2)
        ->type_name("PFM");
    compareCommand
        ->add_option("--search", compare.search, "Search radius of --points in pixels, 1 to 64")
        ->capture_default_str();
    compareCommand->footer(
        "JSON keys: a, b, width, height; whole and (with --mask) masked: pixels, mse, psnr,\n"
        "ssim, ssimPixels, meanAbsError, maxAbsError (8-bit codes); mask, diff (file names);\n"
        "points (with --points): drawn, truth, searchRadius, measured, unmatched, missing, mean,\n"
        "p95, max (pixels). Undefined values (an infinite PSNR, nothing to measure) are null.\n");

    // CLI11's errors in vitrum's one-line form and exit code; help is printed as CLI11 does.
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& error) {
        if (error.get_exit_code() == 0)
            return app.exit(error);
        // A first word that names no command: say so, with the commands there are.
        if (argc > 1 && argv[1][0] != '-' && app.get_subcommands().empty()) {
            std::string names;
            for (const CLI::App* command :
                 app.get_subcommands([](const CLI::App*) { return true; }))
                names += (names.empty() ? "" : ", ") + command->get_name();
            return fail(std::string("'") + argv[1] + "' is not a command; the commands are " +
                        names + " (vitrum COMMAND --help for one)");
        }
        return fail(commandLineError(error.what()));
    }
    if (vitrum::Status limits = setLoadLimits(maxImageMiB, maxGeometryMiB); !limits)
        return fail(limits.error().message);
    if (table1Command->parsed())
        return runBenchTable1(table1);
    if (sceneBenchCommand->parsed())
        return runBenchScene(sceneBench);
    if (scalingCommand->parsed())
        return runBenchScaling(scaling);
    if (pathBenchCommand->parsed())
        return runBenchPath(pathBench);
    if (soakCommand->parsed())
        return runBenchSoak(soak);
    if (compareCommand->parsed())
        return runCompare(compare);
    if (renderCommand->parsed())
        return runRender(render);
    if (viewCommand->parsed())
        return runView(view);
    if (traceCommand->parsed())
        return runTrace(trace);
    if (infoCommand->parsed())
        return runInfo(info);
    return runExportDefault(exportPath);
}
