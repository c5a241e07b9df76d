#pragma once
// The memory the smoothing step will plan for, estimated before its neighbour lists exist
// (docs/robustness.md): from the point count, the spacing and the radii, so that a run that
// cannot fit stops with a message instead of an allocation failure minutes later.

#include <cstddef>

#include "lidar_refine/params.hpp"

namespace lidar_refine {

/// Bytes the smoothing step of `points` points needs with `resolved` parameters (lengths in
/// metres, spacing set): the per-point fields, the shared neighbour rows out to the largest
/// radius and the lists derived from them, each row holding the points of a disc of its radius
/// on a surface sampled at the spacing (duplicates are collapsed before, D2a).
double estimated_smoothing_bytes(std::size_t points, const RefineParams& resolved);

/// The limit: resolved.max_memory_gb, or 80% of the physical memory when it is 0.
double memory_limit_bytes(const RefineParams& resolved);

/// Throws InputError when the estimate exceeds the limit, saying both, the neighbours per
/// point and what to change (--beta, --max-memory).
void require_memory_within_limit(std::size_t points, const RefineParams& resolved);

}  // namespace lidar_refine
