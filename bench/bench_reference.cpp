// Google Benchmark of each reference stage on the `tile` scene (ground and buildings) at 100k
// and 1M points. Setup (scene, normals, labels, directions) is built once per size outside the
// timed loops; every stage function includes its own neighbour-list building, as in the
// pipeline. Counters: points/s.
//
//   build/bench/bench_reference --benchmark_counters_tabular=true

#include <benchmark/benchmark.h>

#include <map>
#include <memory>

#include "core/parallel.hpp"
#include "lidar_refine/refine.hpp"
#include "synth/synth.hpp"

namespace lr = lidar_refine;

namespace {

// A tile with every stage's inputs ready: normals, roof blocks, labels, directions.
struct Prepared {
    lr::PointCloud cloud;
    lr::RefineParams params;
    std::vector<Eigen::Vector3d> directions;
};

const Prepared& prepared(std::size_t points) {
    static std::map<std::size_t, std::unique_ptr<Prepared>> cache;
    auto& slot = cache[points];
    if (!slot) {
        slot = std::make_unique<Prepared>();
        lr::SceneOptions options;
        options.target_points = points;
        options.noise_sigma = 0.05;
        options.seed = 1;
        slot->cloud = lr::make_scene("tile", options).cloud;
        const lr::SpacingEstimate s = lr::estimate_spacing(slot->cloud, lr::SpacingParams{});
        slot->params = lr::RefineParams{}.resolve(s.spacing);
        auto backend = lr::make_reference_backend();
        lr::estimate_normals(slot->cloud, slot->params.normals, *backend);
        lr::compute_roof_blocks(slot->cloud, slot->params.boundary);
        lr::detect_boundary(slot->cloud, slot->params.boundary, *backend);
        slot->directions = lr::estimate_boundary_directions(
            slot->cloud, slot->params.boundary_direction, *backend);
    }
    return *slot;
}

void finish(benchmark::State& state, std::size_t points) {
    state.counters["points/s"] =
        benchmark::Counter(static_cast<double>(points) * static_cast<double>(state.iterations()),
                           benchmark::Counter::kIsRate);
    state.counters["threads"] = static_cast<double>(lr::host_thread_count());
}

// Runs `stage` on a fresh copy of the prepared cloud each iteration (the copy is not timed).
template <class Stage>
void run_stage(benchmark::State& state, const Stage& stage) {
    const Prepared& p = prepared(static_cast<std::size_t>(state.range(0)));
    auto backend = lr::make_reference_backend();
    state.SetLabel("tile, " + std::to_string(p.cloud.size()) + " points, reference");
    for (auto _ : state) {
        state.PauseTiming();
        lr::PointCloud cloud = p.cloud;
        std::vector<Eigen::Vector3d> directions = p.directions;
        state.ResumeTiming();
        stage(cloud, directions, p.params, *backend);
        benchmark::DoNotOptimize(cloud.positions.data());
    }
    finish(state, p.cloud.size());
}

void BM_Spacing(benchmark::State& state) {
    run_stage(state, [&](lr::PointCloud& c, auto&, const lr::RefineParams& p, lr::Backend&) {
        const lr::SpacingEstimate s = lr::estimate_spacing(c, p.spacing);
        if (!(s.spacing > 0.0)) state.SkipWithError("spacing not positive");
    });
}

void BM_NormalEstimation(benchmark::State& state) {
    run_stage(state, [](lr::PointCloud& c, auto&, const lr::RefineParams& p, lr::Backend& b) {
        lr::estimate_normals(c, p.normals, b);
    });
}

void BM_RoofBlocks(benchmark::State& state) {
    run_stage(state, [&](lr::PointCloud& c, auto&, const lr::RefineParams& p, lr::Backend&) {
        if (lr::compute_roof_blocks(c, p.boundary) == 0) state.SkipWithError("no blocks");
    });
}

void BM_BoundaryDetection(benchmark::State& state) {
    run_stage(state, [](lr::PointCloud& c, auto&, const lr::RefineParams& p, lr::Backend& b) {
        lr::detect_boundary(c, p.boundary, b);
    });
}

void BM_NormalSmoothingPass(benchmark::State& state) {
    run_stage(state, [](lr::PointCloud& c, auto&, const lr::RefineParams& p, lr::Backend& b) {
        lr::NormalSmoothingParams one = p.normal_smoothing;
        one.iterations = 1;
        lr::smooth_normals(c, one, b);
    });
}

void BM_PositionSmoothingPass(benchmark::State& state) {
    run_stage(state, [](lr::PointCloud& c, auto&, const lr::RefineParams& p, lr::Backend& b) {
        lr::PositionSmoothingParams one = p.position_smoothing;
        one.iterations = 1;
        lr::smooth_positions(c, one, b);
    });
}

void BM_BoundaryDirections(benchmark::State& state) {
    run_stage(state, [](lr::PointCloud& c, auto& d, const lr::RefineParams& p, lr::Backend& b) {
        d = lr::estimate_boundary_directions(c, p.boundary_direction, b);
    });
}

void BM_BoundaryDirectionSmoothingPass(benchmark::State& state) {
    run_stage(state, [](lr::PointCloud& c, auto& d, const lr::RefineParams& p, lr::Backend& b) {
        lr::BoundaryDirectionSmoothingParams one = p.boundary_direction_smoothing;
        one.iterations = 1;
        lr::smooth_boundary_directions(c, d, one, b);
    });
}

void BM_BoundaryPositionSmoothingPass(benchmark::State& state) {
    run_stage(state, [](lr::PointCloud& c, auto& d, const lr::RefineParams& p, lr::Backend& b) {
        lr::BoundaryPositionSmoothingParams one = p.boundary_position_smoothing;
        one.iterations = 1;
        lr::smooth_boundary_positions(c, d, one, p.interior_follow, b);
    });
}

// The whole smoothing step with the default iteration counts, from a cloud without normals.
void BM_SmoothPointCloud(benchmark::State& state) {
    run_stage(state, [](lr::PointCloud& c, auto&, const lr::RefineParams&, lr::Backend& b) {
        c.normals.clear();
        c.labels.clear();
        lr::refine_point_cloud(c, lr::RefineParams{}, b, lr::RefineSteps::smoothing_only());
    });
}

#define LIDAR_REFINE_STAGE_BENCHMARK(name) \
    BENCHMARK(name)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond)->UseRealTime()

LIDAR_REFINE_STAGE_BENCHMARK(BM_Spacing);
LIDAR_REFINE_STAGE_BENCHMARK(BM_NormalEstimation);
LIDAR_REFINE_STAGE_BENCHMARK(BM_RoofBlocks);
LIDAR_REFINE_STAGE_BENCHMARK(BM_BoundaryDetection);
LIDAR_REFINE_STAGE_BENCHMARK(BM_NormalSmoothingPass);
LIDAR_REFINE_STAGE_BENCHMARK(BM_PositionSmoothingPass);
LIDAR_REFINE_STAGE_BENCHMARK(BM_BoundaryDirections);
LIDAR_REFINE_STAGE_BENCHMARK(BM_BoundaryDirectionSmoothingPass);
LIDAR_REFINE_STAGE_BENCHMARK(BM_BoundaryPositionSmoothingPass);
LIDAR_REFINE_STAGE_BENCHMARK(BM_SmoothPointCloud)->Iterations(1);

}  // namespace
