#pragma once
// The OpenCL passes, one file each (host/opencl/*_opencl.cpp, twins of host/reference/ and of
// kernels/<stage>.cl). Each converts the Backend call's double arrays into float fields, runs
// its kernel over all points, and converts the result back. Displacements come back as float
// offsets that are added to the double positions on the host (SPEC D1).

#include <CL/cl.h>

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "lidar_refine/backend.hpp"
#include "opencl/session.hpp"
#include "opencl/transfer.hpp"

namespace lidar_refine::opencl {

/// Device buffers reused by every pass of one backend, so repeated passes allocate nothing.
/// All point fields share one capacity, hence one stride for the kernels.
struct Workspace {
    explicit Workspace(cl_context context);

    /// Gives every point field room for `count` points (the same stride for all) and sets
    /// their sizes to `count`.
    void prepare(cl_command_queue queue, std::size_t count);
    int stride() const { return positions.stride(); }

    PointField positions;  ///< 6 components: hi/lo positions (kernels/common.clh)
    PointField vectors_a;  ///< 3 components: normals or directions (input)
    PointField vectors_b;  ///< 3 components: a second input (directions, boundary moves)
    PointField vectors_out;
    DeviceLists lists_a;
    DeviceLists lists_b;
    Buffer<cl_int> ints_in;   ///< per-point int input
    Buffer<cl_int> ints_out;  ///< per-point int output
    Buffer<float> floats_a;   ///< per-point float output
    Buffer<float> floats_b;   ///< per-point float output
    Buffer<cl_uchar> flags;   ///< per-point flag output
};

void estimate_normals(Session& session, Workspace& ws,
                      const std::vector<Eigen::Vector3d>& positions,
                      const NeighbourLists& neighbours, std::vector<Eigen::Vector3d>& normals_out);

void detect_boundary(Session& session, Workspace& ws, const std::vector<Eigen::Vector3d>& positions,
                     const std::vector<Eigen::Vector3d>& normals, const NeighbourLists& neighbours,
                     const BoundaryParams& params, BoundaryDetection& out);

void smooth_normals(Session& session, Workspace& ws, const std::vector<Eigen::Vector3d>& positions,
                    const std::vector<Eigen::Vector3d>& normals_in,
                    const NeighbourLists& neighbours, const NormalSmoothingParams& params,
                    std::vector<Eigen::Vector3d>& normals_out);

void smooth_positions(Session& session, Workspace& ws,
                      const std::vector<Eigen::Vector3d>& positions_in,
                      const std::vector<Eigen::Vector3d>& normals, const NeighbourLists& neighbours,
                      const PositionSmoothingParams& params,
                      std::vector<Eigen::Vector3d>& positions_out);

void estimate_boundary_directions(Session& session, Workspace& ws,
                                  const std::vector<Eigen::Vector3d>& positions,
                                  const NeighbourLists& neighbours,
                                  std::vector<Eigen::Vector3d>& directions_out);

void smooth_boundary_directions(Session& session, Workspace& ws,
                                const std::vector<Eigen::Vector3d>& positions,
                                const std::vector<Eigen::Vector3d>& directions_in,
                                const NeighbourLists& xy_neighbours,
                                const NeighbourLists& block_neighbours,
                                const BoundaryDirectionSmoothingParams& params,
                                std::vector<Eigen::Vector3d>& directions_out);

void smooth_boundary_positions(
    Session& session, Workspace& ws, const std::vector<Eigen::Vector3d>& positions_in,
    const std::vector<Eigen::Vector3d>& normals, const std::vector<Eigen::Vector3d>& directions,
    const NeighbourLists& xy_neighbours, const NeighbourLists& block_neighbours,
    const BoundaryPositionSmoothingParams& params, std::vector<Eigen::Vector3d>& positions_out);

void follow_interior(Session& session, Workspace& ws, const std::vector<Eigen::Vector3d>& before,
                     const std::vector<Eigen::Vector3d>& after,
                     const NeighbourLists& boundary_neighbours,
                     std::vector<Eigen::Vector3d>& positions_out,
                     std::vector<std::uint8_t>& followed_out);

/// 1 / sigma^2 for the spatial weight and 1 / (1 - cos sigma_g) for the influence weight, as the
/// kernels take them (common.clh).
float inverse_square(double sigma);
float inverse_influence_scale(double sigma_g_deg);

}  // namespace lidar_refine::opencl
