#include "bench.h"

#include "scenes.h"
#include "vitrum/context.h"
#include "vitrum/gl_objects.h"
#include "vitrum/log.h"
#include "vitrum/renderer.h"

#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <numbers>
#include <thread>

#include <unistd.h>

namespace vitrum::app {
namespace {

using Clock = std::chrono::steady_clock;
using nlohmann::json;

double millisecondsSince(Clock::time_point start) {
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// Median and spread of frame times, milliseconds.
struct Spread {
    double median = 0.0, p10 = 0.0, p90 = 0.0, min = 0.0, max = 0.0;
};

Spread spreadOf(std::vector<double> values) {
    std::sort(values.begin(), values.end());
    auto quantile = [&](double q) {
        return values[static_cast<size_t>(std::lround(q * static_cast<double>(values.size() - 1)))];
    };
    return {median(values), quantile(0.1), quantile(0.9), values.front(), values.back()};
}

json toJson(const Spread& s) {
    return {{"median", s.median}, {"p10", s.p10}, {"p90", s.p90}, {"min", s.min}, {"max", s.max}};
}

// Where one profiled frame's time went, milliseconds. CPU: planning, submitting the views'
// commands, waiting in glFinish, reading the frame back. GPU (timestamps): the views' geometry
// (the root's apart) and the composition (every view's portals drawn with their images).
struct Breakdown {
    double plan = 0.0, submit = 0.0, finishWait = 0.0, readBack = 0.0;
    double clear = 0.0, composition = 0.0, rootGeometry = 0.0, viewGeometry = 0.0;
    double portalViews = 0.0, root = 0.0; // whole views, GPU
    double gpuFrame = 0.0;
};

json toJson(const Breakdown& b) {
    return {{"plan_ms", b.plan},
            {"submit_ms", b.submit},
            {"finish_wait_ms", b.finishWait},
            {"read_back_ms", b.readBack},
            {"gpu_portal_views_ms", b.portalViews},
            {"gpu_root_view_ms", b.root},
            {"gpu_clear_ms", b.clear},
            {"gpu_root_geometry_ms", b.rootGeometry},
            {"gpu_view_geometry_ms", b.viewGeometry},
            {"gpu_composition_ms", b.composition},
            {"gpu_frame_ms", b.gpuFrame}};
}

// Chrome trace events ("ph": "X" complete events, microseconds), one track for the CPU and one
// for the GPU; Perfetto and chrome://tracing read the file.
class Trace {
public:
    void add(const std::string& name, int track, double beginMs, double endMs) {
        events_.push_back({{"name", name},
                           {"ph", "X"},
                           {"pid", 1},
                           {"tid", track},
                           {"ts", beginMs * 1000.0},
                           {"dur", std::max(0.0, endMs - beginMs) * 1000.0}});
    }
    Status write(const std::string& path) const {
        json events = json::array();
        for (const auto& [track, name] : {std::pair{kCpu, "CPU"}, std::pair{kGpu, "GPU"}})
            events.push_back({{"name", "thread_name"},
                              {"ph", "M"},
                              {"pid", 1},
                              {"tid", track},
                              {"args", {{"name", name}}}});
        for (const json& e : events_)
            events.push_back(e);
        const std::string text = json{{"traceEvents", events}, {"displayTimeUnit", "ms"}}.dump(1);
        return writeFileAtomically(
            path, std::span(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()));
    }
    static constexpr int kCpu = 1, kGpu = 2;

private:
    std::vector<json> events_;
};

struct Machine {
    std::string cpu, glRenderer, glVersion;
    unsigned cores = 0;
};

Machine describeMachine(const Context& context) {
    Machine machine;
    std::ifstream cpuinfo("/proc/cpuinfo");
    for (std::string line; std::getline(cpuinfo, line);)
        if (line.rfind("model name", 0) == 0 && line.find(':') != std::string::npos) {
            machine.cpu = line.substr(line.find(':') + 2);
            break;
        }
    machine.cores = std::thread::hardware_concurrency();
    machine.glRenderer = context.info().renderer;
    machine.glVersion = context.info().version;
    return machine;
}

json toJson(const Machine& m) {
    return {{"cpu", m.cpu},
            {"cores", m.cores},
            {"gl_renderer", m.glRenderer},
            {"gl_version", m.glVersion}};
}

void printMachine(const Machine& m) {
    std::printf("machine: %s, %u cores; GL: %s, %s\n", m.cpu.c_str(), m.cores, m.glRenderer.c_str(),
                m.glVersion.c_str());
}

// One line of progress on a terminal, rewritten in place; nothing when stderr is a file. An
// empty `what` clears the line.
void showProgress(const std::string& what) {
    if (!isatty(STDERR_FILENO))
        return;
    std::fprintf(stderr, "\r\033[Kbench %s", what.c_str());
    if (what.empty())
        std::fprintf(stderr, "\r");
    std::fflush(stderr);
}

// One configuration: a scene, a camera and settings with their own renderer; its frame times,
// the cost model's parts (each view drawn alone) and profiled frames.
class Bench {
public:
    Bench(const Scene& scene, const Camera& camera, const RenderSettings& settings)
        : scene_(scene), camera_(camera), settings_(settings) {}

    Status create() {
        Result<std::unique_ptr<Renderer>> renderer = Renderer::create(scene_);
        if (!renderer)
            return renderer.error();
        renderer_ = std::move(renderer).value();
        return {};
    }

    // Renders `count` frames, each finished before the next; records their times if `timed`.
    Status renderFrames(int count, bool timed) {
        for (int i = 0; i < count; ++i) {
            const auto start = Clock::now();
            Result<FrameStats> stats = renderer_->renderFrame(camera_, settings_);
            if (!stats)
                return stats.error();
            renderer_->finish();
            if (timed)
                frameMs_.push_back(millisecondsSince(start));
            stats_ = *stats;
        }
        return {};
    }

    // One sample of each view drawn alone (the root first): kBatch draws finished together,
    // so that one glFinish's fixed cost is shared. The first call only warms the targets.
    Status sampleViewsAlone() {
        constexpr int kBatch = 4;
        const bool warming = aloneMs_.empty();
        aloneMs_.resize(stats_.views);
        for (size_t view = 0; view < stats_.views; ++view) {
            const auto start = Clock::now();
            for (int j = 0; j < kBatch; ++j)
                if (Status drawn =
                        renderer_->drawViewAlone(camera_, settings_, static_cast<int>(view));
                    !drawn)
                    return drawn;
            renderer_->finish();
            if (!warming)
                aloneMs_[view].push_back(millisecondsSince(start) / kBatch);
        }
        return {};
    }

    Spread frameSpread() const { return spreadOf(frameMs_); }
    // The median time of each view drawn alone.
    std::vector<double> viewsAlone() const {
        std::vector<double> medians;
        for (const std::vector<double>& samples : aloneMs_)
            medians.push_back(samples.empty() ? 0.0 : median(samples));
        return medians;
    }
    double idealMs() const {
        double sum = 0.0;
        for (double v : viewsAlone())
            sum += v;
        return sum;
    }

    // One frame with GPU timestamps and CPU timers; its events go to `trace` (if any), shifted
    // by `traceOffsetMs`.
    Result<Breakdown> profileFrame(Trace* trace, double traceOffsetMs) {
        RenderSettings profiled = settings_;
        profiled.profile = true;
        const auto start = Clock::now();
        Result<FrameStats> stats = renderer_->renderFrame(camera_, profiled);
        if (!stats)
            return stats.error();
        const double submitted = millisecondsSince(start);
        renderer_->finish();
        const double finished = millisecondsSince(start);
        (void)renderer_->readFrame();
        const double readBack = millisecondsSince(start);
        const FrameProfile profile = renderer_->lastProfile();

        Breakdown b;
        b.plan = profile.planMilliseconds;
        b.submit = submitted - profile.planMilliseconds;
        b.finishWait = finished - submitted;
        b.readBack = readBack - finished;
        double gpuBegin = 1e300, gpuEnd = -1e300;
        for (const ViewProfile& v : profile.views) {
            b.clear += v.gpuCleared - v.gpuBegin;
            b.composition += v.gpuPortalsEnd - v.gpuCleared;
            (v.view == 0 ? b.rootGeometry : b.viewGeometry) += v.gpuEnd - v.gpuPortalsEnd;
            (v.view == 0 ? b.root : b.portalViews) += v.gpuEnd - v.gpuBegin;
            gpuBegin = std::min(gpuBegin, v.gpuBegin);
            gpuEnd = std::max(gpuEnd, v.gpuEnd);
        }
        b.gpuFrame = profile.views.empty() ? 0.0 : gpuEnd - gpuBegin;
        if (trace) {
            const double t = traceOffsetMs;
            trace->add("plan", Trace::kCpu, t, t + profile.planMilliseconds);
            for (const ViewProfile& v : profile.views) {
                trace->add("submit " + v.label, Trace::kCpu, t + v.cpuBegin, t + v.cpuEnd);
                trace->add(v.label + " clear", Trace::kGpu, t + v.gpuBegin, t + v.gpuCleared);
                trace->add(v.label + " composition", Trace::kGpu, t + v.gpuCleared,
                           t + v.gpuPortalsEnd);
                trace->add(v.label + " geometry", Trace::kGpu, t + v.gpuPortalsEnd, t + v.gpuEnd);
            }
            trace->add("glFinish", Trace::kCpu, t + submitted, t + finished);
            trace->add("read back", Trace::kCpu, t + finished, t + readBack);
        }
        return b;
    }

    const FrameStats& stats() const { return stats_; }

private:
    const Scene& scene_;
    Camera camera_;
    RenderSettings settings_;
    std::unique_ptr<Renderer> renderer_;
    FrameStats stats_;
    std::vector<double> frameMs_;
    std::vector<std::vector<double>> aloneMs_; // [view] samples
};

// Times every configuration in turn, a few frames a visit, until each has `frames` timed
// frames after `warmup` untimed ones; then, when `costModel`, the views alone the same way.
// Interleaved, a slow change in the machine's load falls on every configuration alike, so
// that their ratios hold even when their absolute times drift.
Status timeInterleaved(std::vector<std::unique_ptr<Bench>>& benches, int warmup, int frames,
                       bool costModel, const std::string& what) {
    constexpr int kFramesAVisit = 3;
    for (auto& bench : benches)
        if (Status done = bench->renderFrames(std::max(warmup, 1), false); !done)
            return done;
    for (int timed = 0; timed < frames; timed += kFramesAVisit) {
        showProgress(what + ": frame " + std::to_string(timed) + " of " + std::to_string(frames));
        for (auto& bench : benches)
            if (Status done = bench->renderFrames(std::min(kFramesAVisit, frames - timed), true);
                !done)
                return done;
    }
    if (costModel)
        for (int round = 0; round < 1 + std::max(3, frames / 4); ++round) {
            showProgress(what + ": views alone, round " + std::to_string(round));
            for (auto& bench : benches)
                if (Status done = bench->sampleViewsAlone(); !done)
                    return done;
        }
    showProgress("");
    return {};
}

// A few profiled frames of `bench` into a trace file.
Status writeTrace(Bench& bench, const std::string& path, int frames) {
    Trace trace;
    const auto start = Clock::now();
    for (int i = 0; i < frames; ++i)
        if (Result<Breakdown> b = bench.profileFrame(&trace, millisecondsSince(start)); !b)
            return b.error();
    return trace.write(path);
}

void printBreakdown(const char* what, const Breakdown& b) {
    std::printf("\nWhere the time of one frame goes (%s), ms:\n\n"
                "| CPU: plan | CPU: submit | CPU: wait in glFinish | CPU: read back | "
                "GPU: portal views | GPU: root view | GPU: frame |\n"
                "|---|---|---|---|---|---|---|\n"
                "| %.3f | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f |\n",
                what, b.plan, b.submit, b.finishWait, b.readBack, b.portalViews, b.root,
                b.gpuFrame);
    std::printf("GPU times are timestamps between views; within a view, the JSON and the trace "
                "split clears, composition and geometry (on llvmpipe, which runs a view's "
                "commands in bins, only the view's total is meaningful).\n");
}

Status writeJson(const std::string& path, const json& document) {
    const std::string text = document.dump(2) + "\n";
    return writeFileAtomically(
        path, std::span(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()));
}

Status checkCounts(const BenchOptions& options) {
    if (options.frames < 1 || options.frames > 100000)
        return Error{"--frames " + std::to_string(options.frames) + ": must be 1 to 100000"};
    if (options.warmup < 0 || options.warmup > 10000)
        return Error{"--warmup " + std::to_string(options.warmup) + ": must be 0 to 10000"};
    return {};
}

// The settings of the paper's experiment: one refraction image a pane (depth 1, no Fresnel
// reflection view), at `resolution`².
RenderSettings table1Settings(int width, int height, int resolution) {
    RenderSettings settings;
    settings.width = width;
    settings.height = height;
    settings.portalResolution = resolution;
    settings.maxDepth = 1;
    settings.fresnel = FresnelMode::None;
    return settings;
}

struct Table1Row {
    int portals = 0;
    int resolution = 0;
    Spread ms;
    size_t views = 0;
    double idealMs = 0.0;
};

// The paper's Table 1 (METHOD.md, Section 6): fps against refraction portals.
constexpr int kTable1Portals[] = {0, 1, 3, 6, 9, 12};
constexpr int kPaperFps256[] = {50, 49, 20, 16, 12, 3};
constexpr int kPaperFps128[] = {50, 49, 30, 24, 18, 4};

} // namespace

int runBenchTable1(const BenchOptions& options) {
    if (Status counts = checkCounts(options); !counts)
        return fail(counts.error().message);
    Result<std::pair<int, int>> size = frameSize(options.size);
    if (!size)
        return fail(size.error().message);
    Result<std::unique_ptr<Context>> context = createHeadlessContext();
    if (!context)
        return fail(context.error().message);
    const Machine machine = describeMachine(**context);
    std::printf("Table 1: the default room at %dx%d with N glass panes in view (one refraction "
                "portal each, depth 1, no Fresnel reflection view), median of %d frames after %d "
                "warm-up frames, each finished (glFinish) before it is timed\n",
                size->first, size->second, options.frames, options.warmup);
    printMachine(machine);

    std::vector<Table1Row> rows;
    json configurations = json::array();
    Breakdown breakdown12;
    std::vector<Scene> scenes;
    for (int portals : kTable1Portals)
        scenes.push_back(makePaneRoom(portals));
    std::vector<std::unique_ptr<Bench>> benches; // 256² for each count, then 128²
    for (int resolution : {256, 128})
        for (const Scene& scene : scenes) {
            benches.push_back(
                std::make_unique<Bench>(scene, *scene.findCamera("overview"),
                                        table1Settings(size->first, size->second, resolution)));
            if (Status created = benches.back()->create(); !created)
                return fail(created.error().message);
        }
    if (Status timed = timeInterleaved(benches, options.warmup, options.frames, true, "table1");
        !timed)
        return fail(timed.error().message);
    const size_t counts = std::size(kTable1Portals);
    for (size_t b = 0; b < benches.size(); ++b) {
        Bench& bench = *benches[b];
        const int portals = kTable1Portals[b % counts];
        const int resolution = b < counts ? 256 : 128;
        const Spread ms = bench.frameSpread();
        // The ideal: the frame without portals plus every portal's view drawn alone.
        const std::vector<double> alone = bench.viewsAlone();
        double ideal = benches[b < counts ? 0 : counts]->frameSpread().median;
        for (size_t v = 1; v < alone.size(); ++v)
            ideal += alone[v];
        Result<Breakdown> breakdown = bench.profileFrame(nullptr, 0.0);
        if (!breakdown)
            return fail(breakdown.error().message);
        if (portals == 12 && resolution == 256) {
            breakdown12 = *breakdown;
            if (!options.traceJson.empty())
                if (Status written = writeTrace(bench, options.traceJson, 3); !written)
                    return fail(written.error().message);
        }
        rows.push_back({portals, resolution, ms, bench.stats().views, ideal});
        configurations.push_back({{"portals", portals},
                                  {"portal_resolution", resolution},
                                  {"views", bench.stats().views},
                                  {"fps_median", 1000.0 / ms.median},
                                  {"ms", toJson(ms)},
                                  {"ideal_ms", ideal},
                                  {"measured_over_ideal", ms.median / ideal},
                                  {"view_alone_ms", alone},
                                  {"breakdown", toJson(*breakdown)}});
    }

    std::printf("\n| refraction portals | 256²: fps | 256²: ms (p10-p90) | 256²: measured ÷ "
                "ideal | 128²: fps | 128²: ms (p10-p90) | 128²: measured ÷ ideal | paper, 256²: "
                "fps | paper, 128²: fps |\n|---|---|---|---|---|---|---|---|---|\n");
    const size_t n = std::size(kTable1Portals);
    for (size_t i = 0; i < n; ++i) {
        const Table1Row& a = rows[i];
        const Table1Row& b = rows[n + i];
        std::printf("| %d | %.1f | %.1f (%.1f-%.1f) | %.2f | %.1f | %.1f (%.1f-%.1f) | %.2f | %d | "
                    "%d |\n",
                    a.portals, 1000.0 / a.ms.median, a.ms.median, a.ms.p10, a.ms.p90,
                    a.ms.median / a.idealMs, 1000.0 / b.ms.median, b.ms.median, b.ms.p10, b.ms.p90,
                    b.ms.median / b.idealMs, kPaperFps256[i], kPaperFps128[i]);
    }
    const double ratio256 = rows[0].ms.median / rows[n - 1].ms.median;
    const double ratio128 = rows[n].ms.median / rows[2 * n - 1].ms.median;
    double worst = 0.0;
    for (const Table1Row& row : rows)
        worst = std::max(worst, row.ms.median / row.idealMs);
    std::printf("\nfps with 12 portals ÷ fps with none: %.2f at 256², %.2f at 128² (aim >= 0.6; "
                "the paper: %.2f and %.2f)\n",
                ratio256, ratio128, 3.0 / 50.0, 4.0 / 50.0);
    std::printf("measured ÷ ideal, worst configuration: %.2f (aim <= 1.1); ideal = the frame "
                "without portals + each portal's view drawn alone at its resolution\n",
                worst);
    printBreakdown("12 portals at 256²", breakdown12);

    if (!options.json.empty()) {
        const json document = {{"benchmark", "table1"},
                               {"machine", toJson(machine)},
                               {"size", {size->first, size->second}},
                               {"frames", options.frames},
                               {"warmup", options.warmup},
                               {"configurations", configurations},
                               {"paper_fps_256", kPaperFps256},
                               {"paper_fps_128", kPaperFps128},
                               {"fps_ratio_12_over_0", {{"256", ratio256}, {"128", ratio128}}},
                               {"worst_measured_over_ideal", worst}};
        if (Status written = writeJson(options.json, document); !written)
            return fail(written.error().message);
    }
    return 0;
}

int runBenchScene(const BenchOptions& options) {
    if (Status counts = checkCounts(options); !counts)
        return fail(counts.error().message);
    Result<RenderSettings> settings = renderSettings(options.size, options.portals);
    if (!settings)
        return fail(settings.error().message);
    // The benches make their own renderers.
    Result<std::unique_ptr<DrawingSession>> session =
        openSession(options.scene, options.camera, false);
    if (!session)
        return fail(session.error().message);
    const Scene* scene = &(*session)->scene;
    const Camera* camera = &(*session)->camera;
    const Machine machine = describeMachine(*(*session)->context);

    std::vector<std::unique_ptr<Bench>> benches;
    benches.push_back(std::make_unique<Bench>(*scene, *camera, *settings));
    Bench& bench = *benches.front();
    if (Status created = bench.create(); !created)
        return fail(created.error().message);
    if (Status timed = timeInterleaved(benches, options.warmup, options.frames, true, "scene");
        !timed)
        return fail(timed.error().message);
    const Spread ms = bench.frameSpread();
    const std::vector<double> alone = bench.viewsAlone();
    const double ideal = bench.idealMs();
    Result<Breakdown> breakdown = bench.profileFrame(nullptr, 0.0);
    if (!breakdown)
        return fail(breakdown.error().message);
    if (!options.traceJson.empty())
        if (Status written = writeTrace(bench, options.traceJson, 3); !written)
            return fail(written.error().message);

    std::printf("bench %s, camera '%s', %dx%d, %s, median of %d frames after %d warm-up "
                "frames\n",
                scene->source.c_str(), camera->name.c_str(), settings->width, settings->height,
                describePortalImages(*settings, bench.stats()).c_str(), options.frames,
                options.warmup);
    printMachine(machine);
    std::printf("\n| views | triangles drawn | fps | ms per frame (p10-p90, min-max) | ideal ms "
                "| measured ÷ ideal |\n|---|---|---|---|---|---|\n"
                "| %zu | %zu | %.1f | %.2f (%.2f-%.2f, %.2f-%.2f) | %.2f | %.2f |\n",
                bench.stats().views, bench.stats().trianglesDrawn, 1000.0 / ms.median, ms.median,
                ms.p10, ms.p90, ms.min, ms.max, ideal, ms.median / ideal);
    std::printf("ideal = every view drawn alone at its resolution (the root with its portals "
                "but no portal images)\n");
    printBreakdown("this scene", *breakdown);

    if (!options.json.empty()) {
        const json document = {{"benchmark", "scene"},
                               {"scene", scene->source},
                               {"camera", camera->name},
                               {"machine", toJson(machine)},
                               {"size", {settings->width, settings->height}},
                               {"portal_resolution", settings->portalResolution
                                                         ? json(*settings->portalResolution)
                                                         : json("adaptive")},
                               {"portal_pixels", bench.stats().portalPixels},
                               {"frames", options.frames},
                               {"warmup", options.warmup},
                               {"views", bench.stats().views},
                               {"triangles_drawn", bench.stats().trianglesDrawn},
                               {"fps_median", 1000.0 / ms.median},
                               {"ms", toJson(ms)},
                               {"ideal_ms", ideal},
                               {"measured_over_ideal", ms.median / ideal},
                               {"view_alone_ms", alone},
                               {"breakdown", toJson(*breakdown)}};
        if (Status written = writeJson(options.json, document); !written)
            return fail(written.error().message);
    }
    return 0;
}

namespace {

// One scaling series: a table on stdout and `NAME.dat` (whitespace columns, for gnuplot).
struct Series {
    std::string name, title, columns; // columns: header of the .dat and Markdown table
    std::vector<std::vector<double>> rows;
};

Status writeSeries(const Series& series, const std::filesystem::path& dir) {
    std::string dat = "# " + series.title + "\n# " + series.columns + "\n";
    std::string header = series.columns, rule = "|---|";
    for (size_t at = header.find(' '); at != std::string::npos; at = header.find(' ', at + 3)) {
        header.replace(at, 1, " | ");
        rule += "---|";
    }
    std::printf("\n%s\n\n| %s |\n%s\n", series.title.c_str(), header.c_str(), rule.c_str());
    for (const std::vector<double>& row : series.rows) {
        std::printf("|");
        for (double v : row) {
            char cell[32];
            std::snprintf(cell, sizeof cell, v == std::floor(v) && v < 1e7 ? "%.0f" : "%.2f", v);
            std::printf(" %s |", cell);
            dat += std::string(cell) + " ";
        }
        std::printf("\n");
        dat += "\n";
    }
    return writeFileAtomically(
        dir / (series.name + ".dat"),
        std::span(reinterpret_cast<const std::uint8_t*>(dat.data()), dat.size()));
}

} // namespace

int runBenchScaling(const BenchOptions& options) {
    if (Status counts = checkCounts(options); !counts)
        return fail(counts.error().message);
    const std::vector<std::string> axes = {"triangles", "portals", "depth", "resolution", "size"};
    if (options.axis != "all" && std::find(axes.begin(), axes.end(), options.axis) == axes.end())
        return fail("--axis '" + options.axis +
                    "': expected all, triangles, portals, depth, resolution or size");
    Result<std::pair<int, int>> size = frameSize(options.size);
    if (!size)
        return fail(size.error().message);
    std::error_code error;
    std::filesystem::create_directories(options.outDir, error);
    if (error)
        return fail(options.outDir + ": cannot create the folder (" + error.message() + ")");
    Result<std::unique_ptr<Context>> context = createHeadlessContext();
    if (!context)
        return fail(context.error().message);
    const Machine machine = describeMachine(**context);
    std::printf("Scaling: median ms per frame of %d frames after %d warm-up frames; panes as in "
                "`bench table1` (depth 1, no Fresnel reflection view)\n",
                options.frames, options.warmup);
    printMachine(machine);

    // The median frame time of one configuration; the cost model's ratio when asked.
    struct Point {
        double ms = 0.0, overIdeal = 0.0;
        size_t views = 0, triangles = 0;
    };
    // Configurations of one series, timed interleaved; their scenes outlive their renderers.
    struct Config {
        const Scene* scene;
        Camera camera;
        RenderSettings settings;
    };
    auto measureAll = [&](const std::vector<Config>& configs, bool costModel,
                          const std::string& what) -> Result<std::vector<Point>> {
        std::vector<std::unique_ptr<Bench>> benches;
        for (const Config& c : configs) {
            benches.push_back(std::make_unique<Bench>(*c.scene, c.camera, c.settings));
            if (Status created = benches.back()->create(); !created)
                return created.error();
        }
        if (Status timed = timeInterleaved(benches, options.warmup, options.frames, costModel,
                                           "scaling: " + what);
            !timed)
            return timed.error();
        std::vector<Point> points;
        for (size_t i = 0; i < benches.size(); ++i) {
            const double ms = benches[i]->frameSpread().median;
            points.push_back({ms, costModel ? ms / benches[i]->idealMs() : 0.0,
                              benches[i]->stats().views, configs[i].scene->triangleCount()});
        }
        return points;
    };
    auto wanted = [&](const char* axis) { return options.axis == "all" || options.axis == axis; };
    json document = {{"benchmark", "scaling"}, {"machine", toJson(machine)}};
    std::vector<Series> done;
    const RenderSettings base = table1Settings(size->first, size->second, 256);

    if (wanted("triangles")) {
        // For each count, the room without portals and with six panes.
        std::vector<Scene> scenes;
        for (int extra : {0, 10000, 100000, 1000000}) {
            scenes.push_back(makePaneRoom(0, extra));
            scenes.push_back(makePaneRoom(6, extra));
        }
        std::vector<Config> configs;
        for (const Scene& scene : scenes)
            configs.push_back({&scene, *scene.findCamera("overview"), base});
        Result<std::vector<Point>> p = measureAll(configs, false, "triangles");
        if (!p)
            return fail(p.error().message);
        Series s{"triangles",
                 "Cost against scene triangles (a sphere behind the panes)",
                 "triangles 0-panes-ms 6-panes-ms",
                 {}};
        for (size_t i = 0; i < p->size(); i += 2)
            s.rows.push_back(
                {static_cast<double>((*p)[i + 1].triangles), (*p)[i].ms, (*p)[i + 1].ms});
        done.push_back(s);
    }
    if (wanted("portals")) {
        const std::vector<int> counts = {0, 1, 2, 4, 8, 16, 32, 64};
        std::vector<Scene> scenes;
        for (int panes : counts)
            scenes.push_back(makePaneRoom(panes));
        std::vector<Config> configs;
        for (const Scene& scene : scenes)
            configs.push_back({&scene, *scene.findCamera("overview"), base});
        Result<std::vector<Point>> p = measureAll(configs, true, "portals");
        if (!p)
            return fail(p.error().message);
        Series s{"portals",
                 "Cost against portal count (panes at 256²)",
                 "portals views ms measured/ideal",
                 {}};
        for (size_t i = 0; i < counts.size(); ++i)
            s.rows.push_back({static_cast<double>(counts[i]), static_cast<double>((*p)[i].views),
                              (*p)[i].ms, (*p)[i].overIdeal});
        done.push_back(s);
    }
    if (wanted("depth")) {
        const Scene scene = makeFacingMirrorsRoom();
        std::vector<Config> configs;
        for (int depth = 0; depth <= 8; ++depth) {
            RenderSettings settings = base;
            settings.fresnel.reset();
            settings.maxDepth = depth;
            configs.push_back({&scene, facingMirrorsCamera(), settings});
        }
        Result<std::vector<Point>> p = measureAll(configs, false, "depth");
        if (!p)
            return fail(p.error().message);
        Series s{"depth",
                 "Cost against recursion depth (two facing mirrors, 256² views)",
                 "depth views ms",
                 {}};
        for (size_t depth = 0; depth < p->size(); ++depth)
            s.rows.push_back({static_cast<double>(depth), static_cast<double>((*p)[depth].views),
                              (*p)[depth].ms});
        done.push_back(s);
    }
    if (wanted("resolution")) {
        const std::vector<int> resolutions = {32, 64, 128, 256, 512, 1024};
        const Scene scene = makePaneRoom(12);
        std::vector<Config> configs;
        for (int resolution : resolutions) {
            RenderSettings settings = base;
            settings.portalResolution = resolution;
            configs.push_back({&scene, *scene.findCamera("overview"), settings});
        }
        Result<std::vector<Point>> p = measureAll(configs, true, "resolution");
        if (!p)
            return fail(p.error().message);
        Series s{"resolution",
                 "Cost against portal resolution (12 panes)",
                 "resolution ms measured/ideal",
                 {}};
        for (size_t i = 0; i < resolutions.size(); ++i)
            s.rows.push_back({static_cast<double>(resolutions[i]), (*p)[i].ms, (*p)[i].overIdeal});
        done.push_back(s);
    }
    if (wanted("size")) {
        const std::vector<int> heights = {180, 360, 720, 1080, 1440};
        const Scene none = makePaneRoom(0), twelve = makePaneRoom(12);
        std::vector<Config> configs;
        for (int height : heights) {
            RenderSettings settings = base;
            settings.width = height * 16 / 9;
            settings.height = height;
            configs.push_back({&none, *none.findCamera("overview"), settings});
            configs.push_back({&twelve, *twelve.findCamera("overview"), settings});
        }
        Result<std::vector<Point>> p = measureAll(configs, false, "size");
        if (!p)
            return fail(p.error().message);
        Series s{"size",
                 "Cost against frame size (0 and 12 panes at 256²)",
                 "height 0-panes-ms 12-panes-ms",
                 {}};
        for (size_t i = 0; i < heights.size(); ++i)
            s.rows.push_back({static_cast<double>(heights[i]), (*p)[2 * i].ms, (*p)[2 * i + 1].ms});
        done.push_back(s);
    }
    for (const Series& s : done) {
        if (Status written = writeSeries(s, options.outDir); !written)
            return fail(written.error().message);
        document[s.name] = {{"title", s.title}, {"columns", s.columns}, {"rows", s.rows}};
    }
    if (!options.json.empty())
        if (Status written = writeJson(options.json, document); !written)
            return fail(written.error().message);
    return 0;
}

} // namespace vitrum::app

namespace vitrum::app {

int runBenchPath(const BenchOptions& options) {
    if (options.warmup < 0 || options.warmup > 1000)
        return fail("--warmup " + std::to_string(options.warmup) + ": must be 0 to 1000");
    Result<RenderSettings> settings = renderSettings(options.size, options.portals);
    if (!settings)
        return fail(settings.error().message);
    // The path is read (and refused) before GL is touched.
    std::optional<PathFrames> frames;
    Result<std::unique_ptr<DrawingSession>> session = openSession(
        options.scene, options.camera, true, [&](const Scene& scene, const Camera& lens) -> Status {
            Result<PathFrames> opened = openPath(options.path, scene, lens);
            if (!opened)
                return opened.error();
            frames = std::move(opened).value();
            return {};
        });
    if (!session)
        return fail(session.error().message);
    const Scene* scene = &(*session)->scene;
    const Machine machine = describeMachine(*(*session)->context);
    const std::unique_ptr<Renderer>& renderer = (*session)->renderer;

    // The first frames again and again first: programs compiled, targets made.
    for (int i = 0; i < options.warmup; ++i) {
        const double t = frames->times[static_cast<size_t>(i) % frames->times.size()];
        if (Result<FrameStats> drawn =
                renderer->renderFrame(cameraOnPath(frames->path, frames->lens, t), *settings);
            !drawn)
            return fail(drawn.error().message);
        renderer->finish();
    }
    std::vector<double> ms, views, pixels, plan;
    std::size_t hits = 0, misses = 0, evictions = 0, fallbacks = 0;
    double cacheMiB = 0.0;
    json perFrame = json::array();
    for (size_t i = 0; i < frames->times.size(); ++i) {
        showProgress("path: frame " + std::to_string(i + 1) + " of " +
                     std::to_string(frames->times.size()));
        const Camera camera = cameraOnPath(frames->path, frames->lens, frames->times[i]);
        RenderSettings atTime = *settings;
        atTime.time = frames->times[i]; // fades follow the path's clock
        const auto start = Clock::now();
        Result<FrameStats> drawn = renderer->renderFrame(camera, atTime);
        if (!drawn)
            return fail(drawn.error().message);
        renderer->finish();
        ms.push_back(millisecondsSince(start));
        views.push_back(static_cast<double>(drawn->views));
        pixels.push_back(static_cast<double>(drawn->portalPixels));
        plan.push_back(drawn->planMilliseconds);
        hits += drawn->cacheHits;
        misses += drawn->cacheMisses;
        evictions += drawn->cacheEvictions;
        fallbacks += drawn->cacheFallbacks;
        cacheMiB = std::max(cacheMiB, drawn->cacheMiB);
        perFrame.push_back({{"time_s", frames->times[i]},
                            {"ms", ms.back()},
                            {"views", drawn->views},
                            {"portal_pixels", drawn->portalPixels},
                            {"plan_ms", drawn->planMilliseconds},
                            {"cache_hits", drawn->cacheHits},
                            {"cache_misses", drawn->cacheMisses},
                            {"cache_mib", drawn->cacheMiB}});
    }
    showProgress("");
    const Spread frame = spreadOf(ms);
    std::printf("bench path %s along %s, %.2f s at %s fps (%zu frames), %dx%d, after %d warm-up "
                "frames\n",
                scene->source.c_str(), frames->path.source.c_str(), frames->path.duration(),
                formatNumber(options.path.fps).c_str(), frames->times.size(), settings->width,
                settings->height, options.warmup);
    printMachine(machine);
    std::printf("\n| frames | ms median | ms p95 | ms max | fps at the median | views median (max) "
                "| portal Mpx median (max) | plan ms median |\n|---|---|---|---|---|---|---|---|\n"
                "| %zu | %.2f | %.2f | %.2f | %.1f | %.0f (%.0f) | %.3f (%.3f) | %.3f |\n",
                frames->times.size(), frame.median, percentile(ms, 0.95), frame.max,
                1000.0 / frame.median, median(views), spreadOf(views).max, median(pixels) * 1e-6,
                spreadOf(pixels).max * 1e-6, median(plan));
    if (settings->cache || settings->cutFallback == RenderSettings::CutFallback::LatestImage)
        std::printf("image cache: %zu hits, %zu misses, %zu evictions, %zu cut paths shown "
                    "their latest image; at most %.1f MiB kept\n",
                    hits, misses, evictions, fallbacks, cacheMiB);
    else
        std::printf("image cache off (--cache): every frame draws every view\n");
    std::printf("each frame rendered and finished (glFinish) before the next\n");
    if (!options.json.empty()) {
        const json document = {{"benchmark", "path"},
                               {"scene", scene->source},
                               {"path", frames->path.source},
                               {"fps", options.path.fps},
                               {"machine", toJson(machine)},
                               {"size", {settings->width, settings->height}},
                               {"ms", toJson(frame)},
                               {"ms_p95", percentile(ms, 0.95)},
                               {"cache", settings->cache},
                               {"cache_hits", hits},
                               {"cache_misses", misses},
                               {"cache_evictions", evictions},
                               {"cache_fallbacks", fallbacks},
                               {"cache_mib_max", cacheMiB},
                               {"frames", perFrame}};
        const std::string text = document.dump(1);
        if (Status written = writeFileAtomically(
                options.json,
                std::span(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()));
            !written)
            return fail(written.error().message);
    }
    return 0;
}

} // namespace vitrum::app

namespace vitrum::app {
namespace {

// Resident memory of this process, MiB (/proc/self/statm's second field, in pages).
double residentMiB() {
    std::ifstream statm("/proc/self/statm");
    long pages = 0, resident = 0;
    statm >> pages >> resident;
    return static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) /
           (1024.0 * 1024.0);
}

// An orbit inside the scene's bounds: one turn a visit around the middle at 0.6 of the
// smaller half-width, the eye rising and falling, so that mirrors and glass come into view
// and leave it.
Camera orbitCamera(const Scene& scene, double turn) {
    const Bounds bounds = scene.bounds();
    const glm::vec3 middle = 0.5f * (bounds.min + bounds.max);
    const glm::vec3 half = 0.5f * (bounds.max - bounds.min);
    const float radius = 0.6f * std::max(0.1f, std::min(half.x, half.z));
    const auto angle = static_cast<float>(2.0 * std::numbers::pi * turn);
    const glm::vec3 eye = middle + glm::vec3(radius * std::cos(angle),
                                             0.25f * half.y * std::sin(2.0f * angle),
                                             radius * std::sin(angle));
    const glm::vec3 target = middle + glm::vec3(0.0f, -0.1f * half.y, 0.0f);
    Camera camera;
    camera.name = "orbit";
    camera.world = glm::inverse(glm::lookAt(eye, target, glm::vec3(0.0f, 1.0f, 0.0f)));
    camera.yfov = 1.0f;
    return camera;
}

} // namespace

int runBenchSoak(const SoakOptions& options) {
    if (options.frames < 1 || options.frames > 10000000)
        return fail("--frames " + std::to_string(options.frames) + ": must be 1 to 10000000");
    if (options.framesPerVisit < 1 || options.framesPerVisit > options.frames)
        return fail("--frames-per-visit " + std::to_string(options.framesPerVisit) +
                    ": must be 1 to --frames");
    if (options.sampleEvery < 1)
        return fail("--sample-every " + std::to_string(options.sampleEvery) +
                    ": must be at least 1");
    Result<RenderSettings> settings = renderSettings(options.size, PortalOptions{});
    if (!settings)
        return fail(settings.error().message);
    settings->cache = true;
    settings->cacheMemoryMiB = options.cacheMiB;
    settings->cutFallback = RenderSettings::CutFallback::LatestImage;
    if (std::optional<SettingProblem> problem = findProblem(*settings))
        return fail(optionProblem(*problem));
    std::vector<std::string> scenes = options.scenes;
    if (scenes.empty())
        scenes.push_back("default");
    // Every scene is read once before GL is touched, so that a bad file is refused first.
    for (const std::string& path : scenes)
        if (Result<Scene> scene = openScene(path == "default" ? "" : path); !scene)
            return fail(scene.error().message);

    Result<std::unique_ptr<Context>> context = createHeadlessContext();
    if (!context)
        return fail(context.error().message);
    std::size_t glErrors = 0;
    setLogSink([&](LogLevel level, std::string_view message) {
        if (level == LogLevel::Error) {
            ++glErrors;
            std::fprintf(stderr, "vitrum: error: %.*s\n", static_cast<int>(message.size()),
                         message.data());
        }
    });
    const GlObjectCounts atStart = glObjectCounts();
    const double startMiB = residentMiB();
    std::FILE* csv = options.csv.empty() ? nullptr : std::fopen(options.csv.c_str(), "w");
    if (!options.csv.empty() && !csv)
        return fail(options.csv + ": cannot be written");
    if (csv)
        std::fprintf(csv, "# frame resident_mib gl_objects_live cache_mib cache_hits "
                          "cache_evictions visit\n");

    std::vector<double> resident;
    std::size_t hits = 0, misses = 0, evictions = 0, visits = 0;
    std::int64_t mostObjects = 0;
    int frame = 0;
    while (frame < options.frames) {
        const std::string& path = scenes[visits % scenes.size()];
        Result<Scene> scene = openScene(path == "default" ? "" : path);
        if (!scene)
            return fail(scene.error().message);
        {
            Result<std::unique_ptr<Renderer>> renderer = Renderer::create(*scene);
            if (!renderer)
                return fail(renderer.error().message);
            for (int i = 0; i < options.framesPerVisit && frame < options.frames; ++i, ++frame) {
                showProgress("soak: frame " + std::to_string(frame + 1) + " of " +
                             std::to_string(options.frames) + ", " + scene->source);
                RenderSettings atTime = *settings;
                atTime.time = frame / 30.0; // fades on a 30 fps clock
                Result<FrameStats> drawn = (*renderer)->renderFrame(
                    orbitCamera(*scene, static_cast<double>(i) / options.framesPerVisit), atTime);
                if (!drawn)
                    return fail(drawn.error().message);
                (*renderer)->finish();
                hits += drawn->cacheHits;
                misses += drawn->cacheMisses;
                evictions += drawn->cacheEvictions;
                mostObjects = std::max(mostObjects, drawn->glObjects.live());
                if (frame % options.sampleEvery == 0) {
                    resident.push_back(residentMiB());
                    if (csv)
                        std::fprintf(csv, "%d %.2f %lld %.2f %zu %zu %zu\n", frame,
                                     resident.back(),
                                     static_cast<long long>(drawn->glObjects.live()),
                                     drawn->cacheMiB, hits, evictions, visits);
                }
            }
        }
        ++visits;
    }
    showProgress("");
    const GlObjectCounts atEnd = glObjectCounts();
    setLogSink({});
    if (csv)
        std::fclose(csv);

    // The plateau: the highest resident memory of the last half of the samples against that
    // of the first half (past the first visit, which loads the driver and compiles programs).
    const std::size_t half = resident.size() / 2;
    const double firstHalf = half ? *std::max_element(resident.begin(), resident.begin() + half) : 0;
    const double lastHalf = half ? *std::max_element(resident.begin() + half, resident.end()) : 0;
    std::printf("bench soak: %d frames of %dx%d in %zu visits of %zu scenes, %d frames a visit; "
                "cache %s MiB\n",
                options.frames, settings->width, settings->height, visits, scenes.size(),
                options.framesPerVisit, formatNumber(options.cacheMiB).c_str());
    printMachine(describeMachine(**context));
    std::printf("  resident memory: %.1f MiB at the start, highest %.1f MiB in the first half "
                "and %.1f MiB in the second (%+.1f MiB), %.1f MiB at the end\n",
                startMiB, firstHalf, lastHalf, lastHalf - firstHalf,
                resident.empty() ? startMiB : resident.back());
    std::printf("  GL objects: %lld live at the start, %lld at most while drawing, %lld at the "
                "end (%s)\n",
                static_cast<long long>(atStart.live()), static_cast<long long>(mostObjects),
                static_cast<long long>(atEnd.live()), atEnd.describe().c_str());
    std::printf("  image cache: %zu hits, %zu misses, %zu evictions; GL errors: %zu\n", hits,
                misses, evictions, glErrors);
    if (!options.csv.empty())
        std::printf("  wrote the curve to %s\n", options.csv.c_str());
    if (atEnd.live() != atStart.live())
        return fail("soak: " + std::to_string(atEnd.live() - atStart.live()) +
                    " GL objects were not given back (" + atEnd.describe() + ")");
    if (glErrors != 0)
        return fail("soak: the driver reported " + std::to_string(glErrors) + " GL errors");
    return 0;
}

} // namespace vitrum::app
