// algorithm.md D3: PCA normals on the device: a plane per point (kernels/normal_estimation.cl),
// then the best fitting plane of each point's neighbourhood (kernels/best_plane.cl).
#include <utility>

#include "opencl/opencl_backend.hpp"

namespace lidar_refine::opencl {

void OpenClBackend::estimate_normals(const std::vector<Eigen::Vector3d>& positions,
                                     const NeighbourLists& neighbours,
                                     std::vector<Eigen::Vector3d>& normals_out) {
    cl_command_queue queue = begin_pass(positions);
    upload_rows(queue, neighbours, positions.size(), "normals: neighbour lists", workspace_.lists_a,
                holders_.lists_a);
    run_normal_estimation(positions, normals_out);
}

void OpenClBackend::estimate_normals_consuming(const std::vector<Eigen::Vector3d>& positions,
                                               NeighbourLists&& neighbours,
                                               std::vector<Eigen::Vector3d>& normals_out) {
    cl_command_queue queue = begin_pass(positions);
    // The host's rows go as they reach the device.
    upload_rows_releasing(queue, std::move(neighbours), positions.size(),
                          "normals: neighbour lists", workspace_.lists_a, holders_.lists_a);
    run_normal_estimation(positions, normals_out);
    // Nothing after reads these rows: their capacity is not kept for the next stage's.
    workspace_.lists_a.release();
}

void OpenClBackend::run_normal_estimation(const std::vector<Eigen::Vector3d>& positions,
                                          std::vector<Eigen::Vector3d>& normals_out) {
    const std::size_t n = positions.size();
    cl_command_queue queue = session_.queue();
    workspace_.floats_a.resize(queue, n);
    cl_kernel kernel = session_.kernel("normal_estimation");
    KernelArgs(kernel)
        .points(workspace_.positions, n)
        .lists(workspace_.lists_a)
        .field(workspace_.vectors_a)
        .field(workspace_.vectors_b)
        .buffer(workspace_.floats_a);
    session_.enqueue(kernel, n);
    cl_kernel choose = session_.kernel("best_plane");
    KernelArgs(choose)
        .points(workspace_.positions, n)
        .lists(workspace_.lists_a)
        .field(workspace_.vectors_a)
        .field(workspace_.vectors_b)
        .buffer(workspace_.floats_a)
        .field(workspace_.vectors_out);
    run_pass(choose, n, normals_out);
}

}  // namespace lidar_refine::opencl
