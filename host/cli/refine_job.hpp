#pragma once
// The work of `lidar-refine refine` between reading the input and writing the output: the
// options checked, the points of the chosen classes selected, refined on the chosen backend and
// merged back. The command line and the Python package both run it, so a cloud refined through
// either gives the same points.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "cli/refine_options.hpp"
#include "cli/refine_report.hpp"
#include "lidar_refine/backend.hpp"
#include "lidar_refine/point_cloud.hpp"
#include "lidar_refine/refine.hpp"

namespace lidar_refine::cli {

/// The options that can be checked before any input is read.
struct CheckedRefineOptions {
    RefineSteps steps;
    std::vector<std::uint8_t> classes;  ///< empty: every point, or the default rule
    bool classes_given = false;
    /// A cloud with no point of the given classes comes out unrefined (every point kept, normal
    /// up, label interior, as an unselected point of any run) instead of an InputError: a tile
    /// with no building point in it (`refine --manifest`).
    bool unselected_passes_through = false;
};

/// Parses --steps, validates the parameters and parses --classes. Throws UsageError or
/// InvalidParameter with the command line's messages.
CheckedRefineOptions check_refine_options(const RefineCommandOptions& options);

/// The steps of a --steps value (a comma list of smooth, upsample, enhance).
RefineSteps parse_steps(const std::string& text);

/// The backend --backend and --device ask for, for a cloud of `point_count` points (`auto` picks
/// by size on a CPU device: make_auto_backend in lidar_refine/opencl.hpp).
std::unique_ptr<Backend> make_backend(const RefineCommandOptions& options, std::size_t point_count);

/// The device backend a run of many clouds keeps open, so that one context and its built
/// kernels serve them all (a backend's context lives as long as some backend uses it): for
/// `opencl` the device's backend (throws NoDeviceError when there is none, before any work),
/// for `auto` the same when a device is selectable and nullptr otherwise, nullptr for `serial`.
std::unique_ptr<Backend> open_device_for_many_clouds(const RefineCommandOptions& options);

/// Refines the points of `input` that `checked` selects and returns the whole cloud with them
/// merged back (inserted points after the originals). An empty `input` is an InputError naming
/// run.input_path (a 0-point file is valid, but there is nothing to refine). Fills
/// run.input_points, run.selected_points, run.output_points and run.refine.
PointCloud refine_selected_points(const PointCloud& input, const RefineCommandOptions& options,
                                  const CheckedRefineOptions& checked, const ProgressSink& progress,
                                  RefineRun& run);

/// The same for an input the caller gives up: when every point is selected it is refined in
/// place of a copy (the output is the same, byte for byte, as the overload above gives).
PointCloud refine_selected_points(PointCloud&& input, const RefineCommandOptions& options,
                                  const CheckedRefineOptions& checked, const ProgressSink& progress,
                                  RefineRun& run);

}  // namespace lidar_refine::cli
