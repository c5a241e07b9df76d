#pragma once
// The local gap detectors of the up-sampling step (algorithm.md 3.1-3.3): the angular gaps of a
// neighbourhood projected on a tangent plane, and the 1D "side" test along a boundary
// direction. Serial reference only; the OpenCL kernels have their own.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "neighbours/neighbours.hpp"

namespace lidar_refine::reference {

/// Gaps larger than theta_c by less than this (radians) stay closed, so that a regular grid,
/// whose neighbours lie exactly 90 degrees apart, does not open a gap through rounding.
inline constexpr double kGapTolerance = 1e-9;

/// Squared radius of an inclusive neighbourhood with a relative slack of 1e-9: points
/// inserted exactly gamma apart (the base point rule puts them there) stay neighbours despite
/// rounding, so a filled line or lattice is not filled again.
inline double inclusive_radius_sq(double radius) { return radius * radius * (1.0 + 1e-9); }

/// Orthonormal frame of a tangent plane: u, v, n right-handed.
struct TangentFrame {
    Eigen::Vector3d u;
    Eigen::Vector3d v;
};

/// algorithm.md section 1: u = normalised projection of the x-axis onto the plane of `normal` (of
/// the y-axis where the normal is nearly along x), v = normal x u.
TangentFrame tangent_frame(const Eigen::Vector3d& normal);

/// One angular gap between consecutive projected neighbours, counterclockwise from `from` to
/// `to` (cloud indices; -1 for both when the neighbourhood is empty, equal when it holds one).
struct AngularGap {
    double size = 0.0;   ///< radians, in [0, 2 pi]
    double start = 0.0;  ///< angle of `from`, radians in [-pi, pi]
    std::int64_t from = -1;
    std::int64_t to = -1;

    /// Whether `angle` lies inside the gap, more than `margin` radians from both of its edges.
    bool admits(double angle, double margin) const;
};

/// The angular gaps of the neighbours of `centre` projected on `frame`, largest first (ties:
/// lower `from` first). Neighbours whose projection lies within sqrt(coincident_sq) of the
/// centre have no direction and are left out; an empty neighbourhood is one gap of 2 pi.
class AngularGaps {
  public:
    void compute(const Eigen::Vector3d& centre, const TangentFrame& frame,
                 const std::vector<Eigen::Vector3d>& positions,
                 const std::vector<Neighbour>& neighbours, double coincident_sq);

    const std::vector<AngularGap>& gaps() const { return gaps_; }
    /// Size of the largest gap, radians (2 pi for an empty neighbourhood).
    double largest() const { return gaps_.front().size; }

  private:
    struct Ray {
        double angle;
        std::uint32_t index;
    };
    std::vector<Ray> rays_;
    std::vector<AngularGap> gaps_;
};

/// Angle of the projection of `offset` on `frame`, radians in [-pi, pi]; NaN when the
/// projection is shorter than sqrt(coincident_sq).
double projected_angle(const Eigen::Vector3d& offset, const TangentFrame& frame,
                       double coincident_sq);

/// The 1D counterpart of an angular gap (algorithm.md 3.2): `offset` lies on side `sign` (+1 or -1)
/// of a boundary line with unit direction `direction` when its angle to sign * direction is at most
/// half_angle (radians), i.e. <offset, sign d> >= cos(half_angle) |offset|.
bool on_side(const Eigen::Vector3d& offset, const Eigen::Vector3d& direction, int sign,
             double cos_half_angle);

}  // namespace lidar_refine::reference
