#pragma once
// The orthographic camera of `lidar-refine render`: a view direction from azimuth and
// elevation, fitted so that a bounding box fills a panel of the picture.

#include <Eigen/Core>

namespace lidar_refine::render {

/// Where the camera looks from, in degrees.
struct ViewAngles {
    /// Compass heading the camera looks toward, clockwise from north (+y): 0 looks north (the
    /// camera stands south of the scene, east on the right), 90 looks east.
    double azimuth_deg = 30.0;
    /// Angle above the horizon, (0, 90]; 90 looks straight down.
    double elevation_deg = 35.0;
};

/// The top view: straight down, north up, east right.
inline ViewAngles top_view() { return {0.0, 90.0}; }

/// An axis-aligned box in world coordinates, metres.
struct WorldBox {
    Eigen::Vector3d min = Eigen::Vector3d::Constant(0.0);
    Eigen::Vector3d max = Eigen::Vector3d::Constant(0.0);
};

/// A pixel position (x right, y down, in pixels of the panel) and a depth (metres; larger is
/// farther from the camera).
struct ScreenPoint {
    double x = 0.0;
    double y = 0.0;
    double depth = 0.0;
};

class Camera {
  public:
    /// A camera looking from `angles` whose picture of `box` fills `panel_width` pixels across
    /// (less `margin` on each side); the panel's height follows from the box's aspect, between
    /// 16 pixels and `max_height`; when the box would be taller than that, it is scaled down
    /// and centred. A box of zero size gets a 1 m field of view.
    Camera(const ViewAngles& angles, const WorldBox& box, int panel_width, int max_height,
           int margin);

    int panel_width() const { return panel_width_; }
    int panel_height() const { return panel_height_; }
    /// Pixels per metre.
    double scale() const { return scale_; }
    /// The direction the camera looks along (unit, world).
    const Eigen::Vector3d& forward() const { return forward_; }

    /// `world` (metres) in panel pixels. `world` is given as an offset from `reference`, a
    /// point near it, so that UTM-size coordinates keep their precision.
    ScreenPoint project(const Eigen::Vector3d& reference, const Eigen::Vector3d& offset) const;

  private:
    Eigen::Vector3d right_;
    Eigen::Vector3d up_;
    Eigen::Vector3d forward_;
    Eigen::Vector3d centre_;  // world point at the panel's centre
    double scale_ = 1.0;
    int panel_width_ = 0;
    int panel_height_ = 0;
};

}  // namespace lidar_refine::render
