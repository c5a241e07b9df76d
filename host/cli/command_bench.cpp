// `lidar-refine bench [options]`: a synthetic city tile refined on the serial reference and then
// on the OpenCL engine in one process, per-stage seconds side by side with their ratio, and the
// machine and device it ran on: the comparison a user makes on a new machine, driver or device
// without building the Google Benchmark programs (bench/ has those, per pass).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "cli/arguments.hpp"
#include "cli/commands.hpp"
#include "cli/json_writer.hpp"
#include "cli/refine_job.hpp"
#include "core/parallel.hpp"
#include "lidar_refine/error.hpp"
#include "lidar_refine/io.hpp"
#include "lidar_refine/opencl.hpp"
#include "lidar_refine/refine.hpp"
#include "synth/synth.hpp"

namespace lidar_refine::cli {
namespace {

constexpr std::size_t kWarmUpPoints = 100000;

struct StageSeconds {
    std::string name;
    double seconds = 0.0;
};

struct BackendRun {
    std::string backend;
    std::vector<StageSeconds> stages;
    double total = 0.0;
};

// Every stage of a refine, in order, with the names of the --report JSON.
std::vector<StageSeconds> stages_of(const RefineReport& report) {
    std::vector<StageSeconds> stages;
    for (const auto& stage : report.smoothing.stages) stages.push_back({stage.name, stage.seconds});
    if (report.upsampled) {
        stages.push_back({"interior_upsampling", report.interior_upsampling.seconds});
        stages.push_back({"boundary_upsampling", report.boundary_upsampling.seconds});
    }
    if (report.enhanced) stages.push_back({"feature_enhancing", report.enhancing.seconds});
    return stages;
}

BackendRun run_on(const PointCloud& tile, Backend& backend, const RefineParams& params,
                  const RefineSteps& steps) {
    PointCloud cloud = tile;
    const auto start = std::chrono::steady_clock::now();
    const RefineReport report = refine_point_cloud(cloud, params, backend, steps);
    BackendRun run;
    run.backend = backend.name();
    run.total = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    run.stages = stages_of(report);
    return run;
}

// The CPU's model name (Linux), or "unknown".
std::string cpu_model() {
    std::ifstream cpuinfo("/proc/cpuinfo");
    std::string line;
    while (std::getline(cpuinfo, line)) {
        if (line.rfind("model name", 0) == 0) {
            const auto colon = line.find(':');
            if (colon != std::string::npos && colon + 2 <= line.size())
                return line.substr(colon + 2);
        }
    }
    return "unknown";
}

double seconds_of(const BackendRun& run, const std::string& stage) {
    for (const auto& s : run.stages) {
        if (s.name == stage) return s.seconds;
    }
    return 0.0;
}

void print_table(const BackendRun& serial, const BackendRun* engine) {
    std::printf("%-32s %10s", "stage", "serial s");
    if (engine) std::printf(" %10s %14s", "opencl s", "serial/opencl");
    std::printf("\n");
    auto row = [&](const std::string& name, double a, double b) {
        std::printf("%-32s %10.3f", name.c_str(), a);
        if (engine) std::printf(" %10.3f %14.2f", b, b > 0.0 ? a / b : 0.0);
        std::printf("\n");
    };
    for (const auto& stage : serial.stages) {
        row(stage.name, stage.seconds, engine ? seconds_of(*engine, stage.name) : 0.0);
    }
    row("total", serial.total, engine ? engine->total : 0.0);
}

std::string format_report(const SceneOptions& scene, std::size_t points, const std::string& steps,
                          const BackendRun& serial, const BackendRun* engine, double engine_startup,
                          const std::string& no_engine) {
    JsonWriter json;
    json.begin_object()
        .field("scene", "tile")
        .field("points", points)
        .field("seed", static_cast<long long>(scene.seed))
        .field("steps", steps)
        .field("machine", cpu_model())
        .field("threads", host_thread_count())
        .field("serial_backend", serial.backend)
        .field("opencl_backend", engine ? engine->backend : std::string())
        .field("opencl_missing", no_engine)
        .field("opencl_warm_up_seconds", engine_startup);
    json.begin_array("stages");
    for (const auto& stage : serial.stages) {
        json.begin_object().field("name", stage.name).field("serial_seconds", stage.seconds);
        if (engine) json.field("opencl_seconds", seconds_of(*engine, stage.name));
        json.end_object();
    }
    json.end_array();
    json.field("serial_seconds", serial.total);
    if (engine) json.field("opencl_seconds", engine->total);
    json.end_object();
    return json.text() + "\n";
}

}  // namespace

int run_bench(const std::vector<std::string>& args) {
    // The city tile of docs/performance.md unless told otherwise.
    SceneOptions scene;
    scene.target_points = 1000000;
    scene.sampling = Sampling::kScanlines;
    scene.noise_sigma = 0.25;
    scene.seed = 1;
    std::string steps_text = "smooth";
    std::string device;
    std::string report_path;
    auto table = scene_option_table(scene);
    table.push_back({"--steps",
                     {"LIST"},
                     "comma list of smooth, upsample, enhance (default smooth: the steps the "
                     "engine runs)",
                     store_string(steps_text)});
    table.push_back(
        {"--device", {"TEXT"}, "OpenCL device (index or part of its name)", store_string(device)});
    table.push_back(
        {"--report", {"FILE.json"}, "also write the table as JSON", store_string(report_path)});
    if (has_help_flag(args)) {
        std::printf(
            "usage: lidar-refine bench [options]\n\n"
            "Refines a synthetic tile (default: 1,000,000 points, scan lines, 0.25 m noise) on "
            "the\n"
            "serial reference, then on the OpenCL engine, and prints each stage's seconds.\n\n"
            "options:\n%s",
            format_option_help(table).c_str());
        return 0;
    }
    const auto positional = parse_arguments(args, table, "bench");
    if (!positional.empty()) throw UsageError("bench: unexpected argument '" + positional[0] + "'");
    const RefineSteps steps = parse_steps(steps_text);
    if (!report_path.empty()) check_output_writable(report_path);

    const PointCloud tile = make_scene("tile", scene).cloud;
    std::printf("bench: tile, %zu points (seed %llu), steps %s\n", tile.size(),
                static_cast<unsigned long long>(scene.seed), steps_text.c_str());
    std::printf("machine: %s, %zu threads\n", cpu_model().c_str(), host_thread_count());
    std::fflush(stdout);

    const RefineParams params;
    auto reference = make_reference_backend();
    const BackendRun serial = run_on(tile, *reference, params, steps);

    OpenClOptions options;
    options.device = device;
    std::unique_ptr<Backend> engine;
    std::string no_engine;
    double startup = 0.0;
    try {
        // The engine's warm-up (context, kernels from PoCL's cache or a build, and PoCL's
        // compilation of each kernel for the launch sizes it meets: a 2,000-point tile left
        // 0.2 s a kernel to the first large run) is timed apart on a tile of up to 100,000
        // points, so that the stage times below are the passes alone.
        const auto start = std::chrono::steady_clock::now();
        engine = make_opencl_backend(options);
        SceneOptions warm_scene = scene;
        warm_scene.target_points = std::min<std::size_t>(scene.target_points, kWarmUpPoints);
        PointCloud warm = make_scene("tile", warm_scene).cloud;
        refine_point_cloud(warm, params, *engine, RefineSteps::smoothing_only());
        startup = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    } catch (const NoDeviceError& e) {
        no_engine = e.what();
        engine.reset();
    }
    std::unique_ptr<BackendRun> on_engine;
    if (engine) on_engine = std::make_unique<BackendRun>(run_on(tile, *engine, params, steps));
    if (engine) {
        std::printf(
            "device: %s (warm-up %.2f s: context, kernels and a %zu-point step; not "
            "in the table)\n",
            on_engine->backend.c_str(), startup,
            std::min<std::size_t>(scene.target_points, kWarmUpPoints));
    } else {
        std::printf("device: none (%s): the serial reference alone\n", no_engine.c_str());
    }
    print_table(serial, on_engine.get());
    if (!report_path.empty()) {
        write_file_atomically(report_path, format_report(scene, tile.size(), steps_text, serial,
                                                         on_engine.get(), startup, no_engine));
    }
    return 0;
}

}  // namespace lidar_refine::cli
