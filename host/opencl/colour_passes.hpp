#pragma once
// The host side of the engine's up-sampling passes (docs/decisions.md, "Engine up-sampling:
// colour passes"; kernels/colour_pass.clh): the slot grid on the device, sweeps of 9 colour
// launches until one inserts nothing, a rerun with more room whenever a run overflows, and the
// inserted points appended to the cloud. Each pass (interior, boundary) gives its kernel, its
// cell width, which points it visits and its own kernel arguments.

#include <CL/cl.h>

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "core/validation.hpp"
#include "lidar_refine/point_cloud.hpp"
#include "opencl/runtime/kernel_args.hpp"
#include "opencl/runtime/session.hpp"
#include "pipeline/compute_backend.hpp"

namespace lidar_refine::opencl {

/// The slot flags of kernels/colour_pass.clh (LR_SLOT_*).
inline constexpr cl_uchar kSlotVisit = 1;
inline constexpr cl_uchar kSlotLineFeature = 4;
inline constexpr cl_uchar kSlotSurfaceFeature = 8;

struct ColourPassStage {
    std::string kernel;  ///< kernels/<kernel>.cl, its kernel of that name
    /// Cell width, metres: at least how far from a visited point (in x-y) its visit reads or
    /// writes.
    double width = 0.0;
    /// How far from an original the inserted points lie, nearly all (metres, > 0: the rule's
    /// radius_max): their nearest original is looked up on a grid within it, by a k-d tree
    /// beyond.
    double nearest_reach = 0.0;
    /// Line passes: slots carry boundary directions, roof blocks and on-line flags (boundary
    /// labels), and inserted points take the visited point's direction and roof block.
    bool lines = false;
    PointLabel label = PointLabel::kInsertedInterior;  ///< of the inserted points
    std::vector<cl_uchar> visit;  ///< per cloud point: 1 when the pass visits it
    /// Sets the kernel's own arguments, after the common ones of LR_COLOUR_PASS_ARGUMENTS.
    std::function<void(KernelArgs&)> arguments;
    PassProgress progress;
    /// The most points one visit inserts (the kernels' LR_MAX_INSERTED).
    int cap = 1;
    /// Slots carry the root of their chain (feature enhancing), each its own slot at first.
    bool roots = false;
    /// A kernel (kernels/<detect_kernel>.cl) launched once over every cell before the sweeps,
    /// with `detect_arguments` after the common ones: feature detection sets the flags the
    /// sweeps start from. Empty: none.
    std::string detect_kernel;
    std::function<void(KernelArgs&)> detect_arguments;
    /// Room per feature the detection found (in 4 parts in its cell, 1 in each neighbour),
    /// given before the first sweep; 0: none.
    int room_per_feature = 0;
    /// Where the flags of the cloud's points at the start (kernels/colour_pass.clh's
    /// LR_SLOT_* bits) go after the run, and the detection kernel's seconds; null: nowhere.
    std::vector<cl_uchar>* flags_out = nullptr;
    double* detection_seconds_out = nullptr;
};

/// Runs `stage` on `cloud` (normals set; labels and, for line passes, roof blocks and
/// `directions`, which grow with the cloud). Returns the counts, with one round per sweep.
/// Throws Error when a point has more neighbours than the kernel's largest private arrays.
PassCounts run_colour_passes(Session& session, PointCloud& cloud,
                             std::vector<Eigen::Vector3d>* directions,
                             const ColourPassStage& stage);

/// Cell width of a line pass (boundary up-sampling, boundary enhancing) whose visit reads end
/// points within `radius_max` and at most `beyond` metres past the moved point: 4 times the
/// reach 1.5 radius_max + beyond (1% over, for rounding). A boundary line is filled in one run
/// along it within a cell, and every cell edge it crosses is a seam where two runs meet (on the
/// two-blocks scene the engine inserted 147, 153 and 157 points at 1, 2 and 4 times, the
/// reference 158); the line passes are light, so fewer, larger cells cost little.
double line_pass_width(double radius_max, double beyond);

}  // namespace lidar_refine::opencl
