// algorithm.md 3.1 on the device (kernels/interior_upsampling.cl): interior gap filling in colour
// passes over an x-y grid (docs/decisions.md, "Engine up-sampling: colour passes"). A sweep runs
// the 9 colours in order; a point inserted into a cell whose colour already ran waits for the
// next sweep; sweeps repeat until one inserts nothing. A run that overflows its room (a cell's
// slots, the private arrays, the grid's extent) is run again from the start with more, so what
// comes out never depends on the room. The inserted points are appended in slot order (by cell,
// then as each cell received them), with the attributes of their nearest original point.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include "core/parallel.hpp"
#include "lidar_refine/error.hpp"
#include "lidar_refine/point_cloud.hpp"
#include "neighbours/neighbours.hpp"
#include "opencl/colour_grid.hpp"
#include "opencl/opencl_backend.hpp"
#include "pipeline/progress_meter.hpp"

namespace lidar_refine::opencl {
namespace {

// kernels/interior_upsampling.cl's status bits.
constexpr cl_int kOverflowPrivate = 1;
constexpr cl_int kOverflowCapacity = 2;
constexpr cl_int kOverflowOutside = 4;
constexpr cl_uchar kSlotVisit = 1;

// The private arrays a visit starts with; doubled on overflow up to the largest.
constexpr int kStartNeighbours = 128;
constexpr int kMostNeighbours = 8192;
constexpr int kStartTried = 64;
// Reruns for room at most: each doubles something, so this is far past any real cloud.
constexpr int kMostRuns = 24;

bool is_unit_vector(const Eigen::Vector3d& v) {
    return v.allFinite() && std::abs(v.squaredNorm() - 1.0) < 1e-6;
}

struct Limits {
    int neighbours = kStartNeighbours;
    int tried = kStartTried;
    ColourGridRoom room;
};

std::string build_options(const Limits& limits) {
    return "-DLR_MAX_NEIGHBOURS=" + std::to_string(limits.neighbours) +
           " -DLR_MAX_TRIED=" + std::to_string(limits.tried);
}

// Writes one float component per slot at a time (`value(i, c)` of the point in slot_of[i]):
// the host never holds more than one component of the slot fields.
template <class Value>
void upload_components(cl_command_queue queue, DeviceBuffer& buffer, std::size_t stride,
                       int components, const std::vector<std::uint32_t>& slot_of,
                       const Value& value) {
    buffer.discard_and_resize(static_cast<std::size_t>(components) * stride);
    std::vector<cl_float> component(stride);
    for (int c = 0; c < components; ++c) {
        std::fill(component.begin(), component.end(), 0.0f);
        parallel_for_each_point(slot_of.size(),
                                [&](std::size_t i) { component[slot_of[i]] = value(i, c); });
        buffer.write(queue, component.data(), stride, static_cast<std::size_t>(c) * stride);
    }
}

// Reads the slot fields back one component at a time into `out` (one entry per slot of
// `slots`): component c of a slot added to out[k][c % 3], so that hi and lo sum up.
void download_components(cl_command_queue queue, const DeviceBuffer& buffer, std::size_t stride,
                         int components, const std::vector<std::size_t>& slots,
                         std::vector<Eigen::Vector3d>& out) {
    out.assign(slots.size(), Eigen::Vector3d::Zero());
    std::vector<cl_float> component(stride);
    for (int c = 0; c < components; ++c) {
        buffer.read(queue, component.data(), stride, static_cast<std::size_t>(c) * stride);
        parallel_for_each_point(slots.size(), [&](std::size_t k) {
            out[k][c % 3] += static_cast<double>(component[slots[k]]);
        });
    }
}

// Appends the points the passes inserted (slots past each cell's own points, cell by cell) with
// the attributes of their nearest original point, and returns the summed counters.
PassCounts append_inserted(cl_command_queue queue, PointCloud& cloud, const ColourGrid& grid,
                           const std::vector<cl_int>& count, const DeviceBuffer& positions,
                           const DeviceBuffer& normals, const std::vector<cl_int>& counters,
                           PointLabel label) {
    const std::size_t stride = grid.slot_count();
    std::vector<std::size_t> slots;
    for (std::size_t c = 0; c < grid.cell_count(); ++c) {
        const auto start = static_cast<std::size_t>(grid.start()[c]);
        for (auto k = static_cast<std::size_t>(grid.count()[c]);
             k < static_cast<std::size_t>(count[c]); ++k) {
            slots.push_back(start + k);
        }
    }
    std::vector<Eigen::Vector3d> points, point_normals;
    download_components(queue, positions, stride, 6, slots, points);
    download_components(queue, normals, stride, 3, slots, point_normals);
    std::vector<std::size_t> nearest(slots.size());
    const PointIndex originals(
        {cloud.positions.begin(),
         cloud.positions.begin() + static_cast<std::ptrdiff_t>(cloud.original_count)},
        SearchSpace::k3d);
    parallel_for_chunks(slots.size(), [&](std::size_t begin, std::size_t end) {
        std::vector<Neighbour> found;
        for (std::size_t k = begin; k < end; ++k) {
            point_normals[k].normalize();
            originals.knn_search(points[k], 1, found);
            nearest[k] = found.front().index;
        }
    });
    for (std::size_t k = 0; k < slots.size(); ++k) {
        append_inserted_point(cloud, points[k], point_normals[k], label, nearest[k]);
    }
    PassCounts counts;
    for (std::size_t c = 0; c < grid.cell_count(); ++c) {
        counts.visited += static_cast<std::size_t>(counters[4 * c]);
        counts.inserted += static_cast<std::size_t>(counters[4 * c + 1]);
        counts.capped += static_cast<std::size_t>(counters[4 * c + 2]);
        counts.skipped_gaps += static_cast<std::size_t>(counters[4 * c + 3]);
    }
    return counts;
}

}  // namespace

PassCounts OpenClBackend::upsample_interior(PointCloud& cloud, const GapFillRule& rule) {
    if (cloud.original_count == 0 || cloud.original_count > cloud.size()) {
        throw InputError("upsample: the cloud claims " + std::to_string(cloud.original_count) +
                         " original points of " + std::to_string(cloud.size()) +
                         " (needs at least one)");
    }
    const std::size_t n = cloud.size();
    // Everything a visit reads or writes lies within this of the visited point in x-y: its
    // neighbours (radius_max), the projector's around a base point (radius + radius_max) and
    // the separation test around the inserted point (+ min_separation). 1% over, for rounding.
    const double width = 1.01 * (rule.radius + rule.radius_max + rule.min_separation);
    std::vector<cl_uchar> visit(n, 0);
    parallel_for_each_point(n, [&](std::size_t i) {
        const PointLabel label = cloud.labels[i];
        const bool eligible = label == PointLabel::kInterior || label == rule.label;
        visit[i] = eligible && is_unit_vector(cloud.normals[i]) ? kSlotVisit : 0;
    });

    Limits limits;
    ProgressMeter meter(rule.progress, std::chrono::milliseconds(250), 1);
    for (int run = 0;; ++run) {
        const ColourGrid grid(cloud.positions, width, limits.room);
        const std::size_t stride = grid.slot_count();
        const std::size_t cells = grid.cell_count();
        cl_command_queue queue = session_.queue();
        cl_context context = session_.context();

        // Slot fields: positions hi/lo, normals, visit flags; empty slots zero.
        const auto& slot_of = grid.slot_of_point();
        Buffer<cl_float> positions_dev(context), normals_dev(context);
        upload_components(queue, positions_dev, stride, 6, slot_of, [&](std::size_t i, int c) {
            const double value = cloud.positions[i][c % 3];
            const auto hi = static_cast<float>(value);
            return c < 3 ? hi : static_cast<float>(value - static_cast<double>(hi));
        });
        upload_components(queue, normals_dev, stride, 3, slot_of, [&](std::size_t i, int c) {
            return static_cast<float>(cloud.normals[i][c]);
        });
        std::vector<cl_uchar> flags(stride, 0);
        for (std::size_t i = 0; i < n; ++i) flags[slot_of[i]] = visit[i];
        Buffer<cl_uchar> flags_dev(context);
        flags_dev.upload(queue, flags);
        flags = {};
        Buffer<cl_int> start_dev(context), capacity_dev(context), count_dev(context),
            block_dev(context), colours_dev(context), counters_dev(context), status_dev(context);
        Buffer<cl_float> corner_dev(context);
        start_dev.upload(queue, grid.start());
        capacity_dev.upload(queue, grid.capacity());
        count_dev.upload(queue, grid.count());
        block_dev.upload(queue, grid.block());
        corner_dev.upload(queue, grid.corner());
        colours_dev.upload(queue, grid.colour_cells());
        counters_dev.upload(queue, std::vector<cl_int>(4 * cells, 0));
        status_dev.upload(queue, std::vector<cl_int>(2, 0));

        cl_kernel kernel = session_.kernel("interior_upsampling", build_options(limits));
        const double sigma_f = rule.radius_max / 2.0;
        auto launch = [&](int colour) {
            const std::size_t offset = grid.colour_offset(colour);
            const std::size_t count = grid.colour_offset(colour + 1) - offset;
            KernelArgs(kernel)
                .buffer(positions_dev)
                .buffer(normals_dev)
                .buffer(flags_dev)
                .value(static_cast<std::int32_t>(stride))
                .buffer(start_dev)
                .buffer(capacity_dev)
                .buffer(count_dev)
                .buffer(block_dev)
                .buffer(corner_dev)
                .buffer(colours_dev)
                .value(static_cast<std::int32_t>(offset))
                .value(static_cast<std::int32_t>(count))
                .buffer(counters_dev)
                .buffer(status_dev)
                .value(static_cast<float>(width))
                .value(static_cast<float>(rule.radius))
                .value(static_cast<float>(rule.radius_max))
                .value(static_cast<float>(rule.theta_c))
                .value(static_cast<float>(rule.theta_min))
                .value(static_cast<float>(rule.min_separation))
                .value(static_cast<float>(1.0 / (sigma_f * sigma_f)))
                .value(static_cast<float>(1.0 / (1.0 - std::cos(rule.sigma_g))))
                .value(static_cast<std::int32_t>(rule.cap));
            session_.enqueue(kernel, count);
        };
        cl_int overflow = 0, inserted_before = 0;
        for (std::size_t sweep = 0;; ++sweep) {
            for (int colour = 0; colour < ColourGrid::kColours; ++colour) {
                launch(colour);
                meter.update((static_cast<double>(sweep) + (colour + 1) / 9.0) /
                             (static_cast<double>(sweep) + 2.0));
            }
            const std::vector<cl_int> status = status_dev.download(queue);
            overflow = status[0];
            if (overflow != 0 || status[1] == inserted_before) break;
            inserted_before = status[1];
        }
        if (overflow != 0) {
            if (run + 1 >= kMostRuns) {
                throw Error("interior_upsampling: the engine ran out of room " +
                            std::to_string(kMostRuns) + " times (overflow bits " +
                            std::to_string(overflow) + ")");
            }
            if (overflow & kOverflowPrivate) {
                if (limits.neighbours >= kMostNeighbours) {
                    throw Error("interior_upsampling: more than " +
                                std::to_string(kMostNeighbours) +
                                " points lie within gamma_max of one point; the engine's "
                                "kernel holds no more (refine with --backend serial)");
                }
                limits.neighbours *= 2;
                limits.tried *= 2;
            }
            if (overflow & kOverflowCapacity) {
                limits.room.per_point *= 2.0;
                limits.room.per_cell *= 2;
            }
            if (overflow & kOverflowOutside) ++limits.room.ring;
            continue;
        }
        return append_inserted(queue, cloud, grid, count_dev.download(queue), positions_dev,
                               normals_dev, counters_dev.download(queue), rule.label);
    }
}

}  // namespace lidar_refine::opencl
