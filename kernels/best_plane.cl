/* best_plane: the second pass of the normal estimation (algorithm.md D3): each point takes the
 * normal of the PCA plane (normal_estimation.cl) that fits it best among its own and its
 * neighbours'.
 *
 * The score of the plane of q for point i is residual_q + <p_i - c_q, n_q>^2 (the plane's mean
 * squared residual plus i's squared distance to it); i's own plane comes first, then CSR row i
 * in order, and a later plane wins only with a strictly smaller score. A point next to a ridge
 * thus takes the plane of a neighbourhood lying on its own side, which carries no bend.
 *
 * NDRange: 1D, one work-item per point; global size >= count, extra work-items return.
 * Buffers (stride >= count, see common.clh):
 *   positions float[6 * stride] hi/lo positions, metres
 *   offsets int[count + 1], indices int[offsets[count]]: CSR rows (row i excludes i)
 *   plane_normals, plane_centroids float[3 * stride], residuals float[count]: from
 * normal_estimation.cl normals float[3 * stride] output unit normals
 */
#include "common.clh"

float plane_score(__global const float* positions, int stride, __global const float* normals,
                  __global const float* centroids, __global const float* residuals, int i, int q) {
    /* p_i - c_q = (p_i - p_q) - (c_q - p_q) */
    const float3 d = lr_offset(positions, stride, q, i) - lr_load3(centroids, stride, q);
    const float distance = lr_dot3(d, lr_load3(normals, stride, q));
    return residuals[q] + distance * distance;
}

__kernel void best_plane(__global const float* positions, const int stride, const int count,
                         __global const int* offsets, __global const int* indices,
                         __global const float* plane_normals, __global const float* plane_centroids,
                         __global const float* residuals, __global float* normals) {
    const int i = (int)get_global_id(0);
    if (i >= count) return;
    int best = i;
    float best_score =
        plane_score(positions, stride, plane_normals, plane_centroids, residuals, i, i);
    for (int k = offsets[i]; k < offsets[i + 1]; ++k) {
        const int q = indices[k];
        const float score =
            plane_score(positions, stride, plane_normals, plane_centroids, residuals, i, q);
        if (score < best_score) {
            best = q;
            best_score = score;
        }
    }
    lr_store3(normals, stride, i, lr_load3(plane_normals, stride, best));
}
