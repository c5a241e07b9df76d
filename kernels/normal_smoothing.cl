/* normal_smoothing: one Jacobi pass of bilateral normal smoothing (algorithm.md 2.1, paper Eq. 4).
 *
 * n'_p = normalise(sum_i w_i n_i) over CSR row p (N_r(p), which includes p), with n_i flipped
 * when <n_p, n_i> < 0 and w_i = f(|p_i - p|) g(1 - |<n_p, n_i>|). A sum that vanishes keeps n_p.
 * Reads normals_in, writes normals_out (Jacobi, D6).
 *
 * NDRange: 1D, one work-item per point; global size >= count, extra work-items return.
 * Buffers (stride >= count, see common.clh):
 *   positions float[6 * stride] hi/lo positions, metres
 *   normals_in, normals_out float[3 * stride] unit normals
 *   offsets int[count + 1], indices int[offsets[count]]: CSR rows
 * Scalars: inv_sigma_f_sq = 1 / sigma_f^2 (1/m^2), inv_g_scale = 1 / (1 - cos sigma_g).
 */
#include "common.clh"

__kernel void normal_smoothing(__global const float* positions, const int stride, const int count,
                               __global const float* normals_in, __global const int* offsets,
                               __global const int* indices, const float inv_sigma_f_sq,
                               const float inv_g_scale, __global float* normals_out) {
    const int i = (int)get_global_id(0);
    if (i >= count) return;
    const float3 n_p = lr_load3(normals_in, stride, i);
    float3 sum = (float3)(0.0f);
    for (int k = offsets[i]; k < offsets[i + 1]; ++k) {
        const int j = indices[k];
        const float3 n_j = lr_load3(normals_in, stride, j);
        const float3 d = lr_offset(positions, stride, i, j);
        const float cosine = lr_dot3(n_p, n_j);
        const float w =
            lr_bilateral_weight(lr_dot3(d, d), inv_sigma_f_sq, 1.0f - fabs(cosine), inv_g_scale);
        sum += (cosine < 0.0f ? -w : w) * n_j;
    }
    const float3 n = lr_normalise3_or_zero(sum);
    lr_store3(normals_out, stride, i, lr_dot3(n, n) > 0.0f ? n : n_p);
}
