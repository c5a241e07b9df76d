// The colour passes of the engine's up-sampling (docs/decisions.md, "Engine up-sampling: colour
// passes"). A sweep runs the 9 colours in order and visits one generation: the points waiting
// when it starts, while what they insert waits for the next sweep, as the reference's queue
// visits every point it holds before what they add; sweeps repeat until one inserts nothing. A
// run that overflows its room (a cell's slots, the private arrays, the grid's extent) is run
// again from the start with more, so what comes out never depends on the room. The inserted
// points are appended in slot order (by cell, then as each cell received them), with the
// attributes of their nearest original point.

#include "opencl/colour_passes.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "core/parallel.hpp"
#include "core/timing.hpp"
#include "lidar_refine/error.hpp"
#include "neighbours/neighbours.hpp"
#include "neighbours/point_search.hpp"
#include "opencl/colour_grid.hpp"
#include "pipeline/progress_meter.hpp"

namespace lidar_refine::opencl {
namespace {

// kernels/colour_pass.clh's status bits.
constexpr cl_int kOverflowPrivate = 1;
constexpr cl_int kOverflowCapacity = 2;
constexpr cl_int kOverflowOutside = 4;
constexpr cl_uchar kSlotFeature = kSlotLineFeature | kSlotSurfaceFeature;

// The private arrays a visit starts with; doubled on overflow up to the largest.
constexpr int kStartNeighbours = 128;
constexpr int kMostNeighbours = 8192;
constexpr int kStartTried = 64;
// Runs for room at most: each grows what ran out, so this is far past any real cloud.
constexpr int kMostRuns = 24;

struct Limits {
    int neighbours = kStartNeighbours;
    int tried = kStartTried;
    ColourGridRoom room;
};

std::string build_options(const Limits& limits, const ColourPassStage& stage) {
    return "-DLR_MAX_NEIGHBOURS=" + std::to_string(limits.neighbours) +
           " -DLR_MAX_TRIED=" + std::to_string(limits.tried) +
           " -DLR_MAX_INSERTED=" + std::to_string(std::max(stage.cap, 1));
}

// Writes one float component per slot at a time (`value(i, c)` of the point in slot_of[i],
// every other slot 0), straight into the mapped buffer: no host copy of the slot fields.
template <class Value>
void upload_components(cl_command_queue queue, DeviceBuffer& buffer, std::size_t stride,
                       int components, const std::vector<std::uint32_t>& slot_of,
                       const Value& value) {
    buffer.discard_and_resize(static_cast<std::size_t>(components) * stride);
    for (int c = 0; c < components; ++c) {
        buffer.write_mapped(queue, static_cast<std::size_t>(c) * stride, stride, [&](void* mapped) {
            auto* component = static_cast<cl_float*>(mapped);
            parallel_for_chunks(stride, [&](std::size_t begin, std::size_t end) {
                std::fill(component + begin, component + end, 0.0f);
            });
            parallel_for_each_point(slot_of.size(),
                                    [&](std::size_t i) { component[slot_of[i]] = value(i, c); });
        });
    }
}

// Reads the slot fields back one component at a time into `out` (one entry per slot of
// `slots`), from the mapped buffer: component c of a slot added to out[k][c % 3], so that hi
// and lo sum up.
void download_components(cl_command_queue queue, const DeviceBuffer& buffer, std::size_t stride,
                         int components, const std::vector<std::size_t>& slots,
                         std::vector<Eigen::Vector3d>& out) {
    out.assign(slots.size(), Eigen::Vector3d::Zero());
    for (int c = 0; c < components; ++c) {
        buffer.read_mapped(queue, static_cast<std::size_t>(c) * stride, stride,
                           [&](const void* mapped) {
                               const auto* component = static_cast<const cl_float*>(mapped);
                               parallel_for_each_point(slots.size(), [&](std::size_t k) {
                                   out[k][c % 3] += static_cast<double>(component[slots[k]]);
                               });
                           });
    }
}

// The device's slot fields.
struct SlotBuffers {
    explicit SlotBuffers(cl_context context)
        : positions(context),
          normals(context),
          directions(context),
          roof_blocks(context),
          roots(context),
          on_line(context),
          flags(context) {}
    Buffer<cl_float> positions, normals, directions;
    Buffer<cl_int> roof_blocks, roots;
    Buffer<cl_uchar> on_line, flags;
};

// Writes a one-byte or int field, one entry per slot (`value(i)` for the point in slot_of[i];
// empty slots zero), straight into the mapped buffer.
template <class T, class Value>
void upload_slots(cl_command_queue queue, Buffer<T>& buffer, std::size_t stride,
                  const std::vector<std::uint32_t>& slot_of, const Value& value) {
    buffer.discard_and_resize(stride);
    buffer.write_mapped(queue, 0, stride, [&](void* mapped) {
        auto* slots = static_cast<T*>(mapped);
        parallel_for_chunks(stride, [&](std::size_t begin, std::size_t end) {
            std::fill(slots + begin, slots + end, T{0});
        });
        parallel_for_each_point(slot_of.size(),
                                [&](std::size_t i) { slots[slot_of[i]] = value(i); });
    });
}

// Appends the points the passes inserted (slots past each cell's own points, cell by cell) with
// the attributes of their nearest original point (line passes: the direction and roof block
// the kernel gave), and returns the summed counters.
PassCounts append_inserted(cl_command_queue queue, PointCloud& cloud,
                           std::vector<Eigen::Vector3d>* directions, const ColourGrid& grid,
                           const std::vector<cl_int>& count, const SlotBuffers& buffers,
                           const std::vector<cl_int>& counters, const ColourPassStage& stage) {
    const std::size_t stride = grid.slot_count();
    std::vector<std::size_t> slots;
    for (std::size_t c = 0; c < grid.cell_count(); ++c) {
        const auto start = static_cast<std::size_t>(grid.start()[c]);
        for (auto k = static_cast<std::size_t>(grid.count()[c]);
             k < static_cast<std::size_t>(count[c]); ++k) {
            slots.push_back(start + k);
        }
    }
    std::vector<Eigen::Vector3d> points, point_normals, point_directions;
    download_components(queue, buffers.positions, stride, 6, slots, points);
    download_components(queue, buffers.normals, stride, 3, slots, point_normals);
    // Line fields: what the line passes inserted (on_line set) has the kernel's direction and
    // roof block; what surface passes insert has no direction and the nearest original's block.
    std::vector<cl_int> point_blocks;
    std::vector<cl_uchar> point_on_line;
    if (stage.lines) {
        download_components(queue, buffers.directions, stride, 3, slots, point_directions);
        const std::vector<cl_int> blocks = buffers.roof_blocks.download(queue);
        const std::vector<cl_uchar> on_line = buffers.on_line.download(queue);
        for (const std::size_t s : slots) {
            point_blocks.push_back(blocks[s]);
            point_on_line.push_back(on_line[s]);
        }
    }
    // The nearest original (the reference's rule, InsertionState::insert): on a grid within the
    // stage's reach, where nearly every inserted point finds it, by a k-d tree beyond.
    const std::vector<Eigen::Vector3d> original_positions(
        cloud.positions.begin(),
        cloud.positions.begin() + static_cast<std::ptrdiff_t>(cloud.original_count));
    const PointSearch originals(original_positions, stage.nearest_reach);
    std::vector<std::size_t> nearest(slots.size());
    parallel_for_chunks(slots.size(), [&](std::size_t begin, std::size_t end) {
        for (std::size_t k = begin; k < end; ++k) {
            point_normals[k].normalize();
            if (stage.lines) {
                if (point_on_line[k] != 0) {
                    point_directions[k].normalize();
                } else {
                    point_directions[k].setZero();
                }
            }
            nearest[k] = originals.nearest(points[k]).index;
        }
    });
    for (std::size_t k = 0; k < slots.size(); ++k) {
        append_inserted_point(cloud, points[k], point_normals[k], stage.label, nearest[k]);
        if (stage.lines) {
            if (point_on_line[k] != 0 && !cloud.roof_blocks.empty()) {
                cloud.roof_blocks.back() = point_blocks[k];
            }
            directions->push_back(point_directions[k]);
        }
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

double line_pass_width(double radius_max, double beyond) {
    return 4.0 * 1.01 * (1.5 * radius_max + beyond);
}

PassCounts run_colour_passes(Session& session, PointCloud& cloud,
                             std::vector<Eigen::Vector3d>* directions,
                             const ColourPassStage& stage) {
    require_original_points(cloud, "upsample");
    const std::size_t n = cloud.size();
    if (stage.lines) directions->resize(n, Eigen::Vector3d::Zero());
    const double width = stage.width;
    Limits limits;
    ProgressMeter meter(stage.progress, std::chrono::milliseconds(250), 1);
    // The detection kernel's flags, point by point, once it ran without overflow: it reads the
    // originals alone, relative to cell corners that no room changes, so a rerun would find
    // the same points; the reruns upload these instead of launching it again.
    std::vector<cl_uchar> detected;
    double detection_seconds = 0.0;
    for (int run = 0;; ++run) {
        const ColourGrid grid(cloud.positions, width, limits.room);
        const std::size_t stride = grid.slot_count();
        const std::size_t cells = grid.cell_count();
        cl_command_queue queue = session.queue();
        cl_context context = session.context();

        // Slot fields: positions hi/lo, normals, visit flags, the line fields (buffers
        // of one element for the other passes); empty slots zero.
        const auto& slot_of = grid.slot_of_point();
        SlotBuffers slots(context);
        upload_components(queue, slots.positions, stride, 6, slot_of, [&](std::size_t i, int c) {
            const double value = cloud.positions[i][c % 3];
            const auto hi = static_cast<float>(value);
            return c < 3 ? hi : static_cast<float>(value - static_cast<double>(hi));
        });
        upload_components(queue, slots.normals, stride, 3, slot_of, [&](std::size_t i, int c) {
            return static_cast<float>(cloud.normals[i][c]);
        });
        upload_slots(queue, slots.flags, stride, slot_of, [&](std::size_t i) {
            if (!detected.empty()) return detected[i];
            return static_cast<cl_uchar>(stage.visit[i] != 0 ? kSlotVisit : 0);
        });
        if (stage.lines) {
            upload_components(
                queue, slots.directions, stride, 3, slot_of,
                [&](std::size_t i, int c) { return static_cast<float>((*directions)[i][c]); });
            upload_slots(queue, slots.roof_blocks, stride, slot_of,
                         [&](std::size_t i) { return static_cast<cl_int>(cloud.roof_blocks[i]); });
            upload_slots(queue, slots.on_line, stride, slot_of, [&](std::size_t i) {
                // kernels/colour_pass.clh: a member of the boundary neighbourhoods with a
                // boundary label.
                return static_cast<cl_uchar>(is_boundary(cloud.labels[i]) ? 3 : 0);
            });
        } else {
            slots.directions.upload(queue, std::vector<cl_float>(1, 0.0f));
            slots.roof_blocks.upload(queue, std::vector<cl_int>(1, 0));
            slots.on_line.upload(queue, std::vector<cl_uchar>(1, 0));
        }
        if (stage.roots) {
            std::vector<cl_int> roots(stride);
            for (std::size_t k = 0; k < stride; ++k) roots[k] = static_cast<cl_int>(k);
            slots.roots.upload(queue, roots);
        } else {
            slots.roots.upload(queue, std::vector<cl_int>(1, 0));
        }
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
        Buffer<cl_int> full_dev(context);
        full_dev.upload(queue, std::vector<cl_int>(cells, 0));
        status_dev.upload(queue, std::vector<cl_int>(2, 0));

        const std::string options = build_options(limits, stage);
        // A launch of `kernel` in sweep `sweep` over `count` cells from colour_cells[offset] (a
        // colour's cells, or every cell for the detection kernel) with `arguments` after the
        // common ones.
        auto launch_cells = [&](cl_kernel kernel, std::size_t sweep, std::size_t offset,
                                std::size_t count,
                                const std::function<void(KernelArgs&)>& arguments) {
            KernelArgs args(kernel);
            args.buffer(slots.positions)
                .buffer(slots.normals)
                .buffer(slots.directions)
                .buffer(slots.roof_blocks)
                .buffer(slots.on_line)
                .buffer(slots.flags)
                .value(static_cast<std::int32_t>(stride))
                .buffer(start_dev)
                .buffer(capacity_dev)
                .buffer(count_dev)
                .buffer(block_dev)
                .buffer(corner_dev)
                .buffer(colours_dev)
                .value(static_cast<std::int32_t>(offset))
                .value(static_cast<std::int32_t>(count))
                .value(static_cast<float>(width))
                .value(static_cast<std::int32_t>(sweep))
                .buffer(counters_dev)
                .buffer(status_dev)
                .buffer(slots.roots)
                .buffer(full_dev);
            arguments(args);
            session.enqueue(kernel, count);
        };
        cl_kernel kernel = session.kernel(stage.kernel, options);
        auto launch = [&](std::size_t sweep, int colour) {
            const std::size_t offset = grid.colour_offset(colour);
            launch_cells(kernel, sweep, offset, grid.colour_offset(colour + 1) - offset,
                         stage.arguments);
        };
        if (!stage.detect_kernel.empty() && detected.empty()) {
            const auto detect_start = Clock::now();
            launch_cells(session.kernel(stage.detect_kernel, options), 0, 0, cells,
                         stage.detect_arguments);
            const bool complete = status_dev.download(queue)[0] == 0;
            detection_seconds = seconds_since(detect_start);
            const std::vector<cl_uchar> flags = slots.flags.download(queue);
            if (complete) {
                detected.resize(n);
                for (std::size_t i = 0; i < n; ++i) detected[i] = flags[slot_of[i]];
            }
            // Feature enhancing inserts around the points detection found, about 6 each on
            // the city tile, most in the feature point's cell: room for 8 a feature there and
            // 2 in each neighbour, set once, before the first sweep.
            if (run == 0 && stage.room_per_feature > 0) {
                bool grown = false;
                for (std::size_t c = 0; c < cells; ++c) {
                    int features = 0;
                    const auto first = static_cast<std::size_t>(grid.start()[c]);
                    for (std::size_t k = 0; k < static_cast<std::size_t>(grid.count()[c]); ++k) {
                        features += (flags[first + k] & kSlotFeature) != 0 ? 1 : 0;
                    }
                    if (features == 0) continue;
                    grown = true;
                    const CellPlace place = grid.places()[c];
                    for (int dy = -1; dy <= 1; ++dy) {
                        for (int dx = -1; dx <= 1; ++dx) {
                            const bool own = dx == 0 && dy == 0;
                            limits.room.grown[{place.first + dx, place.second + dy}] +=
                                (own ? 4 : 1) * stage.room_per_feature * features;
                        }
                    }
                }
                if (grown) continue;
            }
        }
        cl_int overflow = 0, inserted_before = 0;
        std::vector<UpsamplingRound> rounds;
        for (std::size_t sweep = 0;; ++sweep) {
            const auto sweep_start = Clock::now();
            for (int colour = 0; colour < ColourGrid::kColours; ++colour) {
                launch(sweep, colour);
                meter.update((static_cast<double>(sweep) + (colour + 1) / 9.0) /
                             (static_cast<double>(sweep) + 2.0));
            }
            const std::vector<cl_int> status = status_dev.download(queue);
            rounds.push_back({static_cast<std::size_t>(ColourGrid::kColours),
                              static_cast<std::size_t>(status[1] - inserted_before),
                              seconds_since(sweep_start)});
            overflow = status[0];
            // A run that only found full cells goes on to the end, void: what the later
            // generations insert (and where it overflows) shows only then, so the one rerun can
            // give room to every cell at once. Any other overflow stopped a work-item: no use
            // going on.
            if ((overflow & ~kOverflowCapacity) != 0 || status[1] == inserted_before) break;
            inserted_before = status[1];
        }
        if (overflow != 0) {
            if (run + 1 >= kMostRuns) {
                throw Error(stage.kernel + ": the engine ran out of room " +
                            std::to_string(kMostRuns) + " times (overflow bits " +
                            std::to_string(overflow) + ")");
            }
            if (overflow & kOverflowPrivate) {
                if (limits.neighbours >= kMostNeighbours) {
                    throw Error(stage.kernel + ": more than " + std::to_string(kMostNeighbours) +
                                " points lie within reach of one point; the engine's "
                                "kernel holds no more (refine with --backend serial)");
                }
                limits.neighbours *= 2;
                limits.tried *= 2;
            }
            // A full cell gets 4 times the insertions it refused and 32 slots more, its
            // neighbours twice that many and 16 more: insertions crowd near features, what a void
            // run refused is a lower bound of what a complete one inserts, and the chains a full
            // cell cut would have run on into its neighbours (given only what it refused, a
            // neighbour filled up in the rerun instead: a third run, at gamma_max 2.5 gamma on the
            // 1M tile).
            if (overflow & kOverflowCapacity) {
                const std::vector<cl_int> refused = full_dev.download(queue);
                for (std::size_t c = 0; c < cells; ++c) {
                    if (refused[c] == 0) continue;
                    const CellPlace place = grid.places()[c];
                    for (int dy = -1; dy <= 1; ++dy) {
                        for (int dx = -1; dx <= 1; ++dx) {
                            const bool own = dx == 0 && dy == 0;
                            limits.room.grown[{place.first + dx, place.second + dy}] +=
                                own ? 4 * refused[c] + 32 : 2 * refused[c] + 16;
                        }
                    }
                }
            }
            if (overflow & kOverflowOutside) ++limits.room.ring;
            continue;
        }
        if (stage.flags_out != nullptr) {
            const std::vector<cl_uchar> flags = slots.flags.download(queue);
            stage.flags_out->resize(n);
            for (std::size_t i = 0; i < n; ++i) (*stage.flags_out)[i] = flags[slot_of[i]];
        }
        if (stage.detection_seconds_out != nullptr) {
            *stage.detection_seconds_out = detection_seconds;
        }
        PassCounts counts =
            append_inserted(queue, cloud, directions, grid, count_dev.download(queue), slots,
                            counters_dev.download(queue), stage);
        counts.rounds = std::move(rounds);
        return counts;
    }
}

}  // namespace lidar_refine::opencl
