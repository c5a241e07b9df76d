#pragma once
// Host-side conversions between the double AoS arrays of the Backend interface and the float
// structure-of-arrays fields of the kernels, and checked uploads of CSR neighbour lists.

#include <CL/cl.h>

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "neighbours/neighbours.hpp"
#include "opencl/runtime/device_buffer.hpp"
#include "opencl/runtime/point_field.hpp"
#include "opencl/runtime/session.hpp"

namespace lidar_refine::opencl {

/// Uploads positions as the 6-component hi/lo field of kernels/common.clh: hi = float(p),
/// lo = float(p - hi), per axis.
void upload_positions(cl_command_queue queue, const std::vector<Eigen::Vector3d>& positions,
                      PointField& field);

/// Uploads vectors (normals, directions, displacements) as a 3-component float field.
void upload_vectors(cl_command_queue queue, const std::vector<Eigen::Vector3d>& vectors,
                    PointField& field);

/// Downloads a 3-component field into double vectors (resized to the field's size).
void download_vectors(cl_command_queue queue, const PointField& field,
                      std::vector<Eigen::Vector3d>& out);

/// CSR neighbour lists on the device.
struct DeviceLists {
    explicit DeviceLists(cl_context context) : offsets(context), indices(context) {}
    /// Frees both buffers' memory (DeviceBuffer::release).
    void release() {
        offsets.release();
        indices.release();
    }
    Buffer<cl_int> offsets;
    Buffer<cl_int> indices;
};

/// Neighbour rows in slices on the device (opencl/runtime/sliced_rows.hpp).
struct DeviceSlicedLists {
    explicit DeviceSlicedLists(cl_context context)
        : lengths(context), slice_start(context), slice_width(context), indices(context) {}
    std::size_t slice = 1;  ///< rows per slice: the work-group size the kernels run with
    Buffer<cl_int> lengths;
    Buffer<cl_int> slice_start;
    Buffer<cl_int> slice_width;
    Buffer<cl_int> indices;
};

/// Checks that `lists` has one row per point, well-formed offsets and ids in [0, point_count)
/// (InputError naming `what`, the row and the value otherwise), then uploads it.
void upload_lists(cl_command_queue queue, const NeighbourLists& lists, std::size_t point_count,
                  const std::string& what, DeviceLists& out);

/// The checks of upload_lists, then `lists` in slices of slice_for(lists, preferred) rows into
/// `out` (`preferred`: the launches' work-group size; the kernels run with out.slice).
void upload_sliced_lists(cl_command_queue queue, const NeighbourLists& lists,
                         std::size_t point_count, std::size_t preferred, const std::string& what,
                         DeviceSlicedLists& out);

/// upload_lists for lists the caller is done with: the ids go up in slices and each slice's host
/// memory is handed back once it is on the device (core/discard_pages.hpp), so the host and the
/// device copy are never resident in full together; `lists` is left empty.
void upload_lists_releasing(cl_command_queue queue, NeighbourLists&& lists, std::size_t point_count,
                            const std::string& what, DeviceLists& out);

/// Throws InputError unless `actual` == `expected` (`what` names the array).
void require_size(const std::string& what, std::size_t actual, std::size_t expected);

}  // namespace lidar_refine::opencl
