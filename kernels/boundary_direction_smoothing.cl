/* boundary_direction_smoothing: one Jacobi pass of boundary direction smoothing (algorithm.md 2.4).
 *
 * x-y part over the xy rows (N^B_r(b), any block, including b): predictions xy(d_i), flipped to
 * agree with xy(d_b); w_i = f(x-y distance) g(1 - |<t_b, t_i>|) with t the normalised x-y
 * directions. z part over the block rows (N^Bs_r(b)): predictions z(d_i), flipped with the sign
 * of <d_b, d_i>; w_i = f(|z_i - z_b|) g(1 - |<d_b, d_i>|). d'_b = normalise(xy', z'); a part
 * whose weights vanish keeps d_b's component, and a zero result keeps d_b. Points with an empty
 * xy row (interior points) copy their input. Directions are sign-free, so only |cos| weighs.
 *
 * NDRange: 1D, one work-item per point; global size >= count, extra work-items return.
 * Buffers (stride >= count, see common.clh):
 *   positions float[6 * stride] hi/lo positions, metres
 *   directions_in, directions_out float[3 * stride] unit boundary directions
 *   xy_offsets int[count + 1], xy_indices: N^B_r rows; block_offsets, block_indices: N^Bs_r rows
 * Scalars: inv_sigma_f_sq = 1 / sigma_f^2 (1/m^2), inv_g_scale = 1 / (1 - cos sigma_g).
 */
#include "common.clh"

__kernel void boundary_direction_smoothing(__global const float* positions, const int stride,
                                           const int count, __global const float* directions_in,
                                           __global const int* xy_offsets,
                                           __global const int* xy_indices,
                                           __global const int* block_offsets,
                                           __global const int* block_indices,
                                           const float inv_sigma_f_sq, const float inv_g_scale,
                                           __global float* directions_out) {
    const int b = (int)get_global_id(0);
    if (b >= count) return;
    const float3 d_b = lr_load3(directions_in, stride, b);
    if (xy_offsets[b + 1] == xy_offsets[b]) {
        lr_store3(directions_out, stride, b, d_b);
        return;
    }

    const float2 t_b = lr_normalise2_or_zero(d_b.xy);
    float2 xy_sum = (float2)(0.0f);
    float xy_weight = 0.0f;
    for (int k = xy_offsets[b]; k < xy_offsets[b + 1]; ++k) {
        const int i = xy_indices[k];
        float2 xy_i = lr_load3(directions_in, stride, i).xy;
        if (lr_dot2(xy_i, d_b.xy) < 0.0f) xy_i = -xy_i;
        const float2 d = lr_offset(positions, stride, b, i).xy;
        const float w = lr_bilateral_weight(lr_dot2(d, d), inv_sigma_f_sq,
                                            1.0f - fabs(lr_dot2(t_b, lr_normalise2_or_zero(xy_i))),
                                            inv_g_scale);
        xy_sum += w * xy_i;
        xy_weight += w;
    }

    float z_sum = 0.0f;
    float z_weight = 0.0f;
    for (int k = block_offsets[b]; k < block_offsets[b + 1]; ++k) {
        const int i = block_indices[k];
        const float3 d_i = lr_load3(directions_in, stride, i);
        const float cosine = lr_dot3(d_b, d_i);
        const float dz = lr_offset(positions, stride, b, i).z;
        const float w =
            lr_bilateral_weight(dz * dz, inv_sigma_f_sq, 1.0f - fabs(cosine), inv_g_scale);
        z_sum += w * (cosine < 0.0f ? -d_i.z : d_i.z);
        z_weight += w;
    }

    const float2 xy = xy_weight > 0.0f ? xy_sum / xy_weight : d_b.xy;
    const float z = z_weight > 0.0f ? z_sum / z_weight : d_b.z;
    const float3 d = lr_normalise3_or_zero((float3)(xy, z));
    lr_store3(directions_out, stride, b, lr_dot3(d, d) > 0.0f ? d : d_b);
}
