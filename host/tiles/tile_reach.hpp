#pragma once
// How far the refinement of one point looks: the halo a tile needs so that its core comes out
// as the whole cloud's would (docs/scaling.md, "Halo").

#include "lidar_refine/params.hpp"
#include "lidar_refine/refine.hpp"

namespace lidar_refine::tiles {

/// The distance, metres, over which points influence each other's refinement under `resolved`
/// parameters (RefineParams::resolve) and `steps`.
double pipeline_reach(const RefineParams& resolved, const RefineSteps& steps);

}  // namespace lidar_refine::tiles
