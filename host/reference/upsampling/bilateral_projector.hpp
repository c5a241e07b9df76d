#pragma once
// The edge-aware bilateral projector (EAR, Huang et al. 2013) of the up-sampling step: how far
// a base point must move to reach the bilaterally averaged surface (algorithm.md 3.1) or boundary
// line (algorithm.md 3.2) under a candidate normal or direction.

#include <Eigen/Core>
#include <cstdint>
#include <utility>
#include <vector>

#include "neighbours/neighbours.hpp"
#include "reference/bilateral.hpp"
#include "reference/upsampling/insertion_state.hpp"

namespace lidar_refine::reference {

/// The projector's neighbourhood and weights: radius gamma_max and sigma_f in metres (D9:
/// sigma_f = gamma_max / 2), influence angle in radians.
struct ProjectorParams {
    double radius = 0.0;
    double sigma_f = 0.0;
    double sigma_g = 0.0;
};

class BilateralProjector {
  public:
    BilateralProjector(const InsertionState& state, const ProjectorParams& params);

    /// algorithm.md 3.1: d(n) = sum_i w_i <p_i - base, n> / sum_i w_i over every point within
    /// params.radius of `base`, w_i = f(|base - p_i|) g(1 - <n, n_i>), in metres along n, for
    /// n = normal_p and n = normal_q (the two candidates of an insertion) from one neighbourhood
    /// query, each f computed once. NaN where every weight vanishes, and for normal_q when it is
    /// not a unit vector.
    std::pair<double, double> surface_offsets(const Eigen::Vector3d& base,
                                              const Eigen::Vector3d& normal_p,
                                              const Eigen::Vector3d& normal_q) const;

    /// algorithm.md 3.2: the bilateral average of the offsets from `base` to the lines through the
    /// boundary points of `block` within params.radius, each line along `direction`:
    /// e_i = (b_i - base) - <b_i - base, d> d, w_i = f(|base - b_i|) g(1 - |<d, d_i>|)
    /// (directions are sign-free). Metres; NaN components when every weight vanishes.
    Eigen::Vector3d line_offset(const Eigen::Vector3d& base, const Eigen::Vector3d& direction,
                                std::int32_t block) const;

  private:
    const InsertionState& state_;
    ProjectorParams params_;
    InfluenceWeight influence_;
    mutable std::vector<Neighbour> found_;
};

/// |x| with NaN read as +infinity, so that a projection without weights never wins a
/// comparison.
double magnitude_or_infinity(double x);

}  // namespace lidar_refine::reference
