// Roof shape builders: each returns an outline and faces that tile it exactly, with planes
// computed from the corner heights so that neighbouring faces meet without steps.
#include "synth/roof_shapes.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/constants.hpp"

namespace lidar_refine::synth {
namespace {

double rise_per_metre(double pitch_degrees) { return std::tan(pitch_degrees * kPi / 180.0); }

Face face_through(std::vector<Eigen::Vector2d> polygon, const std::vector<double>& heights) {
    // Any three vertices that are not collinear in x-y define the plane; for the convex
    // polygons used here the first, second and last are never collinear.
    const std::size_t n = polygon.size();
    const Eigen::Vector3d p0(polygon[0].x(), polygon[0].y(), heights[0]);
    const Eigen::Vector3d p1(polygon[1].x(), polygon[1].y(), heights[1]);
    const Eigen::Vector3d p2(polygon[n - 1].x(), polygon[n - 1].y(), heights[n - 1]);
    Face face;
    face.plane = Plane::through(p0, p1, p2);
    face.polygon = std::move(polygon);
    return face;
}

}  // namespace

std::vector<Eigen::Vector2d> rectangle(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) {
    return {lo, {hi.x(), lo.y()}, hi, {lo.x(), hi.y()}};
}

Roof make_flat_roof(std::vector<Eigen::Vector2d> outline, double z) {
    Roof roof;
    Face face;
    face.plane = Plane::flat(z);
    face.plane.anchor.head<2>() = outline.front();
    face.polygon = outline;
    roof.outline = std::move(outline);
    roof.faces.push_back(std::move(face));
    return roof;
}

Roof make_gable_roof(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, double eave_z,
                     double pitch_degrees, bool ridge_along_x) {
    Roof roof;
    roof.outline = rectangle(lo, hi);
    const double slope = rise_per_metre(pitch_degrees);
    if (ridge_along_x) {
        const double mid = 0.5 * (lo.y() + hi.y());
        const double ridge_z = eave_z + slope * (mid - lo.y());
        roof.faces.push_back(face_through({lo, {hi.x(), lo.y()}, {hi.x(), mid}, {lo.x(), mid}},
                                          {eave_z, eave_z, ridge_z, ridge_z}));
        roof.faces.push_back(face_through({{lo.x(), mid}, {hi.x(), mid}, hi, {lo.x(), hi.y()}},
                                          {ridge_z, ridge_z, eave_z, eave_z}));
    } else {
        const double mid = 0.5 * (lo.x() + hi.x());
        const double ridge_z = eave_z + slope * (mid - lo.x());
        roof.faces.push_back(face_through({lo, {mid, lo.y()}, {mid, hi.y()}, {lo.x(), hi.y()}},
                                          {eave_z, ridge_z, ridge_z, eave_z}));
        roof.faces.push_back(face_through({{mid, lo.y()}, {hi.x(), lo.y()}, hi, {mid, hi.y()}},
                                          {ridge_z, eave_z, eave_z, ridge_z}));
    }
    return roof;
}

Roof make_hip_roof(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, double eave_z,
                   double pitch_degrees) {
    Roof roof;
    roof.outline = rectangle(lo, hi);
    const double slope = rise_per_metre(pitch_degrees);
    const Eigen::Vector2d size = hi - lo;
    const Eigen::Vector2d c0(lo.x(), lo.y()), c1(hi.x(), lo.y()), c2(hi.x(), hi.y()),
        c3(lo.x(), hi.y());
    const double e = eave_z;
    if (size.x() >= size.y()) {
        const double half = 0.5 * size.y();
        const double top = e + slope * half;
        const Eigen::Vector2d r0(lo.x() + half, lo.y() + half), r1(hi.x() - half, lo.y() + half);
        roof.faces.push_back(face_through({c0, c1, r1, r0}, {e, e, top, top}));
        roof.faces.push_back(face_through({c1, c2, r1}, {e, e, top}));
        roof.faces.push_back(face_through({c2, c3, r0, r1}, {e, e, top, top}));
        roof.faces.push_back(face_through({c3, c0, r0}, {e, e, top}));
    } else {
        const double half = 0.5 * size.x();
        const double top = e + slope * half;
        const Eigen::Vector2d r0(lo.x() + half, lo.y() + half), r1(lo.x() + half, hi.y() - half);
        roof.faces.push_back(face_through({c0, c1, r0}, {e, e, top}));
        roof.faces.push_back(face_through({c1, c2, r1, r0}, {e, e, top, top}));
        roof.faces.push_back(face_through({c2, c3, r1}, {e, e, top}));
        roof.faces.push_back(face_through({c3, c0, r0, r1}, {e, e, top, top}));
    }
    return roof;
}

Roof make_l_roof(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, const Eigen::Vector2d& cut,
                 double z) {
    const Eigen::Vector2d inner = hi - cut;
    return make_flat_roof(
        {lo, {hi.x(), lo.y()}, {hi.x(), inner.y()}, inner, {inner.x(), hi.y()}, {lo.x(), hi.y()}},
        z);
}

double roof_top(const Roof& roof) {
    double top = -std::numeric_limits<double>::infinity();
    for (const auto& face : roof.faces) {
        for (const auto& p : face.polygon) top = std::max(top, face.plane.z_at(p));
    }
    return top;
}

}  // namespace lidar_refine::synth
