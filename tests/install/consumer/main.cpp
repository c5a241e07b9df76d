// Refines a noisy plane through the installed public headers only, and checks the answer: the
// noise drops, and the report names the stages. Exits 1 with a message otherwise.
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "lidar_refine/backend.hpp"
#include "lidar_refine/point_cloud.hpp"
#include "lidar_refine/refine.hpp"

namespace {

double rms_height(const lidar_refine::PointCloud& cloud, std::size_t count) {
    double sum = 0.0;
    for (std::size_t i = 0; i < count; ++i) sum += cloud.world(i).z() * cloud.world(i).z();
    return std::sqrt(sum / static_cast<double>(count));
}

}  // namespace

int main() {
    // A 12 m x 12 m plane z = 0 sampled every 0.5 m with 5 cm of noise.
    std::mt19937 random(7);
    std::normal_distribution<double> noise(0.0, 0.05);
    std::vector<Eigen::Vector3d> points;
    for (int x = 0; x < 24; ++x) {
        for (int y = 0; y < 24; ++y) points.emplace_back(0.5 * x, 0.5 * y, noise(random));
    }
    lidar_refine::PointCloud cloud = lidar_refine::make_point_cloud(points);
    const double before = rms_height(cloud, cloud.size());
    const auto backend = lidar_refine::make_reference_backend();
    const lidar_refine::RefineReport report = lidar_refine::refine_point_cloud(
        cloud, lidar_refine::RefineParams{}, *backend, lidar_refine::RefineSteps::smoothing_only());
    const double after = rms_height(cloud, points.size());
    std::printf("consumer: %zu points, rms height %.4f -> %.4f m, %zu stages on %s\n", cloud.size(),
                before, after, report.smoothing.stages.size(), backend->name().c_str());
    if (!(after < 0.5 * before) || report.smoothing.stages.empty()) {
        std::fprintf(stderr, "consumer: smoothing did not reduce the noise as expected\n");
        return 1;
    }
    return 0;
}
