// Google Benchmark of each up-sampling step (algorithm.md section 3, serial reference) on the
// `tile` scene (ground and buildings, scan lines, noise 0.05 m) at 100k points. The smoothing step
// runs once outside the timed loops; each iteration up-samples a fresh copy of its result (the copy
// is not timed), as refine_point_cloud does: interior, then boundary, then enhancing on the
// up-sampled cloud. Counters: input points/s and points inserted.
//
//   build/bench/bench_upsampling --benchmark_counters_tabular=true

#include <benchmark/benchmark.h>

#include <memory>

#include "lidar_refine/refine.hpp"
#include "synth/synth.hpp"

namespace lr = lidar_refine;

namespace {

constexpr std::size_t kPoints = 100000;

// A smoothed tile with its boundary directions, and the same after up-sampling (the input of
// the enhancing step).
struct Prepared {
    lr::PointCloud smoothed, upsampled;
    std::vector<Eigen::Vector3d> directions, upsampled_directions;
    lr::RefineParams params;
};

const Prepared& prepared() {
    static std::unique_ptr<Prepared> slot;
    if (!slot) {
        benchmark::AddCustomContext("backend", "serial reference (host, one thread)");
        slot = std::make_unique<Prepared>();
        lr::SceneOptions options;
        options.target_points = kPoints;
        options.sampling = lr::Sampling::kScanlines;
        options.noise_sigma = 0.05;
        options.seed = 1;
        slot->smoothed = lr::make_scene("tile", options).cloud;
        auto backend = lr::make_reference_backend();
        const lr::SmoothingReport report =
            lr::refine_point_cloud(slot->smoothed, lr::RefineParams{}, *backend,
                                   lr::RefineSteps::smoothing_only(), {}, &slot->directions)
                .smoothing;
        slot->params = lr::RefineParams{}.resolve(report.spacing);
        slot->upsampled = slot->smoothed;
        slot->upsampled_directions = slot->directions;
        lr::upsample_interior(slot->upsampled, slot->params.upsampling,
                              *lr::make_reference_backend());
        lr::upsample_boundary(slot->upsampled, slot->upsampled_directions, slot->params.upsampling,
                              *lr::make_reference_backend());
    }
    return *slot;
}

// Runs `step` on a copy of `cloud` each iteration; `step` returns the points it inserted.
template <class Step>
void run_step(benchmark::State& state, const lr::PointCloud& cloud,
              const std::vector<Eigen::Vector3d>& directions, const Step& step) {
    state.SetLabel("tile, " + std::to_string(cloud.size()) + " points");
    std::size_t inserted = 0;
    for (auto _ : state) {
        state.PauseTiming();
        lr::PointCloud copy = cloud;
        std::vector<Eigen::Vector3d> copy_directions = directions;
        state.ResumeTiming();
        inserted = step(copy, copy_directions);
        benchmark::DoNotOptimize(copy.positions.data());
        if (copy.size() != cloud.size() + inserted) state.SkipWithError("point count mismatch");
    }
    if (inserted == 0) state.SkipWithError("nothing inserted");
    state.counters["points/s"] = benchmark::Counter(
        static_cast<double>(cloud.size()) * static_cast<double>(state.iterations()),
        benchmark::Counter::kIsRate);
    state.counters["inserted"] = static_cast<double>(inserted);
}

void BM_InteriorUpsampling(benchmark::State& state) {
    const Prepared& p = prepared();
    run_step(state, p.smoothed, p.directions, [&](lr::PointCloud& c, auto&) {
        return lr::upsample_interior(c, p.params.upsampling, *lr::make_reference_backend())
            .inserted;
    });
}

void BM_BoundaryUpsampling(benchmark::State& state) {
    const Prepared& p = prepared();
    run_step(state, p.smoothed, p.directions, [&](lr::PointCloud& c, auto& d) {
        return lr::upsample_boundary(c, d, p.params.upsampling, *lr::make_reference_backend())
            .inserted;
    });
}

void BM_FeatureEnhancing(benchmark::State& state) {
    const Prepared& p = prepared();
    run_step(state, p.upsampled, p.upsampled_directions, [&](lr::PointCloud& c, auto& d) {
        const lr::EnhanceReport r = lr::enhance_features(
            c, d, p.params.upsampling, p.params.enhance, *lr::make_reference_backend());
        return r.interior.inserted + r.boundary.inserted;
    });
}

}  // namespace

BENCHMARK(BM_InteriorUpsampling)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK(BM_BoundaryUpsampling)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK(BM_FeatureEnhancing)->Unit(benchmark::kMillisecond)->Iterations(2);
