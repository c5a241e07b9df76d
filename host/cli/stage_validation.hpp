#pragma once
// `lidar-refine validate` as a library function: every stage of a refine run on a reference
// backend and on a candidate backend with the same input, the reference's output of the stage
// before, so one borderline decision cannot cascade, and each stage's outputs compared against
// the equivalence tolerances the tests use (pipeline/equivalence_tolerances.hpp).

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "cli/stage_comparison.hpp"
#include "lidar_refine/params.hpp"
#include "lidar_refine/point_cloud.hpp"
#include "lidar_refine/refine.hpp"
#include "pipeline/compute_backend.hpp"

namespace lidar_refine::cli {

/// A host stage: the same code whichever backend runs, so there is nothing to compare.
struct HostStage {
    std::string name;
    double seconds = 0.0;
};

/// Everything validate_stages found.
struct ValidationResult {
    std::string reference_backend;
    std::string candidate_backend;
    std::size_t points = 0;      ///< points of the input cloud
    std::size_t duplicates = 0;  ///< of them, exact copies of an earlier point (refined once)
    double spacing = 0.0;        ///< s, metres, shared by both sides
    std::vector<HostStage> host_stages;
    std::vector<StageComparison> stages;  ///< in pipeline order

    bool passed() const;
};

/// A test's way to alter the candidate's output of a stage before it is compared: called once
/// per compared stage with its name (StageComparison::name), the candidate's output cloud
/// (positions, normals, labels, as the stage leaves them) and its boundary directions. Indices
/// are those of the compared cloud: the input's, unless it holds duplicates. The command line
/// never sets one.
using StagePerturbation = std::function<void(const std::string& stage, PointCloud& candidate,
                                             std::vector<Eigen::Vector3d>& directions)>;

/// Runs the stages of `steps` on both backends and compares them. `params` as refine takes
/// them (validated here, resolved with the spacing estimated once from `cloud`). The stages
/// always include normal estimation (the chain keeps the input's usable normals, as refine
/// does). Throws InputError for a cloud with fewer than 2 distinct points, InvalidParameter for
/// bad parameters.
ValidationResult validate_stages(const PointCloud& cloud, const RefineParams& params,
                                 const RefineSteps& steps, ComputeBackend& reference,
                                 ComputeBackend& candidate, const StagePerturbation& perturb = {});

}  // namespace lidar_refine::cli
