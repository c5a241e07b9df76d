// The buffers one OpenCL backend reuses across passes.
#include "opencl/runtime/workspace.hpp"

#include <algorithm>

namespace lidar_refine::opencl {

Workspace::Workspace(cl_context context)
    : positions(context, 6),
      vectors_a(context, 3),
      vectors_b(context, 3),
      vectors_out(context, 3),
      lists_a(context),
      lists_b(context),
      lists_c(context),
      sliced_a(context),
      ints_in(context),
      ints_out(context),
      floats_a(context),
      floats_b(context),
      flags(context) {}

void Workspace::prepare(cl_command_queue queue, std::size_t count) {
    std::size_t capacity = positions.capacity();
    if (count > capacity) capacity = std::max(count, capacity + capacity / 2);
    for (PointField* field : {&positions, &vectors_a, &vectors_b, &vectors_out}) {
        field->reserve(queue, capacity);
        field->resize(queue, count);
    }
}

}  // namespace lidar_refine::opencl
