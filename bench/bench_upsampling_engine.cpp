// Google Benchmark of the up-sampling step (interior then boundary gap filling, algorithm.md 3.1
// and 3.2) on both backends: the serial reference and the engine's colour passes
// (docs/decisions.md, "Engine up-sampling: colour passes"), on the `tile` scene (scan lines,
// noise 0.25 m, the 1M-point tile of docs/performance.md) at 100k, 1M and 4M points. The smoothing
// step runs once per size outside the timing (on the engine, for speed); each iteration up-samples
// a fresh copy. Counters: inserted points, the engine's sweeps (rounds) and the seconds of its
// first sweep, seconds per million input points.
//
//   build/bench/bench_upsampling_engine --benchmark_counters_tabular=true

#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <string>

#include "lidar_refine/opencl.hpp"
#include "lidar_refine/refine.hpp"
#include "lidar_refine/stages.hpp"
#include "synth/synth.hpp"

namespace lr = lidar_refine;

namespace {

struct Prepared {
    lr::PointCloud cloud;
    std::vector<Eigen::Vector3d> directions;
    lr::RefineParams params;
};

lr::Backend& engine() {
    static std::unique_ptr<lr::Backend> backend = lr::make_opencl_backend(lr::OpenClOptions{});
    return *backend;
}

const Prepared& prepared(std::size_t points) {
    static std::map<std::size_t, std::unique_ptr<Prepared>> slots;
    auto& slot = slots[points];
    if (!slot) {
        slot = std::make_unique<Prepared>();
        lr::SceneOptions options;
        options.target_points = points;
        options.sampling = lr::Sampling::kScanlines;
        options.noise_sigma = 0.25;
        options.seed = 1;
        slot->cloud = lr::make_scene("tile", options).cloud;
        const lr::SmoothingReport report =
            lr::refine_point_cloud(slot->cloud, lr::RefineParams{}, engine(),
                                   lr::RefineSteps::smoothing_only(), {}, &slot->directions)
                .smoothing;
        slot->params = lr::RefineParams{}.resolve(report.spacing);
    }
    return *slot;
}

void BM_UpsampleStep(benchmark::State& state, bool opencl) {
    const Prepared& p = prepared(static_cast<std::size_t>(state.range(0)));
    const auto reference = lr::make_reference_backend();
    lr::Backend& backend = opencl ? engine() : *reference;
    state.SetLabel(std::string(opencl ? "opencl" : "serial") + ", tile, " +
                   std::to_string(p.cloud.size()) + " points");
    lr::UpsamplingReport interior, boundary;
    for (auto _ : state) {
        state.PauseTiming();
        lr::PointCloud copy = p.cloud;
        std::vector<Eigen::Vector3d> directions = p.directions;
        state.ResumeTiming();
        interior = lr::upsample_interior(copy, p.params.upsampling, backend);
        boundary = lr::upsample_boundary(copy, directions, p.params.upsampling, backend);
        benchmark::DoNotOptimize(copy.positions.data());
    }
    const double seconds = interior.seconds + boundary.seconds;
    state.counters["inserted"] = static_cast<double>(interior.inserted + boundary.inserted);
    state.counters["interior_s"] = interior.seconds;
    state.counters["boundary_s"] = boundary.seconds;
    state.counters["rounds"] = static_cast<double>(interior.rounds.size());
    state.counters["first_round_s"] = interior.rounds.empty() ? 0.0 : interior.rounds[0].seconds;
    state.counters["s/Mpoint"] = seconds * 1e6 / static_cast<double>(p.cloud.size());
}

// Registered before benchmark_main runs.
const bool registered = [] {
    for (const bool opencl : {false, true}) {
        benchmark::RegisterBenchmark(opencl ? "BM_UpsampleStep/opencl" : "BM_UpsampleStep/serial",
                                     BM_UpsampleStep, opencl)
            ->Arg(100000)
            ->Arg(1000000)
            ->Arg(4000000)
            ->Unit(benchmark::kMillisecond)
            ->Iterations(1)
            ->UseRealTime();
    }
    return true;
}();

}  // namespace
