// Tangent-plane angular gaps and the 1D side test of the up-sampling step (algorithm.md 3.1-3.3).

#include "reference/upsampling/gap_detector.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

namespace lidar_refine::reference {
namespace {

constexpr double kTwoPi = 6.28318530717958647692;

}  // namespace

TangentFrame tangent_frame(const Eigen::Vector3d& normal) {
    const Eigen::Vector3d axis =
        std::abs(normal.x()) > 0.9 ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitX();
    TangentFrame frame;
    frame.u = (axis - axis.dot(normal) * normal).normalized();
    frame.v = normal.cross(frame.u);
    return frame;
}

bool AngularGap::admits(double angle, double margin) const {
    if (!std::isfinite(angle)) return false;
    if (from < 0) return true;  // no neighbour: every direction is open
    double offset = std::fmod(angle - start, kTwoPi);
    if (offset < 0.0) offset += kTwoPi;
    return offset > margin && size - offset > margin;
}

void AngularGaps::compute(const Eigen::Vector3d& centre, const TangentFrame& frame,
                          const std::vector<Eigen::Vector3d>& positions,
                          const std::vector<Neighbour>& neighbours, double coincident_sq) {
    rays_.clear();
    gaps_.clear();
    for (const Neighbour& nb : neighbours) {
        const double angle = projected_angle(positions[nb.index] - centre, frame, coincident_sq);
        if (std::isfinite(angle)) rays_.push_back({angle, nb.index});
    }
    if (rays_.empty()) {
        gaps_.push_back({kTwoPi, 0.0, -1, -1});
        return;
    }
    std::sort(rays_.begin(), rays_.end(), [](const Ray& a, const Ray& b) {
        return a.angle < b.angle || (a.angle == b.angle && a.index < b.index);
    });
    for (std::size_t k = 0; k < rays_.size(); ++k) {
        const Ray& a = rays_[k];
        const bool last = k + 1 == rays_.size();
        const Ray& b = last ? rays_.front() : rays_[k + 1];
        const double size = last ? b.angle + kTwoPi - a.angle : b.angle - a.angle;
        gaps_.push_back({size, a.angle, a.index, b.index});
    }
    std::stable_sort(gaps_.begin(), gaps_.end(), [](const AngularGap& a, const AngularGap& b) {
        return a.size > b.size || (a.size == b.size && a.from < b.from);
    });
}

double projected_angle(const Eigen::Vector3d& offset, const TangentFrame& frame,
                       double coincident_sq) {
    const double x = offset.dot(frame.u), y = offset.dot(frame.v);
    if (!(x * x + y * y > coincident_sq)) return std::numeric_limits<double>::quiet_NaN();
    return std::atan2(y, x);
}

bool on_side(const Eigen::Vector3d& offset, const Eigen::Vector3d& direction, int sign,
             double cos_half_angle) {
    return sign * offset.dot(direction) >= cos_half_angle * offset.norm();
}

}  // namespace lidar_refine::reference
