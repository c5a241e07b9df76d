#pragma once
// The serial reference backend: double precision, written from the paper's equations. Each
// member is defined in its stage's file, host/reference/<stage>_reference.cpp (up-sampling in
// host/reference/upsampling/). The files share only bilateral.hpp's weight functions and never
// any code with the OpenCL kernels, because they are the oracle those kernels are tested
// against. Each smoothing pass writes only its own output element per point, so
// parallel_for_chunks over the points computes exactly the serial result.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "pipeline/compute_backend.hpp"

namespace lidar_refine::reference {

class ReferenceBackend final : public ComputeBackend {
  public:
    std::string name() const override { return "reference"; }

    void estimate_normals(const std::vector<Eigen::Vector3d>& positions,
                          const NeighbourLists& neighbours,
                          std::vector<Eigen::Vector3d>& normals_out) override;
    void detect_boundary(const std::vector<Eigen::Vector3d>& positions,
                         const std::vector<Eigen::Vector3d>& normals,
                         const NeighbourLists& neighbours, const BoundaryParams& params,
                         BoundaryDetection& out) override;
    void smooth_normals(const std::vector<Eigen::Vector3d>& positions,
                        const std::vector<Eigen::Vector3d>& normals_in,
                        const NeighbourLists& neighbours, const NormalSmoothingParams& params,
                        std::vector<Eigen::Vector3d>& normals_out) override;
    void smooth_positions(const std::vector<Eigen::Vector3d>& positions_in,
                          const std::vector<Eigen::Vector3d>& normals,
                          const NeighbourLists& neighbours, const PositionSmoothingParams& params,
                          std::vector<Eigen::Vector3d>& positions_out) override;
    void estimate_boundary_directions(const std::vector<Eigen::Vector3d>& positions,
                                      const NeighbourLists& neighbours,
                                      std::vector<Eigen::Vector3d>& directions_out) override;
    void smooth_boundary_directions(const std::vector<Eigen::Vector3d>& positions,
                                    const std::vector<Eigen::Vector3d>& directions_in,
                                    const NeighbourLists& xy_neighbours,
                                    const NeighbourLists& block_neighbours,
                                    const BoundaryDirectionSmoothingParams& params,
                                    std::vector<Eigen::Vector3d>& directions_out) override;
    void smooth_boundary_positions(const std::vector<Eigen::Vector3d>& positions_in,
                                   const std::vector<Eigen::Vector3d>& normals,
                                   const std::vector<Eigen::Vector3d>& directions,
                                   const NeighbourLists& xy_neighbours,
                                   const NeighbourLists& block_neighbours,
                                   const BoundaryPositionSmoothingParams& params,
                                   std::vector<Eigen::Vector3d>& positions_out) override;
    void follow_interior(const std::vector<Eigen::Vector3d>& before,
                         const std::vector<Eigen::Vector3d>& after,
                         const NeighbourLists& boundary_neighbours,
                         std::vector<Eigen::Vector3d>& positions_out,
                         std::vector<std::uint8_t>& followed_out) override;

    PassCounts upsample_interior(PointCloud& cloud, const GapFillRule& rule) override;
    PassCounts upsample_boundary(PointCloud& cloud, std::vector<Eigen::Vector3d>& directions,
                                 const GapFillRule& rule) override;
    FeatureCounts enhance_features(PointCloud& cloud, std::vector<Eigen::Vector3d>& directions,
                                   double detect_radius, double sigma_g,
                                   const GapFillRule& interior,
                                   const GapFillRule& boundary) override;
};

}  // namespace lidar_refine::reference
