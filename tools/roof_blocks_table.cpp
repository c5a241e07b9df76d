// The roof-block table of docs/results.md: on each real sample's building points (class 6), the
// number of roof blocks, the share of points in blocks of fewer than 30 points and the share
// labelled boundary, after the stages that decide them (spacing, normals, roof blocks, boundary
// detection) on the serial reference. Markdown on stdout; deterministic.
//
//   build/tools/roof_blocks_table [folder of the real samples]

#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "lidar_refine/io.hpp"
#include "lidar_refine/refine.hpp"

namespace lr = lidar_refine;

namespace {

constexpr std::size_t kSmallBlock = 30;  // points

lr::PointCloud building_points(const std::string& path) {
    const lr::PointCloud all = lr::read_point_cloud(path);
    std::vector<std::uint32_t> indices;
    for (std::size_t i = 0; i < all.size(); ++i) {
        if (!all.classification.empty() && all.classification[i] == 6) {
            indices.push_back(static_cast<std::uint32_t>(i));
        }
    }
    return lr::select_points(all, indices);
}

void print_row(const std::string& name, const lr::PointCloud& cloud, std::size_t blocks) {
    std::map<std::int32_t, std::size_t> sizes;
    for (const std::int32_t b : cloud.roof_blocks) ++sizes[b];
    std::size_t in_small = 0, boundary = 0;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        in_small += sizes[cloud.roof_blocks[i]] < kSmallBlock ? 1 : 0;
        boundary += lr::is_boundary(cloud.labels[i]) ? 1 : 0;
    }
    const auto share = [&](std::size_t count) {
        return 100.0 * static_cast<double>(count) / static_cast<double>(cloud.size());
    };
    std::printf("| %s | %zu | %zu | %.1f%% | %.1f%% |\n", name.c_str(), cloud.size(), blocks,
                share(in_small), share(boundary));
}

}  // namespace

int main(int argc, char** argv) {
    const std::string folder = argc > 1 ? argv[1] : LIDAR_REFINE_DATA_DIR;
    std::printf("| sample (class 6) | points | roof blocks | in blocks < %zu points | boundary |\n",
                kSmallBlock);
    std::printf("|---|---|---|---|---|\n");
    for (const char* name :
         {"delft_ahn3_crop", "fusa_lastools", "house_lastools", "zurich_lastools"}) {
        lr::PointCloud cloud = building_points(folder + "/" + name + ".las");
        const auto backend = lr::make_reference_backend();
        const double s = lr::estimate_spacing(cloud, lr::SpacingParams{}).spacing;
        const lr::RefineParams p = lr::RefineParams{}.resolve(s);
        lr::estimate_normals(cloud, p.normals, *backend);
        const std::size_t blocks = lr::compute_roof_blocks(cloud, p.boundary);
        lr::detect_boundary(cloud, p.boundary, *backend);
        print_row(name, cloud, blocks);
    }
    return 0;
}
