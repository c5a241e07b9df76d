#pragma once
// The serial reference passes, one file each (host/reference/*_reference.cpp). Double precision,
// written from the paper's equations; they share only bilateral.hpp's weight functions and never
// any code with the OpenCL kernels, because they are the oracle those kernels are tested
// against. Each writes only its own output element per point, so parallel_for_chunks over the
// points computes exactly the serial result.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "lidar_refine/backend.hpp"

namespace lidar_refine::reference {

void estimate_normals(const std::vector<Eigen::Vector3d>& positions,
                      const NeighbourLists& neighbours, std::vector<Eigen::Vector3d>& normals_out);

void detect_boundary(const std::vector<Eigen::Vector3d>& positions,
                     const std::vector<Eigen::Vector3d>& normals, const NeighbourLists& neighbours,
                     const BoundaryParams& params, BoundaryDetection& out);

void smooth_normals(const std::vector<Eigen::Vector3d>& positions,
                    const std::vector<Eigen::Vector3d>& normals_in,
                    const NeighbourLists& neighbours, const NormalSmoothingParams& params,
                    std::vector<Eigen::Vector3d>& normals_out);

void smooth_positions(const std::vector<Eigen::Vector3d>& positions_in,
                      const std::vector<Eigen::Vector3d>& normals, const NeighbourLists& neighbours,
                      const PositionSmoothingParams& params,
                      std::vector<Eigen::Vector3d>& positions_out);

void estimate_boundary_directions(const std::vector<Eigen::Vector3d>& positions,
                                  const NeighbourLists& neighbours,
                                  std::vector<Eigen::Vector3d>& directions_out);

void smooth_boundary_directions(const std::vector<Eigen::Vector3d>& positions,
                                const std::vector<Eigen::Vector3d>& directions_in,
                                const NeighbourLists& xy_neighbours,
                                const NeighbourLists& block_neighbours,
                                const BoundaryDirectionSmoothingParams& params,
                                std::vector<Eigen::Vector3d>& directions_out);

void smooth_boundary_positions(const std::vector<Eigen::Vector3d>& positions_in,
                               const std::vector<Eigen::Vector3d>& normals,
                               const std::vector<Eigen::Vector3d>& directions,
                               const NeighbourLists& xy_neighbours,
                               const NeighbourLists& block_neighbours,
                               const BoundaryPositionSmoothingParams& params,
                               std::vector<Eigen::Vector3d>& positions_out);

void follow_interior(const std::vector<Eigen::Vector3d>& before,
                     const std::vector<Eigen::Vector3d>& after,
                     const NeighbourLists& boundary_neighbours,
                     std::vector<Eigen::Vector3d>& positions_out,
                     std::vector<std::uint8_t>& followed_out);

}  // namespace lidar_refine::reference
