#pragma once
// The decisions two correct backends may take differently, computed in double from the
// reference's inputs: a point whose decision statistic lies within rounding of its threshold is
// excluded by rule (docs/algorithm.md section 4, "Validation"), as the equivalence test does.
// Bands: pipeline/equivalence_tolerances.hpp.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "lidar_refine/params.hpp"
#include "lidar_refine/stages.hpp"
#include "neighbours/neighbours.hpp"

namespace lidar_refine::cli {

/// Per point, whether the plane choice of the normal estimation (algorithm.md D3: the PCA plane
/// of the point or of a neighbour in its row with the lowest residual plus squared distance) is a
/// near tie: a plane whose normal differs from the winner's by more than `angle_deg` (degrees)
/// scores within `band` (square metres) of it.
std::vector<bool> plane_choice_ties(const std::vector<Eigen::Vector3d>& positions,
                                    const NeighbourLists& lists, double band, double angle_deg);

/// Whether the boundary decision at point i is within the band of a threshold: the reference's
/// largest gap near theta_c, or its centroid offset near its threshold when that test is on.
bool boundary_decision_is_borderline(const BoundaryDetection& reference,
                                     const BoundaryParams& params, std::size_t i);

/// Whether the interior follow-up of point q (|q - b| < |v_b| and <v_b, q - b> > 0 for a b of its
/// row) is within `band` metres (times |v_b|) of either test for some candidate that moved.
bool follow_decision_is_borderline(const std::vector<Eigen::Vector3d>& before,
                                   const std::vector<Eigen::Vector3d>& after,
                                   const NeighbourLists& lists, std::size_t q, double band);

/// Angle between two vectors in degrees (0 when both are zero, 180 when only one is).
double angle_between_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b);

/// Angle between the lines along a and b in degrees (sign-free).
double line_angle_between_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b);

}  // namespace lidar_refine::cli
