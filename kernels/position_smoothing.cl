/* position_smoothing: one Jacobi pass of bilateral position smoothing (algorithm.md 2.2).
 *
 * The prediction from p_i is the projection of p onto the plane through p_i with normal n_i,
 * X_i = p + <p_i - p, n_i> n_i; p moves along n_p only, by
 * t = sum_i w_i <X_i - p, n_p> / sum_i w_i over row p (N_r(p), including p), with
 * w_i = f(|p_i - p|) g(1 - |<n_p, n_i>|); t = 0 when the weights vanish. The kernel writes t,
 * and the host adds t n_p to the double position, so positions never round to float32.
 *
 * Rows in slices of the work-group size, as kernels/normal_smoothing.cl reads them (entries past
 * a row's length masked by a select, a barrier before the row loop, scalar components in it).
 *
 * NDRange: 1D, local size = the slice, global size = the sliced rows (a multiple of it); work-items
 * past count read the last point and write nothing.
 * Buffers (stride >= count, see common.clh):
 *   positions float[6 * stride] hi/lo positions, metres; normals float[3 * stride] unit normals
 *   lengths, slice_start, slice_width, indices: the sliced rows
 *   moves float[count] output t, metres along n_p
 * Scalars: inv_sigma_f_sq = 1 / sigma_f^2 (1/m^2), inv_g_scale = 1 / (1 - cos sigma_g).
 */
#include "sliced_rows.clh"

__kernel void position_smoothing(__global const float* positions, const int stride, const int count,
                                 __global const float* normals, __global const int* lengths,
                                 __global const int* slice_start, __global const int* slice_width,
                                 __global const int* indices, const float inv_sigma_f_sq,
                                 const float inv_g_scale, __global float* moves) {
    const int item = (int)get_global_id(0);
    /* PoCL's loop interchange needs a barrier to put the work-item loop inside the row loop. */
    barrier(CLK_GLOBAL_MEM_FENCE);
    const SlicedRow r = lr_sliced_row(lengths, slice_start, slice_width, indices, count);
    const int i = r.point;
    const float npx = normals[i], npy = normals[stride + i], npz = normals[2 * stride + i];
    const ScalarPosition p = lr_scalar_position(positions, stride, i);
    float weighted = 0.0f;
    float weight_sum = 0.0f;
    for (int k = 0; k < r.width; ++k) {
        const int j = r.row[k * r.slice];
        const float njx = normals[j], njy = normals[stride + j], njz = normals[2 * stride + j];
        float dx, dy, dz;
        lr_scalar_offset(positions, stride, p, j, &dx, &dy, &dz);
        const float cosine = npx * njx + npy * njy + npz * njz;
        const float w = lr_bilateral_weight(dx * dx + dy * dy + dz * dz, inv_sigma_f_sq,
                                            1.0f - fabs(cosine), inv_g_scale);
        /* The term first, then the select: an expression inside the select becomes a branch,
         * which PoCL does not vectorise. */
        const float term = w * ((dx * njx + dy * njy + dz * njz) * cosine);
        const bool live = k < r.length;
        weighted = live ? weighted + term : weighted;
        weight_sum = live ? weight_sum + w : weight_sum;
    }
    if (item < count) moves[item] = weight_sum > 0.0f ? weighted / weight_sum : 0.0f;
}
