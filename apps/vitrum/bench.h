// `vitrum bench`: the paper's Table 1, any scene timed the same way, and the scaling series.
// Every frame is finished on the GPU (glFinish) before it is timed; statistics are over many
// frames after a warm-up. Benchmarks never run in the test suite.
#pragma once

#include "commands.h"

#include <string>
#include <vector>

namespace vitrum::app {

struct BenchOptions {
    std::string scene; // `bench scene`: the glTF file
    CameraOptions camera;
    std::string size = "1280x720";
    PortalOptions portals;
    int frames = 30;          // timed frames a configuration
    int warmup = 5;           // untimed frames before them
    std::string json;         // write every figure to this file, or empty
    std::string traceJson;    // write a few profiled frames in the Chrome trace format, or empty
    std::string axis = "all"; // `bench scaling`: which series
    std::string outDir = "bench/results"; // `bench scaling`: where the chart data goes
    PathOptions path;                     // `bench path`: the camera path
};

int runBenchTable1(const BenchOptions& options);
int runBenchScene(const BenchOptions& options);
int runBenchScaling(const BenchOptions& options);
int runBenchPath(const BenchOptions& options);

// `vitrum bench soak`: scenes loaded, drawn along an orbit and unloaded in turn for thousands
// of frames, with the image cache filling and evicting; resident memory and vitrum's GL
// objects sampled along the way.
struct SoakOptions {
    std::vector<std::string> scenes; // files; "default" (or none at all) for the built-in scene
    std::string size = "320x180";
    int frames = 3000;         // in all
    int framesPerVisit = 250;  // a scene is loaded, drawn this many frames, and unloaded
    int sampleEvery = 10;      // frames between samples of the curve
    double cacheMiB = 4.0;     // small, so that the cache evicts
    std::string csv;           // the curve, or empty
};
int runBenchSoak(const SoakOptions& options);

} // namespace vitrum::app
