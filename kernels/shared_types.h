/* Constants shared by the host code and the OpenCL kernels.
 * Plain C so that both a C++17 compiler and an OpenCL C 1.2 compiler accept it. */
#ifndef LIDAR_REFINE_SHARED_TYPES_H
#define LIDAR_REFINE_SHARED_TYPES_H

/* Per-point labels, as written to the PLY `label` property and the LAS extra-bytes field. */
#define LR_LABEL_INTERIOR 0
#define LR_LABEL_BOUNDARY 1
#define LR_LABEL_INSERTED_INTERIOR 2
#define LR_LABEL_INSERTED_BOUNDARY 3
#define LR_LABEL_INSERTED_FEATURE 4

/* Per-point flag bits written by the boundary detection pass (reference and OpenCL). */
#define LR_FLAG_BOUNDARY 1u

/* OpenCL engine limits (kernels/<stage>.cl); the host documents and tests them. */
/* Jacobi sweeps of the 3x3 symmetric eigen-solver at most; float converges in about 4. */
#define LR_JACOBI_MAX_SWEEPS 8
/* Boundary detection sorts up to this many projected neighbour angles in private memory; a
 * point with more kept neighbours takes an exact O(k^2) path that stores nothing. */
#define LR_BOUNDARY_SORT_CAP 64
/* Boundary detection in float32 compares the largest gap with theta_c + this margin, radians.
 * Gaps equal to theta_c in exact arithmetic are common (every interior point of a square grid
 * has a gap of exactly pi/2) and must not flip on float rounding (about 1e-6 rad); the margin
 * stays 10x inside the 1e-4 rad band the equivalence test excludes by rule. */
#define LR_GAP_TIE_MARGIN 1e-5f

#endif
