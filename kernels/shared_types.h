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

#endif
