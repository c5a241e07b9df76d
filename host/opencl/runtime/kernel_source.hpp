#pragma once
// The text of a kernel file ready for clCreateProgramWithSource: the embedded copy (or, during
// development, the file in LIDAR_REFINE_KERNEL_DIR) with every `#include "header"` replaced by
// the header's text, so a built program never looks for a file at run time.

#include <string>
#include <utility>
#include <vector>

namespace lidar_refine {

/// Defined by the file cmake/EmbedKernelsScript.cmake generates: kernels/* by file name, each
/// text starting with a `#line 1 "name"` marker.
const std::vector<std::pair<std::string, std::string>>& embedded_kernel_sources();

namespace opencl {

/// The complete source of kernels/`file` (e.g. "normal_estimation.cl") with its includes expanded
/// and
/// `#line` markers that keep build-log positions pointing at the original files. Throws Error
/// when the file, or a header it includes, is unknown.
std::string kernel_source(const std::string& file);

}  // namespace opencl
}  // namespace lidar_refine
