/* position_smoothing: one Jacobi pass of bilateral position smoothing (algorithm.md 2.2).
 *
 * The prediction from p_i is the projection of p onto the plane through p_i with normal n_i,
 * X_i = p + <p_i - p, n_i> n_i; p moves along n_p only, by
 * t = sum_i w_i <X_i - p, n_p> / sum_i w_i over CSR row p (N_r(p), including p), with
 * w_i = f(|p_i - p|) g(1 - |<n_p, n_i>|); t = 0 when the weights vanish. The kernel writes t,
 * and the host adds t n_p to the double position, so positions never round to float32.
 *
 * NDRange: 1D, one work-item per point; global size >= count, extra work-items return.
 * Buffers (stride >= count, see common.clh):
 *   positions float[6 * stride] hi/lo positions, metres; normals float[3 * stride] unit normals
 *   offsets int[count + 1], indices int[offsets[count]]: CSR rows
 *   moves float[count] output t, metres along n_p
 * Scalars: inv_sigma_f_sq = 1 / sigma_f^2 (1/m^2), inv_g_scale = 1 / (1 - cos sigma_g).
 */
#include "common.clh"

__kernel void position_smoothing(__global const float* positions, const int stride, const int count,
                                 __global const float* normals, __global const int* offsets,
                                 __global const int* indices, const float inv_sigma_f_sq,
                                 const float inv_g_scale, __global float* moves) {
    const int i = (int)get_global_id(0);
    if (i >= count) return;
    const float3 n_p = lr_load3(normals, stride, i);
    float weighted = 0.0f;
    float weight_sum = 0.0f;
    for (int k = offsets[i]; k < offsets[i + 1]; ++k) {
        const int j = indices[k];
        const float3 n_j = lr_load3(normals, stride, j);
        const float3 d = lr_offset(positions, stride, i, j);
        const float cosine = lr_dot3(n_p, n_j);
        const float w =
            lr_bilateral_weight(lr_dot3(d, d), inv_sigma_f_sq, 1.0f - fabs(cosine), inv_g_scale);
        weighted += w * (lr_dot3(d, n_j) * cosine);
        weight_sum += w;
    }
    moves[i] = weight_sum > 0.0f ? weighted / weight_sum : 0.0f;
}
