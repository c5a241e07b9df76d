// algorithm.md section 1 + D5: boundary detection on the device (kernels/boundary_detection.cl).
#include <utility>

#include "core/parallel.hpp"
#include "opencl/opencl_backend.hpp"

namespace lidar_refine::opencl {
namespace {

// Per row, how many leading candidates lie within r. The host built the rows in double and
// sorted them by distance, so "within r" is a prefix, decided here once in double: a candidate
// at distance r (common on grids, where r = 2 s) cannot flip in float32.
std::vector<cl_int> radius_prefix_counts(const std::vector<Eigen::Vector3d>& positions,
                                         const NeighbourLists& neighbours, double radius) {
    const double r_sq = radius * radius;
    std::vector<cl_int> counts(positions.size(), 0);
    parallel_for_each_point(positions.size(), [&](std::size_t i) {
        cl_int within = 0;
        for (const std::int32_t* j = neighbours.begin(i); j != neighbours.end(i); ++j) {
            if ((positions[static_cast<std::size_t>(*j)] - positions[i]).squaredNorm() > r_sq) {
                break;
            }
            ++within;
        }
        counts[i] = within;
    });
    return counts;
}

}  // namespace

void OpenClBackend::detect_boundary(const std::vector<Eigen::Vector3d>& positions,
                                    const std::vector<Eigen::Vector3d>& normals,
                                    const NeighbourLists& neighbours, const BoundaryParams& params,
                                    BoundaryDetection& out) {
    run_boundary_detection(positions, normals, neighbours, nullptr, params, out);
}

void OpenClBackend::detect_boundary_consuming(const std::vector<Eigen::Vector3d>& positions,
                                              const std::vector<Eigen::Vector3d>& normals,
                                              NeighbourLists&& neighbours,
                                              const BoundaryParams& params,
                                              BoundaryDetection& out) {
    run_boundary_detection(positions, normals, neighbours, &neighbours, params, out);
}

void OpenClBackend::run_boundary_detection(const std::vector<Eigen::Vector3d>& positions,
                                           const std::vector<Eigen::Vector3d>& normals,
                                           const NeighbourLists& neighbours,
                                           NeighbourLists* release, const BoundaryParams& params,
                                           BoundaryDetection& out) {
    const std::size_t n = positions.size();
    require_size("detect_boundary: normals", normals.size(), n);
    cl_command_queue queue = begin_pass(positions);
    workspace_.ints_in.upload(queue, radius_prefix_counts(positions, neighbours, params.radius));
    if (release != nullptr) {
        // The host's rows go as they reach the device.
        upload_rows_releasing(queue, std::move(*release), n, "detect_boundary: neighbour lists",
                              workspace_.lists_a, holders_.lists_a);
    } else {
        upload_rows(queue, neighbours, n, "detect_boundary: neighbour lists", workspace_.lists_a,
                    holders_.lists_a);
    }
    upload_field(queue, normals, workspace_.vectors_a, holders_.vectors_a);
    workspace_.flags.resize(queue, n);
    workspace_.floats_a.resize(queue, n);
    workspace_.floats_b.resize(queue, n);
    workspace_.ints_out.resize(queue, n);
    cl_kernel kernel = session_.kernel("boundary_detection");
    KernelArgs(kernel)
        .points(workspace_.positions, n)
        .field(workspace_.vectors_a)
        .lists(workspace_.lists_a)
        .buffer(workspace_.ints_in)
        .value(static_cast<float>(params.height_tolerance))
        .value(static_cast<float>(1e-18 * params.radius * params.radius))
        .value(static_cast<std::int32_t>(params.min_neighbours))
        .value(static_cast<float>(params.theta_c()))
        .value(static_cast<float>(params.centroid_offset))
        .buffer(workspace_.flags)
        .buffer(workspace_.floats_a)
        .buffer(workspace_.floats_b)
        .buffer(workspace_.ints_out);
    session_.enqueue(kernel, n);
    const std::vector<cl_uchar> flags = workspace_.flags.download(queue);
    const std::vector<float> gaps = workspace_.floats_a.download(queue);
    const std::vector<float> offsets = workspace_.floats_b.download(queue);
    const std::vector<cl_int> kept = workspace_.ints_out.download(queue);
    out.flags.assign(flags.begin(), flags.end());
    out.largest_gap.assign(gaps.begin(), gaps.end());
    out.centroid_offset.assign(offsets.begin(), offsets.end());
    out.kept_count.assign(kept.begin(), kept.end());
    // The candidate rows are the step's largest lists; no later pass reads them, and keeping
    // the slot's capacity would hold them through the smoothing stages.
    if (release != nullptr) workspace_.lists_a.release();
}

}  // namespace lidar_refine::opencl
