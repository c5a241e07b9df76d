#pragma once
// CGAL's point set processing as peers: bilateral smoothing (Huang et al. 2013, "Edge-aware
// point set resampling") and its edge-aware up-sampling (EAR), after PCA normals.

#include <string>

#include "peers/peer_run.hpp"

namespace lidar_refine::peers {

/// Parameters of both CGAL peers; lengths derive from the scene's nominal spacing s.
struct CgalParams {
    /// Neighbours k of the PCA normals and of bilateral smoothing, count.
    int neighbours = 24;
    /// sharpness_angle of both algorithms, degrees: smaller keeps sharper features.
    double sharpness_angle_deg = 25.0;
    /// Calls of bilateral_smooth_point_set (each one pass over every point).
    int bilateral_iterations = 3;
    /// edge_sensitivity of EAR in [0, 1]: 0 inserts evenly, 1 mostly next to edges.
    double edge_sensitivity = 0.0;
    /// EAR's neighbor_radius as a multiple of s (the largest hole it fills).
    double neighbour_radius_factor = 3.0;
    /// EAR's number_of_output_points as a multiple of the input count.
    double output_factor = 2.0;
};

/// PCA normals (k neighbours, turned so that n_z >= 0: aerial data is seen from above), then
/// bilateral_smooth_point_set `bilateral_iterations` times.
PeerRun run_cgal_bilateral(const PointCloud& input, const CgalParams& params);

/// The same normals, then edge_aware_upsample_point_set to output_factor times the input.
PeerRun run_cgal_ear(const PointCloud& input, const CgalParams& params, double spacing);

/// One line each for the table's notes.
std::string describe_cgal_bilateral(const CgalParams& params);
std::string describe_cgal_ear(const CgalParams& params, double spacing);

}  // namespace lidar_refine::peers
