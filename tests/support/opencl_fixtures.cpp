#include "support/opencl_fixtures.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <random>

#include "lidar_refine/io.hpp"
#include "lidar_refine/opencl.hpp"
#include "opencl/runtime/kernel_source.hpp"
#include "synth/synth.hpp"

namespace lidar_refine::testing {

std::unique_ptr<Backend> make_test_opencl_backend(std::size_t work_group_size) {
    OpenClOptions options;
    options.work_group_size = work_group_size;
    options.require = true;
    return make_opencl_backend(options);
}

Backend& shared_opencl_backend() {
    static const std::unique_ptr<Backend> backend = make_test_opencl_backend();
    return *backend;
}

std::vector<NamedCloud> synthetic_inputs() {
    std::vector<NamedCloud> inputs;
    for (const char* name :
         {"two-blocks", "square-hole", "wedge", "nonuniform-plane", "gable", "plane"}) {
        inputs.push_back({name, make_scene(name, SceneOptions{}).cloud});
    }
    SceneOptions scan;
    scan.sampling = Sampling::kScanlines;
    scan.noise_sigma = 0.125;  // 0.25 s at the default 0.5 m spacing (algorithm.md section 1)
    scan.seed = 7;
    inputs.push_back({"gable-scanlines-noisy", make_scene("gable", scan).cloud});
    SceneOptions tile;
    tile.target_points = 20000;
    tile.sampling = Sampling::kJitter;
    tile.noise_sigma = 0.05;
    inputs.push_back({"tile-20k", make_scene("tile", tile).cloud});
    return inputs;
}

std::vector<NamedCloud> noisy_synthetic_inputs() {
    std::vector<NamedCloud> inputs;
    std::uint64_t seed = 100;
    for (const char* name :
         {"two-blocks", "square-hole", "wedge", "nonuniform-plane", "gable", "plane"}) {
        SceneOptions options;
        options.sampling = Sampling::kJitter;
        options.noise_sigma = 0.03;
        options.seed = ++seed;
        inputs.push_back({std::string(name) + "-noisy", make_scene(name, options).cloud});
    }
    inputs.push_back(synthetic_inputs().back());  // the tile, jittered and noisy already
    return inputs;
}

std::vector<NamedCloud> real_building_inputs() {
    const std::filesystem::path dir = std::filesystem::path(LIDAR_REFINE_DATA_DIR) / "buildings";
    std::vector<std::filesystem::path> files;
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
        if (entry.path().extension() == ".xyz") files.push_back(entry.path());
    }
    std::sort(files.begin(), files.end());
    std::vector<NamedCloud> inputs;
    for (const auto& file : files) {
        PointCloud cloud = read_point_cloud(file.string());
        cloud.normals.clear();  // the engine estimates them
        inputs.push_back({file.filename().string(), std::move(cloud)});
    }
    return inputs;
}

NamedCloud random_cloud(std::size_t count, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> coordinate(0.0, 24.0);
    std::normal_distribution<double> noise(0.0, 0.03);
    std::vector<Eigen::Vector3d> world;
    world.reserve(count);
    for (std::size_t i = 0; i < count; ++i) {
        const double x = coordinate(rng), y = coordinate(rng);
        // A gable over x < 14 (ridge at y = 12) and a flat roof 3 m lower beyond it.
        const double z = x < 14.0 ? 12.0 - 0.5 * std::abs(y - 12.0) : 6.0;
        world.emplace_back(x + 3.0e2, y - 1.5e2, z + noise(rng));
    }
    return {"random-" + std::to_string(count) + "-seed-" + std::to_string(seed),
            make_point_cloud(std::move(world))};
}

std::string cloud_bytes(const PointCloud& cloud) {
    std::string bytes;
    auto append = [&](const std::vector<Eigen::Vector3d>& values) {
        const std::size_t size = values.size() * sizeof(Eigen::Vector3d);
        const std::size_t at = bytes.size();
        bytes.resize(at + size);
        if (size > 0) std::memcpy(&bytes[at], values.data(), size);
    };
    append(cloud.positions);
    append(cloud.normals);
    for (const PointLabel label : cloud.labels) bytes.push_back(static_cast<char>(label));
    return bytes;
}

opencl::KernelHandle build_snippet_kernel(opencl::Session& session, const std::string& header,
                                          const std::string& snippet, const std::string& name,
                                          const std::string& options) {
    const opencl::ProgramHandle program =
        session.device().build(name, opencl::kernel_source(header) + snippet, options);
    cl_int code = CL_SUCCESS;
    opencl::KernelHandle kernel(clCreateKernel(program.get(), name.c_str(), &code));
    EXPECT_EQ(code, CL_SUCCESS) << name;
    return kernel;
}

}  // namespace lidar_refine::testing
