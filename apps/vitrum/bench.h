// `vitrum bench`: the paper's Table 1, any scene timed the same way, and the scaling series.
// Every frame is finished on the GPU (glFinish) before it is timed; statistics are over many
// frames after a warm-up. Benchmarks never run in the test suite.
#pragma once

#include "commands.h"

#include <string>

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

} // namespace vitrum::app
