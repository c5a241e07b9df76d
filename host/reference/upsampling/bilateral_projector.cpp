// The bilateral projector of algorithm.md 3.1 and 3.2 (paper section 5.1, after Huang et al. 2013).

#include "reference/upsampling/bilateral_projector.hpp"

#include <cmath>
#include <limits>

#include "reference/upsampling/upsampling_reference.hpp"

namespace lidar_refine::reference {
namespace {

// A weight sum below this carries no information (every neighbour's g or f underflowed).
constexpr double kMinWeightSum = 1e-300;

}  // namespace

BilateralProjector::BilateralProjector(const InsertionState& state, const ProjectorParams& params)
    : state_(state), params_(params), influence_(params.sigma_g) {}

std::pair<double, double> BilateralProjector::surface_offsets(
    const Eigen::Vector3d& base, const Eigen::Vector3d& normal_p,
    const Eigen::Vector3d& normal_q) const {
    constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
    const bool has_q = is_unit_vector(normal_q);
    state_.neighbours(base, params_.radius, found_);
    const auto& positions = state_.positions();
    const auto& normals = state_.normals();
    double weighted_p = 0.0, weights_p = 0.0, weighted_q = 0.0, weights_q = 0.0;
    for (const Neighbour& nb : found_) {
        const double f = spatial_weight(std::sqrt(nb.distance_sq), params_.sigma_f);
        const Eigen::Vector3d offset = positions[nb.index] - base;
        const Eigen::Vector3d& n_i = normals[nb.index];
        const double w_p = f * influence_(1.0 - normal_p.dot(n_i));
        weighted_p += w_p * offset.dot(normal_p);
        weights_p += w_p;
        if (has_q) {
            const double w_q = f * influence_(1.0 - normal_q.dot(n_i));
            weighted_q += w_q * offset.dot(normal_q);
            weights_q += w_q;
        }
    }
    const double along_p = weights_p > kMinWeightSum ? weighted_p / weights_p : kNaN;
    const double along_q = has_q && weights_q > kMinWeightSum ? weighted_q / weights_q : kNaN;
    return {along_p, along_q};
}

Eigen::Vector3d BilateralProjector::line_offset(const Eigen::Vector3d& base,
                                                const Eigen::Vector3d& direction,
                                                std::int32_t block) const {
    state_.boundary_neighbours(base, params_.radius, block, found_);
    const auto& positions = state_.positions();
    const auto& directions = state_.directions();
    Eigen::Vector3d weighted = Eigen::Vector3d::Zero();
    double weights = 0.0;
    for (const Neighbour& nb : found_) {
        const double w = spatial_weight(std::sqrt(nb.distance_sq), params_.sigma_f) *
                         influence_(1.0 - std::abs(direction.dot(directions[nb.index])));
        const Eigen::Vector3d e = positions[nb.index] - base;
        weighted += w * (e - e.dot(direction) * direction);
        weights += w;
    }
    if (!(weights > kMinWeightSum)) {
        return Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
    }
    return weighted / weights;
}

double magnitude_or_infinity(double x) {
    return std::isnan(x) ? std::numeric_limits<double>::infinity() : std::abs(x);
}

}  // namespace lidar_refine::reference
