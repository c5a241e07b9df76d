/* boundary_direction: boundary direction estimation (algorithm.md 2.3, D7).
 *
 * d_b = unit eigenvector of the largest eigenvalue of the covariance of the points of CSR row b
 * (b itself and N^Bs_k(b)) about their centroid, diagonalised in-kernel (eigen3.clh). The sign
 * makes the first non-zero component of (x, y, z) positive. Coincident points (largest
 * eigenvalue <= 1e-30) give (1, 0, 0); an empty row (interior point) gives (0, 0, 0).
 *
 * NDRange: 1D, one work-item per point; global size >= count, extra work-items return.
 * Buffers (stride >= count, see common.clh):
 *   positions float[6 * stride] hi/lo positions, metres
 *   offsets int[count + 1], indices int[offsets[count]]: CSR rows
 *   directions float[3 * stride] output unit directions
 */
#include "eigen3.clh"

float3 canonical_sign(float3 d) {
    const float first = d.x != 0.0f ? d.x : (d.y != 0.0f ? d.y : d.z);
    return first < 0.0f ? -d : d;
}

__kernel void boundary_direction_estimation(__global const float* positions, const int stride,
                                            const int count, __global const int* offsets,
                                            __global const int* indices,
                                            __global float* directions) {
    const int i = (int)get_global_id(0);
    if (i >= count) return;
    const int begin = offsets[i];
    const int end = offsets[i + 1];
    if (end == begin) {
        lr_store3(directions, stride, i, (float3)(0.0f));
        return;
    }
    float a[9];
    lr_row_covariance(positions, stride, i, indices, begin, end, false, a);

    float v[9];
    lr_eigen_symmetric3(a, v);
    int order[3];
    lr_eigen_order(a, order);
    const float3 d = a[4 * order[2]] > 1e-30f
                         ? canonical_sign(lr_normalise3_or_zero(lr_eigen_vector(v, order[2])))
                         : (float3)(1.0f, 0.0f, 0.0f);
    lr_store3(directions, stride, i, d);
}
