#pragma once
// The bilateral weights of paper Eq. 4, shared by the reference passes only.

#include <Eigen/Core>
#include <cmath>

namespace lidar_refine::reference {

/// Spatial weight f(d) = exp(-d^2 / sigma_f^2); d and sigma_f in metres.
inline double spatial_weight(double distance, double sigma_f) {
    return std::exp(-(distance * distance) / (sigma_f * sigma_f));
}

/// Influence weight g(t) = exp(-(t / (1 - cos sigma_g))^2) for a difference t = 1 - <a, b>.
class InfluenceWeight {
  public:
    explicit InfluenceWeight(double sigma_g_radians) : scale_(1.0 - std::cos(sigma_g_radians)) {}
    double operator()(double difference) const {
        const double t = difference / scale_;
        return std::exp(-t * t);
    }

  private:
    double scale_;
};

/// v / |v|, or zero when |v| <= 1e-12: for dimensionless, near-unit vectors (directions).
template <typename Vector>
Vector normalised_or_zero(const Vector& v) {
    const double norm = v.norm();
    return norm > 1e-12 ? Vector(v / norm) : Vector(Vector::Zero());
}

}  // namespace lidar_refine::reference
