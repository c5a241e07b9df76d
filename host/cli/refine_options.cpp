#include "cli/refine_options.hpp"

#include <string>

#include "lidar_refine/opencl.hpp"

namespace lidar_refine::cli {
namespace {

// Some paper parameters serve several stages (sigma_g, theta_c): one flag sets them together so
// the stages stay consistent, as in the paper.
void set_sigma_g(RefineParams& p, double degrees) {
    p.normal_smoothing.sigma_g_deg = degrees;
    p.position_smoothing.sigma_g_deg = degrees;
    p.boundary_direction_smoothing.sigma_g_deg = degrees;
    p.boundary_position_smoothing.sigma_g_deg = degrees;
    p.upsampling.sigma_g_deg = degrees;
}

void set_theta_c(RefineParams& p, double degrees) {
    p.boundary.theta_c_deg = degrees;
    p.upsampling.theta_c_deg = degrees;
}

}  // namespace

std::vector<OptionSpec> refine_option_table(RefineCommandOptions& o) {
    RefineParams& p = o.params;
    auto number = [](const std::string& flag, const std::vector<std::string>& v) {
        return parse_double(flag, v.at(0));
    };
    return {
        {"--steps",
         {"LIST"},
         "comma list of smooth, upsample, enhance (default: all three)",
         store_string(o.steps)},
        {"--spacing",
         {"METRES"},
         "point spacing s; default: estimated (sqrt of area per point)",
         store_double(p.spacing.spacing, "--spacing")},
        {"--max-memory",
         {"GB"},
         "memory the smoothing step may plan for (default: 80% of the physical memory)",
         store_double(p.max_memory_gb, "--max-memory")},
        {"--force",
         {},
         "accept a --spacing more than 100x from the estimated spacing",
         store_true(p.spacing.force)},
        {"--beta",
         {"FACTOR"},
         "neighbourhood radius r = beta * s (default 2, paper: 1 to 2)",
         store_double(p.boundary.beta, "--beta")},
        {"--height-tolerance",
         {"METRES"},
         "h: neighbours farther in z and from a point's tangent plane belong to another roof "
         "block (default 2 s)",
         store_double(p.boundary.height_tolerance, "--height-tolerance")},
        {"--theta-c-deg",
         {"DEGREES"},
         "angular gap that marks a boundary point and an open gap (default 90)",
         [&p, number](const std::vector<std::string>& v) {
             set_theta_c(p, number("--theta-c-deg", v));
         }},
        {"--sigma-g-deg",
         {"DEGREES"},
         "bilateral influence angle of every filter (default 15); larger rounds ridges",
         [&p, number](const std::vector<std::string>& v) {
             set_sigma_g(p, number("--sigma-g-deg", v));
         }},
        {"--normal-k",
         {"N"},
         "neighbours for PCA normals when the input has none (default 16)",
         store_int(p.normals.k, "--normal-k")},
        {"--normal-iterations",
         {"N"},
         "normal smoothing passes (default 8)",
         store_int(p.normal_smoothing.iterations, "--normal-iterations")},
        {"--position-iterations",
         {"N"},
         "position smoothing passes (default 8)",
         store_int(p.position_smoothing.iterations, "--position-iterations")},
        {"--boundary-direction-iterations",
         {"N"},
         "boundary direction smoothing passes (default 2)",
         store_int(p.boundary_direction_smoothing.iterations, "--boundary-direction-iterations")},
        {"--boundary-position-iterations",
         {"N"},
         "boundary position smoothing passes (default 4)",
         store_int(p.boundary_position_smoothing.iterations, "--boundary-position-iterations")},
        {"--boundary-push",
         {"FRACTION"},
         "share of the across-edge sample gap the boundary moves out (default 0.5; 0 = paper)",
         store_double(p.boundary_push.fraction, "--boundary-push")},
        {"--gamma",
         {"METRES"},
         "target spacing of up-sampling (default s)",
         store_double(p.upsampling.gamma, "--gamma")},
        {"--gamma-max",
         {"METRES"},
         "farthest end point a gap is bridged to (default 2 gamma)",
         store_double(p.upsampling.gamma_max, "--gamma-max")},
        {"--gamma-enhance",
         {"METRES"},
         "spacing near features, below gamma (default gamma / 2)",
         store_double(p.enhance.gamma_enhance, "--gamma-enhance")},
        {"--theta-min-deg",
         {"DEGREES"},
         "smallest angle between an end point and a gap's sides (default 22.5)",
         store_double(p.upsampling.theta_min_deg, "--theta-min-deg")},
        {"--max-insertions",
         {"N"},
         "points inserted per point at most (default 32)",
         store_int(p.upsampling.max_insertions_per_point, "--max-insertions")},
        {"--min-separation",
         {"FRACTION"},
         "closest an inserted point may come to another, in gamma (default 0.7; 0 = paper)",
         store_double(p.upsampling.min_separation, "--min-separation")},
        {"--separation-height",
         {"FRACTION"},
         "how far along the normal that test looks, in gamma (default 0 = a sphere)",
         store_double(p.upsampling.separation_height, "--separation-height")},
        {"--enhance-min-separation",
         {"FRACTION"},
         "the same near features, in gamma_enhance (default 0.5)",
         store_double(p.enhance.min_separation, "--enhance-min-separation")},
        {"--classes",
         {"LIST"},
         "LAS classes to refine, comma list or 'all' (default: 6 when present, else all)",
         store_string(o.classes)},
        {"--backend",
         {"NAME"},
         "auto (OpenCL when a device exists, the reference below " +
             std::to_string(kAutoCpuEngineMinimumPoints) + " points on a CPU device, " +
             std::to_string(kAutoCpuEngineMinimumPointsUncached) +
             " where no kernel binaries are kept), serial or opencl",
         store_string(o.backend)},
        {"--device",
         {"TEXT"},
         "OpenCL device: index or part of its name (lidar-refine devices)",
         store_string(o.device)},
        {"--report",
         {"FILE.json"},
         "write parameters, spacing, counts and seconds per stage",
         store_string(o.report_path)},
        {"--ply-ascii",
         {},
         "write PLY as ascii instead of binary little endian",
         store_true(o.ply_ascii)},
        {"--las-1.4",
         {},
         "write LAS 1.0-1.2 input as LAS 1.4 so normals and labels are kept",
         store_true(o.las_1_4)},
        {"--quiet", {}, "print nothing on success", store_true(o.quiet)},
    };
}

}  // namespace lidar_refine::cli
