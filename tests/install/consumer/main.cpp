// Refines a noisy plane through the installed public headers only, as the README's library
// example does, and checks the answer: the noise drops and the report names the stages. Exits 1
// with a message otherwise. Usage: refine_with_lidar_refine WORK_DIR
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "lidar_refine/io.hpp"
#include "lidar_refine/opencl.hpp"
#include "lidar_refine/refine.hpp"

namespace {

double rms_height(const lidar_refine::PointCloud& cloud, std::size_t count) {
    double sum = 0.0;
    for (std::size_t i = 0; i < count; ++i) sum += cloud.world(i).z() * cloud.world(i).z();
    return std::sqrt(sum / static_cast<double>(count));
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: refine_with_lidar_refine WORK_DIR\n");
        return 2;
    }
    const std::string dir = argv[1];
    // A 12 m x 12 m plane z = 0 sampled every 0.5 m with 5 cm of noise.
    std::mt19937 random(7);
    std::normal_distribution<double> noise(0.0, 0.05);
    std::vector<Eigen::Vector3d> points;
    for (int x = 0; x < 24; ++x) {
        for (int y = 0; y < 24; ++y) points.emplace_back(0.5 * x, 0.5 * y, noise(random));
    }
    const lidar_refine::PointCloud input = lidar_refine::make_point_cloud(points);
    lidar_refine::write_point_cloud(dir + "/roof.ply", input);

    // The README's example.
    lidar_refine::PointCloud cloud = lidar_refine::read_point_cloud(dir + "/roof.ply");
    auto backend = lidar_refine::make_auto_backend({});  // or make_reference_backend()
    lidar_refine::RefineReport report =
        lidar_refine::refine_point_cloud(cloud, lidar_refine::RefineParams{}, *backend);
    lidar_refine::write_point_cloud(dir + "/roof_refined.ply", cloud);

    const lidar_refine::PointCloud written =
        lidar_refine::read_point_cloud(dir + "/roof_refined.ply");
    const double before = rms_height(input, points.size());
    const double after = rms_height(written, points.size());
    std::printf("consumer: %zu -> %zu points, rms height %.4f -> %.4f m, %zu stages on %s\n",
                points.size(), written.size(), before, after, report.smoothing.stages.size(),
                backend->name().c_str());
    if (!(after < 0.5 * before) || report.smoothing.stages.empty() || !report.upsampled) {
        std::fprintf(stderr, "consumer: the refinement did not reduce the noise as expected\n");
        return 1;
    }
    return 0;
}
