// The OpenCL backend's construction, its name and the factories of lidar_refine/opencl.hpp.
#include "opencl/opencl_backend.hpp"

#include <algorithm>
#include <memory>
#include <string>
#include <utility>

#include "lidar_refine/error.hpp"
#include "lidar_refine/log.hpp"
#include "opencl/runtime/program_binary_cache.hpp"

namespace lidar_refine {
namespace opencl {

OpenClBackend::OpenClBackend(const OpenClOptions& options)
    : session_(options), workspace_(session_.context()) {}

std::string OpenClBackend::name() const { return "opencl (" + session_.device().info().name + ")"; }

void OpenClBackend::hold_inputs(const std::vector<const void*>& inputs) {
    // Slots record held inputs only, and a release forgets every input no hold names any more:
    // what the slots hold now is current, and stays so under the new promise.
    held_.push_back(inputs);
}

void OpenClBackend::release_inputs() {
    if (!held_.empty()) held_.pop_back();
    for (const void** holder :
         {&holders_.positions, &holders_.vectors_a, &holders_.vectors_b, &holders_.lists_a,
          &holders_.lists_b, &holders_.lists_c, &holders_.sliced_a}) {
        if (!is_held(*holder)) *holder = nullptr;
    }
}

bool OpenClBackend::is_held(const void* input) const {
    if (input == nullptr) return false;
    for (const std::vector<const void*>& hold : held_) {
        if (std::find(hold.begin(), hold.end(), input) != hold.end()) return true;
    }
    return false;
}

cl_command_queue OpenClBackend::begin_pass(const std::vector<Eigen::Vector3d>& positions) {
    cl_command_queue queue = session_.queue();
    workspace_.prepare(queue, positions.size());
    // Another point count or stride lays the fields out anew: nothing in them is current.
    if (positions.size() != prepared_count_ || workspace_.stride() != prepared_stride_) {
        holders_ = Holders{};
        prepared_count_ = positions.size();
        prepared_stride_ = workspace_.stride();
    }
    upload_unless_resident(&positions, holders_.positions,
                           [&] { upload_positions(queue, positions, workspace_.positions); });
    return queue;
}

void OpenClBackend::upload_field(cl_command_queue queue,
                                 const std::vector<Eigen::Vector3d>& vectors, PointField& field,
                                 const void*& holder) {
    upload_unless_resident(&vectors, holder, [&] { upload_vectors(queue, vectors, field); });
}

void OpenClBackend::upload_rows(cl_command_queue queue, const NeighbourLists& lists,
                                std::size_t count, const std::string& what, DeviceLists& slot,
                                const void*& holder) {
    upload_unless_resident(&lists, holder, [&] { upload_lists(queue, lists, count, what, slot); });
}

void OpenClBackend::upload_sliced_rows(cl_command_queue queue, const NeighbourLists& lists,
                                       std::size_t count, const std::string& what,
                                       DeviceSlicedLists& slot, const void*& holder) {
    upload_unless_resident(&lists, holder, [&] {
        upload_sliced_lists(queue, lists, count, session_.work_group_size(), what, slot);
    });
}

void OpenClBackend::upload_rows_releasing(cl_command_queue queue, NeighbourLists&& lists,
                                          std::size_t count, const std::string& what,
                                          DeviceLists& slot, const void*& holder) {
    holder = nullptr;
    upload_lists_releasing(queue, std::move(lists), count, what, slot);
}

void OpenClBackend::run_pass(cl_kernel kernel, std::size_t count,
                             std::vector<Eigen::Vector3d>& out) {
    session_.enqueue(kernel, count);
    download_vectors(session_.queue(), workspace_.vectors_out, out);
}

void OpenClBackend::run_smoothing_pass(cl_kernel kernel, std::size_t count, const PointField& input,
                                       const DeviceBuffer& output, double sigma_f,
                                       double sigma_g_deg) {
    KernelArgs(kernel)
        .points(workspace_.positions, count)
        .field(input)
        .sliced_lists(workspace_.sliced_a)
        .bilateral_weights(sigma_f, sigma_g_deg)
        .buffer(output);
    session_.enqueue(kernel, count, workspace_.sliced_a.slice);
}

}  // namespace opencl

bool opencl_kernel_binaries_kept() {
    return opencl::ProgramBinaryCache::from_environment().enabled();
}

std::unique_ptr<Backend> make_opencl_backend(const OpenClOptions& options) {
    return std::make_unique<opencl::OpenClBackend>(options);
}

}  // namespace lidar_refine
