// The CGAL peers on CGAL's own point type: a (point, normal) pair in the input's local frame,
// so that the kernel's doubles never see UTM-size coordinates.
#include "peers/cgal_peers.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/bilateral_smooth_point_set.h>
#include <CGAL/edge_aware_upsample_point_set.h>
#include <CGAL/pca_estimate_normals.h>
#include <CGAL/property_map.h>

#include <cmath>
#include <cstdio>
#include <iterator>
#include <utility>
#include <vector>

#include "core/timing.hpp"

namespace lidar_refine::peers {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Vector = Kernel::Vector_3;
using PointWithNormal = std::pair<Point, Vector>;
// Parallel where CGAL was linked with TBB, as lidar-refine uses every core.
using Concurrency = CGAL::Parallel_if_available_tag;

auto pair_maps() {
    return CGAL::parameters::point_map(CGAL::First_of_pair_property_map<PointWithNormal>())
        .normal_map(CGAL::Second_of_pair_property_map<PointWithNormal>());
}

std::vector<PointWithNormal> to_cgal(const PointCloud& input) {
    std::vector<PointWithNormal> points;
    points.reserve(input.size());
    for (const Eigen::Vector3d& p : input.positions) {
        points.emplace_back(Point(p.x(), p.y(), p.z()), Vector(0.0, 0.0, 0.0));
    }
    return points;
}

PointCloud from_cgal(const Eigen::Vector3d& origin, const std::vector<PointWithNormal>& points) {
    std::vector<Eigen::Vector3d> positions;
    positions.reserve(points.size());
    for (const PointWithNormal& p : points) {
        positions.emplace_back(p.first.x(), p.first.y(), p.first.z());
    }
    return cloud_of_positions(origin, std::move(positions));
}

// PCA normals have no sign; aerial scans see every surface from above.
void estimate_upward_normals(std::vector<PointWithNormal>& points, int neighbours) {
    CGAL::pca_estimate_normals<Concurrency>(points, static_cast<unsigned int>(neighbours),
                                            pair_maps());
    for (PointWithNormal& p : points) {
        if (p.second.z() < 0.0) p.second = -p.second;
    }
}

}  // namespace

PeerRun run_cgal_bilateral(const PointCloud& input, const CgalParams& params) {
    std::vector<PointWithNormal> points = to_cgal(input);
    const Clock::time_point start = Clock::now();
    estimate_upward_normals(points, params.neighbours);
    for (int pass = 0; pass < params.bilateral_iterations; ++pass) {
        CGAL::bilateral_smooth_point_set<Concurrency>(
            points, static_cast<unsigned int>(params.neighbours),
            pair_maps().sharpness_angle(params.sharpness_angle_deg));
    }
    const double seconds = seconds_since(start);
    return {from_cgal(input.origin, points), seconds};
}

PeerRun run_cgal_ear(const PointCloud& input, const CgalParams& params, double spacing) {
    std::vector<PointWithNormal> points = to_cgal(input);
    const std::size_t wanted = static_cast<std::size_t>(
        std::llround(params.output_factor * static_cast<double>(input.size())));
    const Clock::time_point start = Clock::now();
    estimate_upward_normals(points, params.neighbours);
    // EAR writes only the points it inserts; the input points stay as they are.
    std::vector<PointWithNormal> inserted;
    CGAL::edge_aware_upsample_point_set<Concurrency>(
        points, std::back_inserter(inserted),
        pair_maps()
            .sharpness_angle(params.sharpness_angle_deg)
            .edge_sensitivity(params.edge_sensitivity)
            .neighbor_radius(params.neighbour_radius_factor * spacing)
            .number_of_output_points(wanted));
    const double seconds = seconds_since(start);
    points.insert(points.end(), inserted.begin(), inserted.end());
    return {from_cgal(input.origin, points), seconds};
}

std::string describe_cgal_bilateral(const CgalParams& params) {
    char line[256];
    std::snprintf(line, sizeof line,
                  "CGAL bilateral: pca_estimate_normals k = %d (turned to n_z >= 0), then "
                  "bilateral_smooth_point_set k = %d, sharpness_angle = %g deg, %d iterations",
                  params.neighbours, params.neighbours, params.sharpness_angle_deg,
                  params.bilateral_iterations);
    return line;
}

std::string describe_cgal_ear(const CgalParams& params, double spacing) {
    char line[256];
    std::snprintf(line, sizeof line,
                  "CGAL EAR: the same normals, then edge_aware_upsample_point_set to %g x the "
                  "input, sharpness_angle = %g deg, edge_sensitivity = %g, neighbor_radius = "
                  "%g s = %g m",
                  params.output_factor, params.sharpness_angle_deg, params.edge_sensitivity,
                  params.neighbour_radius_factor, params.neighbour_radius_factor * spacing);
    return line;
}

}  // namespace lidar_refine::peers
