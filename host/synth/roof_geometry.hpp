#pragma once
// Analytic roof geometry of the synthetic scenes: planar faces over x-y polygons, circular
// holes, and exact distances to them. Private to host/synth.

#include <Eigen/Core>
#include <vector>

namespace lidar_refine::synth {

/// The plane z = anchor.z + a (x - anchor.x) + b (y - anchor.y). Anchored near its face so
/// that UTM-size offsets do not cancel digits when it is evaluated.
struct Plane {
    Eigen::Vector3d anchor = Eigen::Vector3d::Zero();
    double a = 0.0;  ///< dz/dx
    double b = 0.0;  ///< dz/dy

    double z_at(const Eigen::Vector2d& p) const {
        return anchor.z() + a * (p.x() - anchor.x()) + b * (p.y() - anchor.y());
    }
    Eigen::Vector3d lift(const Eigen::Vector2d& p) const { return {p.x(), p.y(), z_at(p)}; }
    /// Unit normal with n_z > 0.
    Eigen::Vector3d normal() const { return Eigen::Vector3d(-a, -b, 1.0).normalized(); }
    /// The plane through three points that are not collinear in x-y.
    static Plane through(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                         const Eigen::Vector3d& p2);
    /// The horizontal plane at height z.
    static Plane flat(double z) { return Plane{Eigen::Vector3d(0.0, 0.0, z), 0.0, 0.0}; }
};

/// A circle (or disk) in x-y, metres.
struct Circle {
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();
    double radius = 0.0;
};

/// One planar patch of a roof: the part of `polygon` (a simple x-y polygon) that lies in the
/// roof's footprint, lifted onto `plane`.
struct Face {
    Plane plane;
    std::vector<Eigen::Vector2d> polygon;
};

/// One roof block: an outline (simple x-y polygon), circular holes strictly inside it that do
/// not touch each other, and faces whose polygons tile the outline.
struct Roof {
    std::vector<Eigen::Vector2d> outline;
    std::vector<Circle> holes;
    std::vector<Face> faces;

    Eigen::Vector2d lo() const;  ///< x-y bounding box of the outline
    Eigen::Vector2d hi() const;
    /// x-y area of the footprint (outline minus holes), m^2.
    double area() const;
};

/// x-y distance from `p` to the segment [a, b].
double segment_distance(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                        const Eigen::Vector2d& p);

/// Whether `p` lies in the closed polygon (points within 1e-9 m of an edge count as inside).
bool polygon_contains(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& p);

/// x-y distance from `p` to the nearest edge of a closed polygon.
double polygon_edge_distance(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& p);

/// Area of a simple polygon (positive when counter-clockwise), m^2.
double polygon_signed_area(const std::vector<Eigen::Vector2d>& polygon);

/// Whether `p` lies strictly inside one of the holes.
bool in_any_hole(const std::vector<Circle>& holes, const Eigen::Vector2d& p);

/// Whether `p` lies in the closed footprint of the roof (outline minus open hole disks).
bool roof_contains(const Roof& roof, const Eigen::Vector2d& p);

/// Height of the roof surface above `p` (which should lie in the outline), metres.
double roof_height(const Roof& roof, const Eigen::Vector2d& p);

/// x-y distance from `p` to the roof's outline and hole circles, metres.
double roof_outline_distance(const Roof& roof, const Eigen::Vector2d& p);

/// 3D distance from `q` to the nearest closed face of the roof; writes that face's normal.
double roof_surface_distance(const Roof& roof, const Eigen::Vector3d& q,
                             Eigen::Vector3d* normal = nullptr);

/// Shifts every coordinate of the roof by `offset` (metres).
void translate_roof(Roof& roof, const Eigen::Vector3d& offset);

}  // namespace lidar_refine::synth
