// The tile grid (host/tiles): every point in exactly one core, in the halo of exactly the tiles
// whose widened box holds it; names for files; the manifest read back as written, and refused
// when it is not one; the halo the pipeline needs grows with its passes.

#include "tiles/tile_grid.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>

#include "lidar_refine/error.hpp"
#include "support/las_fixtures.hpp"
#include "tiles/tile_manifest.hpp"
#include "tiles/tile_reach.hpp"

namespace lidar_refine {
namespace {

using tiles::TileGrid;
using tiles::TileKey;

TEST(TileGrid, CoresAreHalfOpenAndAnchoredAtTheOrigin) {
    const TileGrid grid(100.0, 10.0);
    EXPECT_EQ(grid.core_tile(0.0, 0.0), (TileKey{0, 0}));
    EXPECT_EQ(grid.core_tile(99.999, 0.0), (TileKey{0, 0}));
    EXPECT_EQ(grid.core_tile(100.0, 0.0), (TileKey{1, 0}));
    EXPECT_EQ(grid.core_tile(-0.001, -250.0), (TileKey{-1, -3}));
    EXPECT_EQ(grid.core_tile(512345.6, 4123456.7), (TileKey{5123, 41234}));
    const tiles::TileBox core = grid.core({-1, 2});
    EXPECT_EQ(core.min, Eigen::Vector2d(-100.0, 200.0));
    EXPECT_EQ(core.max, Eigen::Vector2d(0.0, 300.0));
    const tiles::TileBox extended = grid.extended({-1, 2});
    EXPECT_EQ(extended.min, Eigen::Vector2d(-110.0, 190.0));
    EXPECT_EQ(extended.max, Eigen::Vector2d(10.0, 310.0));
    EXPECT_DOUBLE_EQ(core.inside_distance(-95.0, 250.0), 5.0);
}

TEST(TileGrid, HaloTilesAreExactlyTheOtherTilesWhoseWidenedBoxHoldsThePoint) {
    const TileGrid grid(50.0, 7.5, Eigen::Vector2d(3.0, -4.0));
    std::mt19937 rng(4);
    std::uniform_real_distribution<double> coordinate(-200.0, 200.0);
    std::vector<TileKey> halo;
    for (int k = 0; k < 20000; ++k) {
        const double x = coordinate(rng);
        const double y = coordinate(rng);
        const TileKey home = grid.core_tile(x, y);
        ASSERT_TRUE(grid.core(home).contains(x, y));
        grid.halo_tiles(x, y, halo);
        std::vector<TileKey> expected;
        for (std::int64_t row = home.row - 2; row <= home.row + 2; ++row) {
            for (std::int64_t column = home.column - 2; column <= home.column + 2; ++column) {
                const TileKey key{column, row};
                if (!(key == home) && grid.extended(key).contains(x, y)) expected.push_back(key);
            }
        }
        ASSERT_EQ(halo, expected) << x << ", " << y;
        ASSERT_LE(halo.size(), 3u);
    }
}

TEST(TileGrid, NoHaloGivesNoHaloTiles) {
    const TileGrid grid(10.0, 0.0);
    std::vector<TileKey> halo{{1, 1}};
    grid.halo_tiles(10.0, 10.0, halo);
    EXPECT_TRUE(halo.empty());
}

TEST(TileGrid, RefusesSizesAndHalosOutOfRange) {
    EXPECT_THROW(TileGrid(0.0, 0.0), InvalidParameter);
    EXPECT_THROW(TileGrid(-5.0, 1.0), InvalidParameter);
    EXPECT_THROW(TileGrid(std::nan(""), 1.0), InvalidParameter);
    EXPECT_THROW(TileGrid(10.0, -1.0), InvalidParameter);
    EXPECT_THROW(TileGrid(10.0, 10.5), InvalidParameter);
    EXPECT_NO_THROW(TileGrid(10.0, 10.0));
}

TEST(TileName, NamesNegativeNumbersWithoutAMinusSign) {
    EXPECT_EQ(tiles::tile_name({3, 14}), "tile_3_14");
    EXPECT_EQ(tiles::tile_name({-2, 0}), "tile_m2_0");
    EXPECT_EQ(tiles::tile_name({0, -7}), "tile_0_m7");
}

tiles::TileManifest two_tile_manifest() {
    tiles::TileManifest m;
    m.inputs = {{"/data/a.las", 30, 1234, 1700000000123456789}};
    m.size = 40.0;
    m.halo = 12.3;
    m.reach = 12.25;
    m.origin = {0.0, 0.0};
    m.spacing = 0.1 + 0.2;  // not a short decimal: must round-trip exactly
    m.spacing_points = 25;
    m.classes = "6";
    m.parameters = {"--beta", "1.5"};
    m.refine_arguments = {"--beta", "1.5", "--spacing", tiles::exact_number(m.spacing)};
    m.points = 30;
    const TileGrid grid = m.grid();
    for (const TileKey key : {TileKey{0, 0}, TileKey{1, 0}}) {
        tiles::TileEntry t;
        t.key = key;
        t.name = tiles::tile_name(key);
        t.file = "tiles/" + t.name + ".las";
        t.refined_file = "refined/" + t.name + ".las";
        t.core = grid.core(key);
        t.extended = grid.extended(key);
        t.core_points = 15;
        t.halo_points = 4;
        t.selected_points = 10;
        m.tiles.push_back(t);
    }
    return m;
}

TEST(TileManifest, ReadsBackWhatItWrote) {
    const tiles::TileManifest m = two_tile_manifest();
    test::TempDir dir;
    std::ofstream(dir.file("manifest.json")) << tiles::format_manifest(m);
    const tiles::TileManifest back = tiles::read_manifest(dir.file("manifest.json"));
    EXPECT_EQ(back.spacing, m.spacing);
    EXPECT_EQ(back.halo, m.halo);
    EXPECT_EQ(back.inputs[0].modified_ns, m.inputs[0].modified_ns);
    EXPECT_EQ(back.refine_arguments, m.refine_arguments);
    ASSERT_EQ(back.tiles.size(), 2u);
    EXPECT_EQ(back.tiles[1].key, (TileKey{1, 0}));
    EXPECT_EQ(back.tiles[1].extended.min, m.tiles[1].extended.min);
    EXPECT_EQ(tiles::format_manifest(back), tiles::format_manifest(m));
    EXPECT_EQ(tiles::exact_number(0.1 + 0.2), "0.30000000000000004");
}

void expect_refused(const std::string& text, const std::string& fragment) {
    test::TempDir dir;
    std::ofstream(dir.file("m.json")) << text;
    try {
        tiles::read_manifest(dir.file("m.json"));
        FAIL() << "accepted: " << text.substr(0, 80);
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
}

TEST(TileManifest, RefusesWhatIsNotAConsistentManifest) {
    expect_refused("not json", "m.json");
    expect_refused("{\"format\": \"something else\", \"version\": 1}", "format");
    std::string text = tiles::format_manifest(two_tile_manifest());
    expect_refused(std::string(text).replace(text.find("\"version\": 1"), 12, "\"version\": 9"),
                   "version 9");
    const std::size_t total = text.rfind("\"points\": 30", text.find("\"tile_size\""));
    expect_refused(std::string(text).replace(total, 12, "\"points\": 31"), "cores hold 30");
    expect_refused(std::string(text).replace(text.find("tiles/tile_1_0"), 14, "/abs/tile_1_0"),
                   "relative");
    expect_refused(std::string(text).replace(text.find("\"name\": \"tile_1_0\""), 18,
                                             "\"name\": \"tile_9_9\""),
                   "does not match");
    test::TempDir dir;
    EXPECT_THROW(tiles::read_manifest(dir.file("absent.json")), InputError);
}

TEST(PipelineReach, GrowsWithThePassesAndTheRadius) {
    const RefineParams base = RefineParams{}.resolve(0.5);
    const double reach = tiles::pipeline_reach(base, RefineSteps{});
    // r = 1 m: estimate r + 8 + 8 passes of r, detection 2 r, two insertions of gamma_max.
    EXPECT_DOUBLE_EQ(reach, 1.0 + 8.0 + 8.0 + 2.0 + 2.0);
    RefineParams more = RefineParams{};
    more.position_smoothing.iterations = 12;
    EXPECT_DOUBLE_EQ(tiles::pipeline_reach(more.resolve(0.5), RefineSteps{}), reach + 4.0);
    EXPECT_DOUBLE_EQ(tiles::pipeline_reach(RefineParams{}.resolve(1.0), RefineSteps{}),
                     2.0 * reach);
    EXPECT_LT(tiles::pipeline_reach(base, RefineSteps{false, true, true}), reach);
}

}  // namespace
}  // namespace lidar_refine
