/* normal_smoothing: one Jacobi pass of bilateral normal smoothing (algorithm.md 2.1, paper Eq. 4).
 *
 * n'_p = normalise(sum_i w_i n_i) over row p (N_r(p), which includes p), with n_i flipped when
 * <n_p, n_i> < 0 and w_i = f(|p_i - p|) g(1 - |<n_p, n_i>|). A sum that vanishes keeps n_p.
 * Reads normals_in, writes normals_out (Jacobi, D6).
 *
 * Rows in slices of the work-group size (host/opencl/runtime/sliced_rows.hpp): every work-item
 * of a group loops over the group's width, entries past its own row's length masked out of the
 * sum by a select (the sum is the CSR row's, operation for operation), and no work-item returns
 * before the barrier: with a trip count shared by the group and a barrier, PoCL runs the group's
 * work-items in vector lanes (docs/performance.md, "Smoothing kernels on rows in slices").
 * Components are scalars in the loop and after it: a float3 value keeps PoCL's vectoriser out.
 *
 * NDRange: 1D, local size = the slice, global size = the sliced rows (a multiple of it); work-items
 * past count read the last point and write nothing.
 * Buffers (stride >= count, see common.clh):
 *   positions float[6 * stride] hi/lo positions, metres
 *   normals_in, normals_out float[3 * stride] unit normals
 *   lengths, slice_start, slice_width, indices: the sliced rows
 * Scalars: inv_sigma_f_sq = 1 / sigma_f^2 (1/m^2), inv_g_scale = 1 / (1 - cos sigma_g).
 */
#include "sliced_rows.clh"

__kernel void normal_smoothing(__global const float* positions, const int stride, const int count,
                               __global const float* normals_in, __global const int* lengths,
                               __global const int* slice_start, __global const int* slice_width,
                               __global const int* indices, const float inv_sigma_f_sq,
                               const float inv_g_scale, __global float* normals_out) {
    const int item = (int)get_global_id(0);
    /* PoCL's loop interchange needs a barrier to put the work-item loop inside the row loop. */
    barrier(CLK_GLOBAL_MEM_FENCE);
    const SlicedRow r = lr_sliced_row(lengths, slice_start, slice_width, indices, count);
    const int i = r.point;
    const float npx = normals_in[i], npy = normals_in[stride + i], npz = normals_in[2 * stride + i];
    const ScalarPosition p = lr_scalar_position(positions, stride, i);
    float sx = 0.0f, sy = 0.0f, sz = 0.0f;
    for (int k = 0; k < r.width; ++k) {
        const int j = r.row[k * r.slice];
        const float njx = normals_in[j], njy = normals_in[stride + j],
                    njz = normals_in[2 * stride + j];
        float dx, dy, dz;
        lr_scalar_offset(positions, stride, p, j, &dx, &dy, &dz);
        const float cosine = npx * njx + npy * njy + npz * njz;
        const float w = lr_bilateral_weight(dx * dx + dy * dy + dz * dz, inv_sigma_f_sq,
                                            1.0f - fabs(cosine), inv_g_scale);
        const float signed_w = cosine < 0.0f ? -w : w;
        /* The terms first, then the selects: an expression inside a select can become a
         * branch, which PoCL does not vectorise. */
        const float tx = signed_w * njx, ty = signed_w * njy, tz = signed_w * njz;
        const bool live = k < r.length;
        sx = live ? sx + tx : sx;
        sy = live ? sy + ty : sy;
        sz = live ? sz + tz : sz;
    }
    /* lr_normalise3_or_zero, then n_p where the sum vanished, in scalars: a float3 here keeps
     * PoCL's vectoriser out of the whole kernel. */
    const float norm = sqrt(sx * sx + sy * sy + sz * sz);
    const bool has_norm = norm > 1e-12f;
    const float nx = has_norm ? sx / norm : 0.0f;
    const float ny = has_norm ? sy / norm : 0.0f;
    const float nz = has_norm ? sz / norm : 0.0f;
    /* the reference keeps n_p where |n|^2 = 0, which for a finite sum is where the norm is not
     * above 1e-12 (a normalised vector has a component of at least 1 / sqrt 3) */
    const bool moved = has_norm;
    if (item < count) {
        normals_out[item] = moved ? nx : npx;
        normals_out[stride + item] = moved ? ny : npy;
        normals_out[2 * stride + item] = moved ? nz : npz;
    }
}
