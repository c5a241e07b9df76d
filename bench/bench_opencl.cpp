// The OpenCL engine against the serial reference (algorithm.md section 4): each smoothing pass on
// its own, the neighbour lists on their own, the kernel build on its own, and the whole smoothing
// step, on the `tile` scene (synth.hpp, scan-line sampling, 5 cm noise) at 100k and 1M points.
// Setup and the first kernel build stay outside the timed loops; every OpenCL pass ends with its
// blocking read, so the queue is finished inside the loop. Counter `points/s` is per pass over
// all points, in wall-clock time. The passes and the lists run on the tile sorted along the
// Morton curve (host/core/morton_order.hpp); the whole step runs both in generation order (what
// the smoothing step does by itself) and with the Morton sort and its undoing inside the timing.
//
//   build/bench/bench_opencl --benchmark_counters_tabular=true
//
// Results and the peak-memory measurement: docs/performance.md.

#include <benchmark/benchmark.h>

#include <chrono>
#include <map>
#include <memory>
#include <string>

#include "core/morton_order.hpp"
#include "lidar_refine/error.hpp"
#include "lidar_refine/opencl.hpp"
#include "lidar_refine/refine.hpp"
#include "neighbours/stage_lists.hpp"
#include "opencl/runtime/device_context.hpp"
#include "opencl/runtime/device_selection.hpp"
#include "pipeline/compute_backend.hpp"
#include "synth/synth.hpp"

namespace lidar_refine {
namespace {

// The input of every pass: the tile after the reference's own earlier stages, with the lists
// host/pipeline/smoothing_stages.cpp builds for each stage.
struct Prepared {
    PointCloud raw;    // as generated: no normals
    PointCloud cloud;  // normals, roof blocks and labels from the reference
    RefineParams params;
    std::vector<Eigen::Vector3d> directions;
    NeighbourLists normal_lists, boundary_lists, smoothing_lists, follow_lists;
    BoundaryLists boundary_neighbourhoods;
    std::vector<std::uint8_t> flags;
};

const Prepared& prepared(std::size_t points) {
    static std::map<std::size_t, std::unique_ptr<Prepared>> cache;
    auto& slot = cache[points];
    if (slot) return *slot;
    slot = std::make_unique<Prepared>();
    Prepared& p = *slot;
    SceneOptions options;
    options.target_points = points;
    options.sampling = Sampling::kScanlines;
    options.noise_sigma = 0.05;
    p.raw = make_scene("tile", options).cloud;
    p.cloud = p.raw;
    sort_along_morton_curve(p.cloud);
    p.params = RefineParams{}.resolve(estimate_spacing(p.cloud, p.params.spacing).spacing);
    auto reference = make_reference_backend();
    const RefineParams& r = p.params;
    p.normal_lists = radius_or_knn_lists(p.cloud.positions, r.normals.radius,
                                         static_cast<std::size_t>(r.normals.k));
    estimate_normals(p.cloud, r.normals, *reference);
    compute_roof_blocks(p.cloud, r.boundary);
    p.boundary_lists =
        radius_lists_with_minimum(p.cloud.positions, r.boundary.radius, r.boundary.max_radius,
                                  2 * static_cast<std::size_t>(r.boundary.min_neighbours));
    detect_boundary(p.cloud, r.boundary, *reference);
    p.smoothing_lists = radius_lists_with_self(p.cloud.positions, r.normal_smoothing.radius);
    for (const PointLabel label : p.cloud.labels) p.flags.push_back(is_boundary(label) ? 1 : 0);
    p.boundary_neighbourhoods = build_boundary_lists(
        p.cloud.positions, p.flags, p.cloud.roof_blocks,
        static_cast<std::size_t>(r.boundary_direction.k), r.boundary_direction_smoothing.radius);
    p.directions = estimate_boundary_directions(p.cloud, r.boundary_direction, *reference);
    p.follow_lists =
        interior_to_boundary_lists(p.cloud.positions, p.flags, r.interior_follow.radius);
    return p;
}

Backend& backend(bool opencl) {
    static std::unique_ptr<Backend> serial = make_reference_backend();
    static std::unique_ptr<Backend> device = [] {
        OpenClOptions options;
        options.require = true;
        auto made = make_opencl_backend(options);
        return made;
    }();
    return opencl ? *device : *serial;
}

void count_points(benchmark::State& state, std::size_t points) {
    state.counters["points/s"] =
        benchmark::Counter(static_cast<double>(points) * static_cast<double>(state.iterations()),
                           benchmark::Counter::kIsRate);
    state.counters["points"] = static_cast<double>(points);
}

enum class Pass {
    kNormals,
    kBoundary,
    kNormalSmoothing,
    kPositionSmoothing,
    kBoundaryDirections,
    kBoundaryDirectionSmoothing,
    kBoundaryPositions,
    kInteriorFollow,
};

// One pass of one stage; the cheap check makes sure the work is not optimised away and looks
// sane (normals unit length, some boundary points, ...).
void run_pass(Pass pass, Backend& b, const Prepared& p, benchmark::State& state) {
    const PointCloud& c = p.cloud;
    const RefineParams& r = p.params;
    std::vector<Eigen::Vector3d> out;
    std::vector<std::uint8_t> followed;
    BoundaryDetection detection;
    const BoundaryLists& bl = p.boundary_neighbourhoods;
    switch (pass) {
        case Pass::kNormals:
            passes_of(b).estimate_normals(c.positions, p.normal_lists, out);
            if (std::abs(out[0].norm() - 1.0) > 1e-3) state.SkipWithError("normal not unit");
            break;
        case Pass::kBoundary:
            passes_of(b).detect_boundary(c.positions, c.normals, p.boundary_lists, r.boundary,
                                         detection);
            if (detection.flags.size() != c.size()) state.SkipWithError("missing flags");
            break;
        case Pass::kNormalSmoothing:
            passes_of(b).smooth_normals(c.positions, c.normals, p.smoothing_lists,
                                        r.normal_smoothing, out);
            if (std::abs(out[0].norm() - 1.0) > 1e-3) state.SkipWithError("normal not unit");
            break;
        case Pass::kPositionSmoothing:
            passes_of(b).smooth_positions(c.positions, c.normals, p.smoothing_lists,
                                          r.position_smoothing, out);
            break;
        case Pass::kBoundaryDirections:
            passes_of(b).estimate_boundary_directions(c.positions, bl.block_knn, out);
            break;
        case Pass::kBoundaryDirectionSmoothing:
            passes_of(b).smooth_boundary_directions(c.positions, p.directions, bl.xy_radius,
                                                    bl.block_xy_radius,
                                                    r.boundary_direction_smoothing, out);
            break;
        case Pass::kBoundaryPositions:
            passes_of(b).smooth_boundary_positions(c.positions, c.normals, p.directions,
                                                   bl.xy_radius, bl.block_xy_radius,
                                                   r.boundary_position_smoothing, out);
            break;
        case Pass::kInteriorFollow: {
            std::vector<Eigen::Vector3d> after = c.positions;
            passes_of(b).follow_interior(c.positions, after, p.follow_lists, out, followed);
            break;
        }
    }
    benchmark::DoNotOptimize(out.data());
}

void BM_Pass(benchmark::State& state, Pass pass, bool opencl) {
    const auto points = static_cast<std::size_t>(state.range(0));
    const Prepared& p = prepared(points);
    Backend& b = backend(opencl);
    run_pass(pass, b, p, state);  // builds the kernel outside the timed loop
    for (auto _ : state) run_pass(pass, b, p, state);
    count_points(state, p.cloud.size());
}

// Every neighbour list of one smoothing step, on the host (shared by both backends).
void BM_NeighbourLists(benchmark::State& state) {
    const Prepared& p = prepared(static_cast<std::size_t>(state.range(0)));
    const RefineParams& r = p.params;
    const auto& positions = p.cloud.positions;
    for (auto _ : state) {
        auto normals =
            radius_or_knn_lists(positions, r.normals.radius, static_cast<std::size_t>(r.normals.k));
        auto boundary =
            radius_lists_with_minimum(positions, r.boundary.radius, r.boundary.max_radius,
                                      2 * static_cast<std::size_t>(r.boundary.min_neighbours));
        auto smoothing = radius_lists_with_self(positions, r.normal_smoothing.radius);
        auto bl = build_boundary_lists(positions, p.flags, p.cloud.roof_blocks,
                                       static_cast<std::size_t>(r.boundary_direction.k),
                                       r.boundary_direction_smoothing.radius);
        auto follow = interior_to_boundary_lists(positions, p.flags, r.interior_follow.radius);
        benchmark::DoNotOptimize(normals.indices.data());
        benchmark::DoNotOptimize(boundary.indices.data());
        benchmark::DoNotOptimize(smoothing.indices.data());
        benchmark::DoNotOptimize(bl.xy_radius.indices.data());
        benchmark::DoNotOptimize(follow.indices.data());
    }
    count_points(state, p.cloud.size());
}

// The whole smoothing step (refine_point_cloud with the smoothing step alone: spacing, lists, every
// stage) from the raw tile, optionally sorted along the Morton curve first and restored to input
// order after.
// The raw tile alone (no reference stages run on it), for the step's sizes up to 4M points.
const PointCloud& raw_tile(std::size_t points) {
    static std::map<std::size_t, std::unique_ptr<PointCloud>> cache;
    auto& slot = cache[points];
    if (!slot) {
        SceneOptions options;
        options.target_points = points;
        options.sampling = Sampling::kScanlines;
        options.noise_sigma = 0.05;
        slot = std::make_unique<PointCloud>(make_scene("tile", options).cloud);
    }
    return *slot;
}

void BM_SmoothingStep(benchmark::State& state, bool opencl, bool morton) {
    const PointCloud& raw = raw_tile(static_cast<std::size_t>(state.range(0)));
    Backend& b = backend(opencl);
    {
        PointCloud warm = raw_tile(100000);
        refine_point_cloud(warm, RefineParams{}, b,
                           RefineSteps::smoothing_only());  // kernels built before timing
    }
    std::size_t boundary_points = 0;
    for (auto _ : state) {
        state.PauseTiming();
        PointCloud cloud = raw;
        state.ResumeTiming();
        std::vector<std::uint32_t> order;
        if (morton) order = sort_along_morton_curve(cloud);
        boundary_points =
            refine_point_cloud(cloud, RefineParams{}, b, RefineSteps::smoothing_only())
                .smoothing.boundary_points;
        if (morton) restore_input_order(cloud, order);
    }
    if (boundary_points == 0) state.SkipWithError("no boundary points");
    count_points(state, raw.size());
    // Millions of points per second, inverted: seconds per million points.
    state.counters["s/Mpoint"] = benchmark::Counter(
        1e-6 * static_cast<double>(raw.size()) * static_cast<double>(state.iterations()),
        static_cast<benchmark::Counter::Flags>(benchmark::Counter::kIsRate |
                                               benchmark::Counter::kInvert));
}

// Building every kernel from source on a fresh context. PoCL keeps compiled kernels in its disk
// cache (~/.cache/pocl): `cold` adds a -D option no run has used before, which defeats it (the
// first run on a machine); otherwise the build finds the cache (every later run).
void BM_KernelBuild(benchmark::State& state, bool cold) {
    const opencl::DeviceEntry entry = opencl::find_device(OpenClOptions{});
    // Unique across runs too: PoCL's cache outlives the process.
    static long long nonce = std::chrono::system_clock::now().time_since_epoch().count();
    for (auto _ : state) {
        opencl::DeviceContext context(entry);
        const std::string options = cold ? "-DLR_BENCH_NONCE=" + std::to_string(++nonce) : "";
        for (const char* kernel :
             {"normal_estimation", "best_plane", "boundary_detection", "normal_smoothing",
              "position_smoothing", "boundary_direction_estimation", "boundary_direction_smoothing",
              "boundary_position_smoothing", "interior_follow"}) {
            benchmark::DoNotOptimize(context.program(kernel, options));
        }
    }
    state.counters["kernels"] = 9;
}

void register_all() {
    // The context is printed before the first benchmark runs, so the device is named here.
    std::string device;
    try {
        device = select_opencl_device(OpenClOptions{}).full_name();
    } catch (const Error& e) {
        device = e.what();
    }
    benchmark::AddCustomContext("opencl_device", device);
    const std::pair<const char*, Pass> passes[] = {
        {"normal_estimation", Pass::kNormals},
        {"boundary_detection", Pass::kBoundary},
        {"normal_smoothing", Pass::kNormalSmoothing},
        {"position_smoothing", Pass::kPositionSmoothing},
        {"boundary_direction_estimation", Pass::kBoundaryDirections},
        {"boundary_direction_smoothing", Pass::kBoundaryDirectionSmoothing},
        {"boundary_position_smoothing", Pass::kBoundaryPositions},
        {"interior_follow", Pass::kInteriorFollow},
    };
    for (const auto& [name, pass] : passes) {
        for (const bool opencl : {false, true}) {
            const std::string label =
                std::string("BM_Pass/") + name + (opencl ? "/opencl" : "/serial");
            benchmark::RegisterBenchmark(label.c_str(), BM_Pass, pass, opencl)
                ->Arg(100000)
                ->Arg(1000000)
                ->Unit(benchmark::kMillisecond)
                ->MinTime(0.5)
                ->UseRealTime();
        }
    }
    benchmark::RegisterBenchmark("BM_NeighbourLists", BM_NeighbourLists)
        ->Arg(100000)
        ->Arg(1000000)
        ->Unit(benchmark::kMillisecond)
        ->Iterations(2)
        ->UseRealTime();
    for (const bool morton : {false, true}) {
        for (const bool opencl : {false, true}) {
            const std::string label = std::string("BM_SmoothingStep/") +
                                      (opencl ? "opencl" : "serial") +
                                      (morton ? "/morton" : "/input_order");
            // 100k, 1M and 4M: the time per point must not grow with n (issue targets).
            benchmark::RegisterBenchmark(label.c_str(), BM_SmoothingStep, opencl, morton)
                ->Arg(100000)
                ->Arg(1000000)
                ->Arg(4000000)
                ->Unit(benchmark::kMillisecond)
                ->Iterations(1)
                ->UseRealTime();
        }
    }
    for (const bool cold : {true, false}) {
        benchmark::RegisterBenchmark(cold ? "BM_KernelBuild/cold" : "BM_KernelBuild/pocl_cache",
                                     BM_KernelBuild, cold)
            ->Unit(benchmark::kMillisecond)
            ->Iterations(3)
            ->UseRealTime();
    }
}

const int kRegistered = (register_all(), 0);

}  // namespace
}  // namespace lidar_refine
