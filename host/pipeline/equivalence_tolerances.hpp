#pragma once
// How far the OpenCL engine may differ from the serial reference, stage by stage: the numbers the
// equivalence test (tests/opencl/opencl_equivalence_test.cpp, whose header says why each is what
// it is) and `lidar-refine validate` both hold a device to, so the two cannot drift apart.

namespace lidar_refine::equivalence {

/// Positions within this many times the spacing s (float32 offsets, a few passes of exp()).
constexpr double kPositionTolerance = 1e-4;

/// Normals and boundary directions within this many degrees (float32 PCA down to eigen-gaps of
/// about 1e-3 of the largest eigenvalue).
constexpr double kAngleToleranceDeg = 0.05;

/// A boundary decision whose statistic lies this close to its threshold as the reference reports
/// it may go either way: radians for the largest gap, dimensionless for the centroid offset.
constexpr double kDecisionBand = 1e-4;

/// The plane choice of the normal estimation is a tie when a rival plane with a different normal
/// scores within this many times s^2 of the winner.
constexpr double kPlaneScoreBand = 1e-6;

/// A reference normal with |n_z| below this is compared as a line: its orientation rule (n_z >= 0)
/// is a decision within rounding of its threshold.
constexpr double kHorizontalNormalZ = 1e-4;

}  // namespace lidar_refine::equivalence
