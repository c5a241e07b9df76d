#include "render/camera.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "core/constants.hpp"

namespace lidar_refine::render {
namespace {

constexpr int kMinPanelHeight = 16;

double radians(double degrees) { return degrees * kPi / 180.0; }

}  // namespace

Camera::Camera(const ViewAngles& angles, const WorldBox& box, int panel_width, int max_height,
               int margin)
    : panel_width_(panel_width) {
    const double az = radians(angles.azimuth_deg);
    const double el = radians(angles.elevation_deg);
    forward_ =
        Eigen::Vector3d(std::cos(el) * std::sin(az), std::cos(el) * std::cos(az), -std::sin(el));
    // Right is horizontal and depends on the azimuth alone, so the top view (elevation 90) is
    // the limit of the oblique ones instead of a special case.
    right_ = Eigen::Vector3d(std::cos(az), -std::sin(az), 0.0);
    up_ = right_.cross(forward_).normalized();
    centre_ = 0.5 * (box.min + box.max);

    double u_low = std::numeric_limits<double>::infinity();
    double u_high = -u_low;
    double v_low = u_low;
    double v_high = -u_low;
    for (int corner = 0; corner < 8; ++corner) {
        const Eigen::Vector3d p((corner & 1) ? box.max.x() : box.min.x(),
                                (corner & 2) ? box.max.y() : box.min.y(),
                                (corner & 4) ? box.max.z() : box.min.z());
        const Eigen::Vector3d d = p - centre_;
        u_low = std::min(u_low, d.dot(right_));
        u_high = std::max(u_high, d.dot(right_));
        v_low = std::min(v_low, d.dot(up_));
        v_high = std::max(v_high, d.dot(up_));
    }
    double across = u_high - u_low;
    double tall = v_high - v_low;
    // A point, or points that project onto one: nothing sets the scale, so show a metre.
    if (!(std::max(across, tall) > 1e-9)) {
        across = 1.0;
        tall = 1.0;
    }
    const double usable_width = std::max(1, panel_width - 2 * margin);
    const double usable_height = std::max(1, max_height - 2 * margin);
    scale_ = std::min(across > 0.0 ? usable_width / across : std::numeric_limits<double>::max(),
                      tall > 0.0 ? usable_height / tall : std::numeric_limits<double>::max());
    const double drawn_height = std::ceil(tall * scale_) + 2.0 * margin;
    panel_height_ = std::clamp(static_cast<int>(drawn_height), kMinPanelHeight, max_height);
    // The box's projection may sit off its centre's; centre the projection instead.
    centre_ += 0.5 * (u_low + u_high) * right_ + 0.5 * (v_low + v_high) * up_;
}

ScreenPoint Camera::project(const Eigen::Vector3d& reference, const Eigen::Vector3d& offset) const {
    const Eigen::Vector3d d = (reference - centre_) + offset;
    ScreenPoint p;
    p.x = 0.5 * panel_width_ + d.dot(right_) * scale_;
    p.y = 0.5 * panel_height_ - d.dot(up_) * scale_;
    p.depth = d.dot(forward_);
    return p;
}

}  // namespace lidar_refine::render
